"""The monitor's screen rendered on rich's recording console: every section with its numbers, colours by level."""

from __future__ import annotations

import io
import re

from rich.console import Console

from bench_live.screen import LEVEL_STYLES, build_screen
from bench_live.view import BenchView


def render(view: BenchView, *, styles: bool = False) -> str:
    console = Console(record=True, width=130, file=io.StringIO(), color_system='truecolor', force_terminal=True)
    console.print(build_screen(view))
    return console.export_text(styles=styles)


def test_the_screen_shows_state_step_setpoints_tones_cea_diagnostics_and_events(view: BenchView) -> None:
    text = render(view)
    assert 'HOLDING  run live_demo  matrix demo  step 3/4  62.5 %' in text
    bar = next(line for line in text.splitlines() if '━' in line)
    drawn = bar.strip('│ ')
    assert len(drawn) == 60 and drawn.index('╸') == 37  # 62.5 % of 60 characters: 37 and a half
    lines = text.splitlines()
    pressure = next(line for line in lines if 'pressure' in line and 'bar' in line)
    assert '3.79' in pressure and '3.80' in pressure
    speed = next(line for line in lines if ' speed ' in line)
    assert '45.2' in speed and '45.0' in speed and 'rpm' in speed
    assert 'overall 86.3 dB re 20 uPa, 86.9 dB(A)' in text
    tone = next(line for line in lines if '3521.4' in line and '85.1' in line)
    assert '84.2' in tone and '38.5' in tone
    assert 'CEA at 3.80 bar, 45.0 rpm, 41.5 degC, mu 0.40' in text
    disc = next(line for line in lines if 'disc 5ND' in line)
    assert '3528.0' in disc and '21.6' in disc and '3521.4' in disc and '-6.6' in disc
    pad = next(line for line in lines if 'pad bending' in line)
    assert 'not heard' in pad
    events = [line for line in lines if 'ONSET' in line or 'ENDED' in line]
    assert [line.split()[1] for line in events] == ['2', '1']  # newest first
    assert 'ONSET' in events[0] and 'ENDED' in events[1]
    assert all('3.80 bar, 45.0 rpm' in line and '1.25' in line for line in events)


def test_diagnostics_are_coloured_by_level_worst_first(view: BenchView) -> None:
    text = render(view)
    order = [text.index(name) for name in ('daq_driver: audio', 'can_driver: setpoints', 'can_driver: inputs')]
    assert order == sorted(order)
    styled = render(view, styles=True)
    for level, word in ((2, 'ERROR'), (1, 'WARN'), (0, 'OK')):
        probe = Console(force_terminal=True, color_system='truecolor')
        with probe.capture() as capture:
            probe.print('X', style=LEVEL_STYLES[level], end='')
        start = capture.get().split('X')[0]
        assert re.search(re.escape(start) + word + r' *' + re.escape('\x1b[0m'), styled), word


def test_an_empty_view_says_what_it_waits_for() -> None:
    text = render(BenchView())
    for what in ('/bench/status', '/bench/operating_point', '/bench/squeal/peaks', '/bench/cea/prediction'):
        assert f'waiting for {what}' in text
    assert 'no squeal event yet' in text
