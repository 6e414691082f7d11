"""Build script of the brake_bench_drivers ament_python package."""

from setuptools import find_packages, setup

PACKAGE = 'brake_bench_drivers'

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
    description='Driver nodes of the brake bench (CAN pressure/speed/temperature, DAQ audio/vibration) with hardware, file replay and simulated-bench backends.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'bench_drivers = brake_bench_drivers.nodes.bench_drivers:main',
            'can_driver = brake_bench_drivers.nodes.can_driver:main',
            'daq_driver = brake_bench_drivers.nodes.daq_driver:main',
        ],
    },
)
