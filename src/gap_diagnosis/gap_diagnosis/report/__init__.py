"""Report: gap.json, the Markdown report and the plots of one diagnosis."""
