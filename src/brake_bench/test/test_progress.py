"""Progress counts its work whether or not a bar is drawn (log lines quote the count in a pipe too)."""

from __future__ import annotations

import io

from brake_bench.progress import Progress


def test_a_bar_not_drawn_still_counts() -> None:
    out = io.StringIO()  # not a terminal: no bar
    with Progress('validate', 4, 'trial', stream=out) as bar:
        assert not bar.enabled
        bar.advance()
        bar.advance(2)
        assert (bar.done, bar.total) == (3.0, 4.0)
        bar.set(1.5, total=6)
        assert (bar.done, bar.total) == (1.5, 6.0)
        bar.say(f'[{bar.done:g}/{bar.total:g}] done')
    assert out.getvalue() == '[1.5/6] done\n'
