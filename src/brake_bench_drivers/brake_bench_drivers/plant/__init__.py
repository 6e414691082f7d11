"""The simulated brake squeal bench: a pure-Python plant usable with or without ROS."""

from __future__ import annotations

from brake_bench_drivers.plant.application import ApplicationResult, ToneSummary, run_application
from brake_bench_drivers.plant.bench import Block, PlantState, SimulatedBench, Tone
from brake_bench_drivers.plant.config import PlantConfig, load_plant_config, plant_config_from_mapping
from brake_bench_drivers.plant.truth import CeaTruth, InstabilityMap, TruthMode, TruthModel, load_truth

__all__ = [
    'ApplicationResult',
    'Block',
    'CeaTruth',
    'InstabilityMap',
    'PlantConfig',
    'PlantState',
    'SimulatedBench',
    'Tone',
    'ToneSummary',
    'TruthMode',
    'TruthModel',
    'load_plant_config',
    'load_truth',
    'plant_config_from_mapping',
    'run_application',
]
