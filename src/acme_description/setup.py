"""ament_python package acme_description: installs into lib/acme_description for `ros2 run`, or into a venv's bin/."""
from glob import glob

from setuptools import find_packages, setup

package_name = 'acme_description'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        # Its configuration files (config/<concern>.yaml; acme_common.config_files finds them here).
        ('share/' + package_name + '/config', sorted(glob('config/*.yaml'))),
        ('share/' + package_name + '/urdf', ['urdf/acme.urdf']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='ACME cell maintainers',
    maintainer_email='maintainers@acme-cell.example.org',
    description='Robot description of ACME (URDF from the kinematic model and Table 4-2), joint states in its '
                'joint names, and a state publisher for /tf and /tf_static.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'description = acme_description.description_cli:main',
            'acme-description = acme_description.description_cli:main',
            'state_publisher = acme_description.state_publisher:main',
            'acme-state-publisher = acme_description.state_publisher:main',
        ],
    },
)
