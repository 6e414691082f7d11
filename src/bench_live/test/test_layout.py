"""The shipped Foxglove layout: built with the SDK's layout model, written in the form the app imports.

No official JSON schema of Foxglove layout files is published. The panels are checked against foxglove-sdk's typed
layout model (generated from Foxglove's layout schema: panel types and their config fields), the file against the
structure the app's own layout export has (configById with `Type!name` ids, a binary split tree of
first/second/direction/splitPercentage, globalVariables, userNodes, playbackConfig).
"""

from __future__ import annotations

import json
from typing import Any

import foxglove.layouts as fl

from bench_live import channels
from bench_live.layout import APP_PANEL_TYPES, app_layout, layout_json, panels, shipped_layout_path
from bench_live.settings import BridgeSettings


def sdk_panel_types() -> set[str]:
    """The panel types of foxglove-sdk's layout model."""
    types = set()
    for cls in fl.BasePanel.__subclasses__():
        try:
            types.add(cls()._to_dict()['panelType'])
        except TypeError:  # the generic Panel needs its type named
            continue
    return types


def shipped() -> dict[str, Any]:
    return json.loads(shipped_layout_path().read_text())


def leaves(node: str | dict[str, Any]) -> list[str]:
    """Panel ids of a split tree, checking each split on the way."""
    if isinstance(node, str):
        return [node]
    assert set(node) == {'first', 'second', 'direction', 'splitPercentage'}, node
    assert node['direction'] in ('row', 'column')
    assert 0.0 < node['splitPercentage'] < 100.0
    return leaves(node['first']) + leaves(node['second'])


def test_the_shipped_file_is_the_layout_the_sdk_model_builds() -> None:
    assert shipped() == app_layout(layout_json())


def test_the_file_has_the_structure_of_the_apps_layout_export() -> None:
    layout = shipped()
    assert set(layout) == {'configById', 'globalVariables', 'userNodes', 'playbackConfig', 'layout'}
    ids = leaves(layout['layout'])
    assert sorted(ids) == sorted(layout['configById'])  # every panel placed once, no config without a place
    app_types = {APP_PANEL_TYPES.get(t, t) for t in sdk_panel_types()}
    for key, config in layout['configById'].items():
        kind, bang, name = key.partition('!')
        assert bang and name, key
        assert kind in app_types, kind
        assert config['foxglovePanelTitle'], key
    assert {k.partition('!')[0] for k in ids} == {
        'Image',
        'Plot',
        'Table',
        'StateTransitions',
        'RawMessages',
        'DiagnosticSummary',
    }
    assert len(ids) == 9


def test_proportions_become_split_percentages() -> None:
    layout = shipped()['layout']
    assert layout['direction'] == 'row'
    assert layout['splitPercentage'] == 60.0  # spectrogram and levels 3 : 2 against the right column
    assert layout['first']['splitPercentage'] == 60.0  # spectrogram 3 : levels 2
    assert leaves(layout['first']) == ['Image!rolling_spectrogram_fixed_db', 'Plot!spl_and_db_a']


def test_every_panel_reads_a_topic_the_bridge_advertises() -> None:
    served = set(BridgeSettings().relayed()) | set(channels.SCHEMAS) | {channels.SPECTROGRAM}
    topics: list[str] = []
    for panel in panels(layout_json()['content']):
        config = panel['config']
        paths = [s['value'] for s in config.get('paths', [])]
        paths += [config[k] for k in ('topicPath', 'topicToRender') if k in config]
        if 'imageMode' in config:
            paths.append(config['imageMode']['imageTopic'])
        assert paths, panel['title']
        topics += [p.split('{')[0].split('.')[0] for p in paths]
    assert set(topics) <= served
    assert channels.SPECTROGRAM in topics and channels.MODES in topics and '/diagnostics' in topics
