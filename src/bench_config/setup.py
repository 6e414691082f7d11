"""Build script of the bench_config ament_python package."""

from setuptools import find_packages, setup

PACKAGE = 'bench_config'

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
    description='What every bench package shares, ROS-free: where config/ lives, units and constants, the error base.',
    license='Apache-2.0',
)
