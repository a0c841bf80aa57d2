# check: filled in by issue 5
