"""The one error base of the workspace: every package's errors subclass it.

`brake-bench` and `run_node` catch it in one place and print its message as one line: exit 2 for bad input
(a file, field or value the user can fix), exit 1 for a failure of the bench (`BenchFailedError`).
"""

from typing import ClassVar


class BenchError(Exception):
    """An error whose message names the file, field or value at fault; commands print it as one line (exit 2)."""

    exit_code: ClassVar[int] = 2


class BenchFailedError(BenchError):
    """The bench itself failed (a node did not answer, died, or a writer broke): one line, exit 1."""

    exit_code: ClassVar[int] = 1
