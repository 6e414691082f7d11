"""What every bench package shares, ROS-free: where config/ lives, units and constants, the error base."""

from bench_config.errors import BenchError, BenchFailedError
from bench_config.paths import config_dir, config_path
from bench_config.units import PA_PER_BAR

__all__ = ['PA_PER_BAR', 'BenchError', 'BenchFailedError', 'config_dir', 'config_path']
