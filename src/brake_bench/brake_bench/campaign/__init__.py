"""Running a test matrix on a live graph (the session used by the demo and the end-to-end tests) and its report."""
