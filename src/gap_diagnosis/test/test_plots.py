"""The gap plots say what they draw: titles inside the figure, a colour bar for every colour, no hidden offsets."""

from __future__ import annotations

import numpy as np

from gap_diagnosis.diagnosis import DiagnosisConfig, diagnose
from gap_diagnosis.report.diagnosis_report import frequency_figure, residual_figure
from gap_diagnosis.simulation.campaign import simulate_campaign


def _diagnosis(toy, toy_mid, toy_steps):
    solve, effects = toy
    camp = simulate_campaign(toy_steps, {'material_damping': toy_mid['material_damping']}, solve, effects, seed=3)
    return diagnose(camp, solve, effects, DiagnosisConfig(bootstrap=20, forward_selection=False))


def test_residual_maps_titles_fit_and_temperature_has_a_colour_bar(toy, toy_mid, toy_steps) -> None:
    """Both panels' titles lie inside the figure; each frequency-error panel has a temperature colour bar."""
    d = _diagnosis(toy, toy_mid, toy_steps)
    assert d.corrected_predictions is not None  # two panel columns, the narrow case
    fig = residual_figure(d)
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    page = fig.bbox
    titles = [ax.title for ax in fig.axes if ax.get_title()]
    assert len(titles) == 4
    for title in titles:
        box = title.get_window_extent(renderer)
        assert page.x0 <= box.x0 and box.x1 <= page.x1, title.get_text()
    labels = [ax.get_ylabel() for ax in fig.axes]
    assert labels.count('disc temperature [degC]') == 2
    assert all('jittered' in ax.get_xlabel() for ax in fig.axes if ax.get_ylabel() == 'speed [rpm]')


def test_predicted_modes_are_drawn_at_their_runs_pressure(toy, toy_mid, toy_steps) -> None:
    """Baseline and corrected unstable modes sit at the measured pressures, not 0.03 bar beside them."""
    d = _diagnosis(toy, toy_mid, toy_steps)
    fig = frequency_figure(d)
    pressures = set(np.round(d.campaign.column('pressure_bar'), 9))
    drawn = [c for c in fig.axes[0].collections if c.get_gid() in ('baseline unstable', 'corrected unstable')]
    assert len(drawn) == 2
    for c in drawn:
        xs = set(np.round(c.get_offsets()[:, 0], 9))
        assert xs and xs <= pressures
