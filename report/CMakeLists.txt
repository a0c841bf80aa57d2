# report: filled in by issue 5
