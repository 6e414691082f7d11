"""Build script of the bench_live ament_python package."""

from setuptools import find_packages, setup

PACKAGE = 'bench_live'

setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + PACKAGE]),
        ('share/' + PACKAGE, ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='Brake bench developers',
    maintainer_email='nvh-bench@example.com',
    description='Live view of the bench: a read-only Foxglove WebSocket bridge and the terminal monitor screen.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'bridge = bench_live.nodes.bridge:main',
        ],
    },
)
