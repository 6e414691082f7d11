"""The one error base of the workspace: every package's errors subclass it."""


class BenchError(Exception):
    """An error whose message names the file, field or value at fault; commands print it as one line (exit 2)."""
