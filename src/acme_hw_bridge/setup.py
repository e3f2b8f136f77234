"""ament_python package acme_hw_bridge: installs into lib/acme_hw_bridge for `ros2 run`, or into a venv's bin/."""
from glob import glob

from setuptools import find_packages, setup

package_name = 'acme_hw_bridge'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        # Its configuration files (config/<concern>.yaml; acme_common.config_files finds them here).
        ('share/' + package_name + '/config', sorted(glob('config/*.yaml'))),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='ACME cell maintainers',
    maintainer_email='maintainers@acme-cell.example.org',
    description='Hardware bridge of ACME: simulated or serial backend (Dynamixel servos, load cell, vacuum, valves), interlocks, lifecycle node.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'bridge = acme_hw_bridge.bridge_node:main',
            'acme-bridge = acme_hw_bridge.bridge_node:main',
            'acme-echo = acme_hw_bridge.echo:main',
        ],
    },
)
