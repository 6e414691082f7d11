"""The shipped Foxglove layout: the SDK's layout model, every panel named, every topic one the bridge serves."""

from __future__ import annotations

import json

import foxglove.layouts as fl

from bench_live import channels
from bench_live.layout import layout_json, panels, shipped_layout_path
from bench_live.settings import BridgeSettings


def sdk_panel_types() -> set[str]:
    """The panel types of foxglove-sdk's layout model (generated from Foxglove's layout schema)."""
    types = set()
    for cls in fl.BasePanel.__subclasses__():
        try:
            types.add(cls()._to_dict()['panelType'])
        except TypeError:  # the generic Panel needs its type named
            continue
    return types


def test_the_shipped_file_is_the_layout_the_sdk_model_builds() -> None:
    shipped = json.loads(shipped_layout_path().read_text())
    assert shipped == layout_json()


def _check_tree(node: dict) -> None:
    """The structure foxglove.layouts writes (layout schema version 1): splits of items around panels."""
    kind = node['type']
    assert kind in {'split', 'panel'}, kind
    if kind == 'split':
        assert node['direction'] in {'row', 'column'}
        assert node['items']
        for item in node['items']:
            assert item['proportion'] > 0
            _check_tree(item['content'])
    else:
        assert set(node) >= {'panelType', 'config', 'title', 'version'}
        assert isinstance(node['config'], dict)
        assert node['title']


def test_the_layout_has_the_structure_of_the_layout_schema_and_names_its_panels() -> None:
    layout = json.loads(shipped_layout_path().read_text())
    assert layout['version'] == 1
    _check_tree(layout['content'])
    found = panels(layout['content'])
    known = sdk_panel_types()
    assert {'Plot', 'Image', 'Table', 'DiagnosticsSummary'} <= known
    assert {p['panelType'] for p in found} <= known
    titles = [p['title'] for p in found]
    assert len(titles) == len(set(titles)) == 9


def test_every_panel_reads_a_topic_the_bridge_advertises() -> None:
    served = set(BridgeSettings().relayed()) | set(channels.SCHEMAS) | {channels.SPECTROGRAM}
    topics: list[str] = []
    for panel in panels(json.loads(shipped_layout_path().read_text())['content']):
        config = panel['config']
        paths = [s['value'] for s in config.get('paths', [])]
        paths += [config[k] for k in ('topicPath', 'topicToRender') if k in config]
        if 'imageMode' in config:
            paths.append(config['imageMode']['imageTopic'])
        assert paths, panel['title']
        topics += [p.split('{')[0].split('.')[0] for p in paths]
    assert set(topics) <= served
    assert channels.SPECTROGRAM in topics and channels.MODES in topics and '/diagnostics' in topics
