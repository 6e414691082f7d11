"""Build script of the cea_predictor ament_python package."""

from setuptools import find_packages, setup

PACKAGE = 'cea_predictor'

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
    description='Reduced-order complex eigenvalue analysis of the brake, CEA tables, Abaqus import and the predictor node.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'predictor = cea_predictor.nodes.predictor:main',
        ],
    },
)
