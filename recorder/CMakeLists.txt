# recorder: filled in by issue 5
