"""The shipped Foxglove layout of the live view, built with foxglove-sdk's typed layout model (foxglove.layouts).

The SDK's model (generated from Foxglove's layout schema) writes a `version: 1` tree of splits and panels; the
Foxglove app's *Import layout* reads the form its own export writes: panel configs by id (`Type!name`, the title
as `foxglovePanelTitle`) and a binary split tree. config/foxglove/bench_live.json is the layout in the app's form
(rewritten by `python -m bench_live.layout`), and a test keeps it equal to what the model builds. Every panel
reads a topic the bridge advertises (bench_live.channels or a relayed one).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import foxglove.layouts as fl

from bench_config.paths import config_path
from bench_live import channels

LAYOUT_FILE = ('foxglove', 'bench_live.json')
"""Where the layout is shipped, under config/."""

AUDIO = '{channel=="audio"}'
"""Message-path filter: the microphone's frames only."""


def _plot(title: str, series: list[tuple[str, str]], y_label: str) -> fl.PlotPanel:
    return fl.PlotPanel(
        title=title,
        config=fl.PlotConfig(
            paths=[fl.PlotSeries(value=path, label=label, timestamp_method='receiveTime') for path, label in series],
            y_axis_label=y_label,
            following_view_width=30.0,
            show_legend=True,
        ),
    )


def build_layout() -> fl.Layout:
    """Spectrogram and levels on the left; operating point, CEA modes beside tones, controller, diagnostics right."""
    spectrogram = fl.ImagePanel(
        title='Rolling spectrogram (fixed dB scale; CEA unstable modes marked right)',
        config=fl.ImageConfig(image_mode=fl.ImageModeConfig(image_topic=channels.SPECTROGRAM)),
    )
    levels = _plot(
        'SPL and dB(A) over time',
        [
            (f'{channels.LEVELS}{AUDIO}.overall_db', 'SPL [dB re 20 uPa]'),
            (f'{channels.LEVELS}{AUDIO}.overall_dba', 'SPL [dB(A)]'),
            (f'{channels.LEVELS}{AUDIO}.loudest_tone_dba', 'loudest tone [dB(A)]'),
        ],
        'dB',
    )
    pressure = _plot(
        'Pressure: measured and setpoint',
        [
            (f'{channels.OPERATING_POINT}.pressure_bar', 'pressure [bar]'),
            (f'{channels.OPERATING_POINT}.pressure_setpoint_bar', 'setpoint [bar]'),
        ],
        'bar',
    )
    speed = _plot(
        'Speed and disc temperature',
        [
            (f'{channels.OPERATING_POINT}.speed_rpm', 'speed [rpm]'),
            (f'{channels.OPERATING_POINT}.speed_setpoint_rpm', 'setpoint [rpm]'),
            (f'{channels.OPERATING_POINT}.disc_temperature_c', 'disc [degC]'),
        ],
        'rpm / degC',
    )
    modes = fl.TablePanel(
        title='CEA unstable modes beside detected tones',
        config=fl.TableConfig(topic_path=f'{channels.MODES}.pairs'),
    )
    state = fl.StateTransitionsPanel(
        title='Controller state',
        config=fl.StateTransitionsConfig(
            paths=[fl.StateTransitionsSeries(value=f'{channels.CONTROLLER}.state_name', label='state')]
        ),
    )
    controller = fl.RawMessagesPanel(
        title='Controller: step and progress',
        config=fl.RawMessagesConfig(topic_path=channels.CONTROLLER),
    )
    diagnostics = fl.DiagnosticsSummaryPanel(
        title='Diagnostics',
        config=fl.DiagnosticsSummaryConfig(topic_to_render='/diagnostics'),
    )
    events = fl.RawMessagesPanel(
        title='Last squeal event',
        config=fl.RawMessagesConfig(topic_path='/bench/squeal/events'),
    )

    def column(*items: tuple[float, Any]) -> fl.SplitContainer:
        return fl.SplitContainer(direction='column', items=[fl.SplitItem(proportion=p, content=c) for p, c in items])

    left = column((3.0, spectrogram), (2.0, levels))
    right = column(
        (1.0, pressure),
        (1.0, speed),
        (1.5, modes),
        (0.7, state),
        (
            1.0,
            fl.SplitContainer(direction='row', items=[fl.SplitItem(content=controller), fl.SplitItem(content=events)]),
        ),
        (1.2, diagnostics),
    )
    return fl.Layout(
        content=fl.SplitContainer(
            direction='row',
            items=[fl.SplitItem(proportion=3.0, content=left), fl.SplitItem(proportion=2.0, content=right)],
        )
    )


APP_PANEL_TYPES = {'DiagnosticsSummary': 'DiagnosticSummary', 'DiagnosticsDetail': 'DiagnosticStatusPanel'}
"""SDK panel types whose id differs in the app's layout files."""


def layout_json() -> dict[str, Any]:
    """The layout in the SDK model's own JSON form (version 1: splits and panels)."""
    return json.loads(build_layout().to_json())


def app_layout(sdk: dict[str, Any]) -> dict[str, Any]:
    """The layout in the form the Foxglove app exports and imports: configById and a binary split tree."""
    configs: dict[str, dict[str, Any]] = {}

    def panel_id(panel: dict[str, Any]) -> str:
        kind = APP_PANEL_TYPES.get(panel['panelType'], panel['panelType'])
        words = ''.join(c if c.isalnum() else ' ' for c in panel['title'].lower()).split()
        slug = '_'.join(words[:4])  # ids only need to be unique; the app shows the title
        key = f'{kind}!{slug}'
        configs[key] = {**panel['config'], 'foxglovePanelTitle': panel['title']}
        return key

    def tree(node: dict[str, Any]) -> str | dict[str, Any]:
        if node['type'] == 'panel':
            return panel_id(node)
        items = node['items']
        if len(items) == 1:
            return tree(items[0]['content'])
        total = sum(float(i['proportion']) for i in items)
        rest = {'type': 'split', 'direction': node['direction'], 'items': items[1:]}
        return {
            'first': tree(items[0]['content']),
            'second': tree(rest),
            'direction': node['direction'],
            'splitPercentage': round(100.0 * float(items[0]['proportion']) / total, 3),
        }

    layout = tree(sdk['content'])
    return {
        'configById': configs,
        'globalVariables': sdk.get('variables') or {},
        'userNodes': {},
        'playbackConfig': {'speed': 1.0},
        'layout': layout,
    }


def shipped_layout_path() -> Path:
    """config/foxglove/bench_live.json."""
    return config_path(*LAYOUT_FILE)


def write_layout(path: Path) -> Path:
    """Write the layout file (indented, so reviews can read its diff)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(app_layout(layout_json()), indent=2) + '\n')
    return path


def panels(node: dict[str, Any]) -> list[dict[str, Any]]:
    """Every panel of an SDK-form layout's content tree, depth first."""
    if node.get('type') == 'panel':
        return [node]
    return [p for child in node.get('items', []) for p in panels(child['content'])]


if __name__ == '__main__':
    print(write_layout(shipped_layout_path()))
