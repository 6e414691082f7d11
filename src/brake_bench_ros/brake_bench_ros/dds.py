"""The DDS settings every process of the bench graph starts with, whoever starts it.

A node started by `brake-bench up`, by a colcon console script, by `ros2 run` from a systemd unit that only
sourced install/setup.bash, or alone with `python -m`, goes through `run_node`, which calls `apply_dds_profile`
before rclpy.init: Fast DDS then loads config/dds/bench_localhost.xml (shared memory and loopback only, participants
of other hosts ignored) and discovery stays on this machine. An operator overrides it only explicitly, by setting
FASTRTPS_DEFAULT_PROFILES_FILE (e.g. to config/dds/bench_viewer.xml) or ROS_AUTOMATIC_DISCOVERY_RANGE.
"""

from __future__ import annotations

import os
from collections.abc import MutableMapping

from bench_config.paths import config_path

PROFILE_ENV = 'FASTRTPS_DEFAULT_PROFILES_FILE'
RANGE_ENV = 'ROS_AUTOMATIC_DISCOVERY_RANGE'
PROFILE_FILE = ('dds', 'bench_localhost.xml')


def apply_dds_profile(environ: MutableMapping[str, str] | None = None) -> str:
    """Set the bench's Fast DDS profile and the LOCALHOST discovery range where the operator set none.

    Returns the profile file in force. Must run before rclpy.init (Fast DDS reads the variable once).
    """
    env = os.environ if environ is None else environ
    if not env.get(PROFILE_ENV):
        env[PROFILE_ENV] = str(config_path(*PROFILE_FILE))
    if not env.get(RANGE_ENV):
        env[RANGE_ENV] = 'LOCALHOST'
    return env[PROFILE_ENV]
