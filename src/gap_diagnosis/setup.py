"""Build script of the gap_diagnosis ament_python package."""

from setuptools import find_packages, setup

PACKAGE = 'gap_diagnosis'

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
    description=(
        'The sim-to-real gap diagnosis: where CEA and bench disagree, which unmodelled effect causes it, '
        'how far it shrinks.'
    ),
    license='Apache-2.0',
)
