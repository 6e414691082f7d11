"""Build script of the brake_bench_ros ament_python package."""

from setuptools import find_packages, setup

PACKAGE = 'brake_bench_ros'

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
    description='ROS glue shared by every bench node: topic names, QoS profiles, node runner with clean shutdown.',
    license='Apache-2.0',
)
