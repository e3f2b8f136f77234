"""ament_python package acme_kinematics: installs into lib/acme_kinematics for `ros2 run`, or into a venv's bin/."""
from glob import glob

from setuptools import find_packages, setup

package_name = 'acme_kinematics'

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
    description='Forward and inverse pose kinematics of ACME (modified DH + CoreXY), as a library and as ROS services.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'kinematics = acme_kinematics.kinematics_node:main',
            'acme-kinematics = acme_kinematics.kinematics_node:main',
            'reachable_normals = acme_kinematics.reach_cli:main',
            'acme-reachable-normals = acme_kinematics.reach_cli:main',
        ],
    },
)
