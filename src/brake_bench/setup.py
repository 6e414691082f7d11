"""Build script of the brake_bench ament_python package."""

import os

from setuptools import find_packages, setup

PACKAGE = 'brake_bench'
CONFIG = os.path.join('..', '..', 'config')


def config_files():
    """config/ of the workspace into share/brake_bench/config/ (same tree), for system installs and ros2 launch."""
    out = []
    for folder, _dirs, files in sorted(os.walk(CONFIG)):
        keep = sorted(os.path.join(folder, f) for f in files if not f.startswith('.'))
        if keep:
            out.append(
                (os.path.normpath(os.path.join('share', PACKAGE, 'config', os.path.relpath(folder, CONFIG))), keep)
            )
    return out


setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + PACKAGE]),
        ('share/' + PACKAGE, ['package.xml']),
        ('share/' + PACKAGE + '/launch', ['launch/bench.launch.py']),
        *config_files(),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='Brake bench developers',
    maintainer_email='nvh-bench@example.com',
    description='Bench controller, rosbag2 recorder and playback, bring-up, the brake-bench command line and reports.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'brake-bench = brake_bench.cli:main',
            'controller = brake_bench.nodes.controller:main',
            'recorder = brake_bench.nodes.recorder:main',
            'player = brake_bench.nodes.player:main',
        ],
    },
)
