"""Build script of the squeal_detector ament_python package."""

from setuptools import find_packages, setup

PACKAGE = 'squeal_detector'

setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    package_data={PACKAGE: ['templates/*.j2']},
    include_package_data=True,
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + PACKAGE]),
        ('share/' + PACKAGE, ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='Brake bench developers',
    maintainer_email='nvh-bench@example.com',
    description='Squeal detection: STFT peaks, SPL and dB(A), SAE J2521 squeal events, live node and offline analysis.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'detector = squeal_detector.nodes.detector:main',
        ],
    },
)
