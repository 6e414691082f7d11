"""Build script of the modal_analysis ament_python package."""

from setuptools import find_packages, setup

PACKAGE = 'modal_analysis'

setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + PACKAGE]),
        ('share/' + PACKAGE, ['package.xml']),
    ],
    install_requires=['setuptools'],
    entry_points={'console_scripts': ['ema = modal_analysis.nodes.ema:main']},
    zip_safe=True,
    maintainer='Brake bench developers',
    maintainer_email='nvh-bench@example.com',
    description='Experimental modal analysis from impact-hammer tests: FRFs, poles (LSCF), mode shapes, MAC.',
    license='Apache-2.0',
)
