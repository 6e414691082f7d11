"""The terminal monitor's screen (rich), built from the view model alone so a test can render it.

Top to bottom: the controller (state, run, step, progress bar), the operating point beside its setpoints, the
current tones with their levels, the CEA's predicted unstable modes beside the detected tones, the diagnostics in
colour and the last squeal events. Missing data reads "waiting for ...", never a stale number.
"""

from __future__ import annotations

import math

from rich.console import Group, RenderableType
from rich.panel import Panel
from rich.progress_bar import ProgressBar
from rich.table import Table
from rich.text import Text

from bench_live.view import BenchView

LEVEL_STYLES = {0: 'green', 1: 'yellow', 2: 'bold red', 3: 'magenta'}
"""Colour of each diagnostic level (OK, WARN, ERROR, STALE)."""
STATE_STYLES = {'FAULT': 'bold red', 'STOPPED': 'yellow', 'DONE': 'green', 'IDLE': 'dim'}
MAX_TONES = 6


def _fmt(value: float, digits: int = 1) -> str:
    return f'{value:.{digits}f}' if math.isfinite(value) else '-'


def _waiting(what: str) -> Text:
    return Text(f'waiting for {what}', style='dim')


def controller_panel(view: BenchView) -> Panel:
    """State, run, matrix, step and a progress bar."""
    c = view.controller
    if c is None:
        return Panel(_waiting('/bench/status'), title='Controller')
    line = Text()
    line.append(c.state_name, style=STATE_STYLES.get(c.state_name, 'bold cyan'))
    line.append(f'  run {c.run_id or "-"}  matrix {c.matrix_name or "-"}  {c.step_label}  {100 * c.progress:.1f} %')
    bar = Table.grid()
    bar.add_row(ProgressBar(total=1.0, completed=max(0.0, min(c.progress, 1.0)), width=60))
    parts: list[RenderableType] = [line, bar]
    if c.message:
        parts.append(Text(c.message, style='red' if c.state_name == 'FAULT' else 'dim'))
    return Panel(Group(*parts), title='Controller')


def operating_point_table(view: BenchView) -> RenderableType:
    """Measured pressure, speed, disc temperature beside the setpoints."""
    op, c = view.operating_point, view.controller
    if op is None:
        return Panel(_waiting('/bench/operating_point'), title='Operating point')
    table = Table(title='Operating point' + (' (STALE)' if op.stale else ''), title_style='red' if op.stale else '')
    for column in ('quantity', 'measured', 'setpoint', 'unit'):
        table.add_column(column, justify='left' if column == 'quantity' else 'right')
    table.add_row('pressure', _fmt(op.pressure_bar, 2), _fmt(c.pressure_setpoint_bar, 2) if c else '-', 'bar')
    table.add_row('speed', _fmt(op.speed_rpm), _fmt(c.speed_setpoint_rpm) if c else '-', 'rpm')
    table.add_row('disc temperature', _fmt(op.disc_temperature_c), '-', 'degC')
    return table


def tones_table(view: BenchView) -> RenderableType:
    """The microphone's loudest current tones and its overall levels."""
    levels = view.levels.get('audio')
    if levels is None:
        return Panel(_waiting('/bench/squeal/peaks'), title='Tones')
    table = Table(
        title=f'Tones (overall {_fmt(levels.overall_db)} dB re {levels.reference}, {_fmt(levels.overall_dba)} dB(A))'
    )
    for column in ('frequency [Hz]', 'level [dB(A)]', 'level [dB]', 'prominence [dB]'):
        table.add_column(column, justify='right')
    for tone in levels.tones[:MAX_TONES]:
        table.add_row(_fmt(tone.frequency_hz), _fmt(tone.level_dba), _fmt(tone.level_db), _fmt(tone.prominence_db))
    if not levels.tones:
        table.add_row('no tone', '', '', '')
    return table


def cea_table(view: BenchView) -> RenderableType:
    """The CEA's predicted unstable modes at this point, each beside the tone it pairs with."""
    p = view.prediction
    if p is None:
        return Panel(_waiting('/bench/cea/prediction'), title='CEA prediction')
    title = (
        f'CEA at {_fmt(p.pressure_bar, 2)} bar, {_fmt(p.speed_rpm)} rpm, {_fmt(p.disc_temperature_c)} degC, '
        f'mu {_fmt(p.mu, 2)}'
    )
    if p.outside_grid:
        return Panel(Text('outside the CEA table: no prediction here', style='yellow'), title=title)
    table = Table(title=title)
    for column in ('predicted [Hz]', 'growth [1/s]', 'mode', 'detected [Hz]', 'offset [Hz]', 'tone [dB(A)]'):
        table.add_column(column, justify='left' if column == 'mode' else 'right')
    for m in view.matches():
        heard = m.tone is not None
        table.add_row(
            _fmt(m.mode.frequency_hz),
            _fmt(m.mode.real_part_per_s),
            m.mode.label,
            _fmt(m.tone.frequency_hz) if m.tone else Text('not heard', style='dim'),
            _fmt(m.offset_hz) if heard else '',
            _fmt(m.tone.level_dba) if m.tone else '',
        )
    if not p.modes:
        table.add_row('none unstable', '', '', '', '', '')
    return table


def diagnostics_table(view: BenchView) -> RenderableType:
    """Every diagnostic status, worst first, in its level's colour."""
    if not view.diagnostics:
        return Panel(_waiting('/diagnostics'), title='Diagnostics')
    table = Table(title='Diagnostics')
    for column in ('status', 'level', 'message'):
        table.add_column(column)
    for d in sorted(view.diagnostics.values(), key=lambda d: (-d.level, d.name)):
        style = LEVEL_STYLES.get(d.level, 'bold red')
        table.add_row(d.name, Text(d.level_name, style=style), Text(d.message, style=style if d.level else ''))
    return table


def events_table(view: BenchView) -> RenderableType:
    """The last squeal events, newest first."""
    if not view.events:
        return Panel(Text('no squeal event yet', style='dim'), title='Squeal events')
    table = Table(title='Squeal events (newest first)')
    for column in ('id', 'channel', 'state', 'frequency [Hz]', 'peak [dB(A)]', 'duration [s]', 'at', 'confirmed'):
        table.add_column(column, justify='right' if column in ('id', 'frequency [Hz]', 'peak [dB(A)]') else 'left')
    for e in view.events:
        table.add_row(
            str(e.event_id),
            e.channel,
            e.state,
            _fmt(e.frequency_hz),
            _fmt(e.peak_spl_dba),
            _fmt(e.duration_s, 2),
            f'{_fmt(e.pressure_bar, 2)} bar, {_fmt(e.speed_rpm)} rpm',
            'yes' if e.confirmed else 'no',
        )
    return table


def build_screen(view: BenchView) -> Group:
    """The whole monitor screen."""
    return Group(
        controller_panel(view),
        operating_point_table(view),
        tones_table(view),
        cea_table(view),
        diagnostics_table(view),
        events_table(view),
    )
