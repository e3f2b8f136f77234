"""ament_python package acme_avc: installs into lib/acme_avc for `ros2 run`, or into a venv's bin/."""
from glob import glob

from setuptools import find_packages, setup

package_name = 'acme_avc'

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
    package_data={'acme_avc.structure': ['data/*']},
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='ACME cell maintainers',
    maintainer_email='maintainers@acme-cell.example.org',
    description='Structural dynamics model of ACME and the active vibration control node (voice coil damper).',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'avc = acme_avc.avc_node:main',
            'acme-avc = acme_avc.avc_node:main',
            'acme-structure = acme_avc.structure_cli:main',
            'acme-stiffness-id = acme_avc.identification_cli:main',
            'acme-avc-compare = acme_avc.compare_cli:main',
            'avc_identify = acme_avc.identify_cli:main',
            'acme-avc-identify = acme_avc.identify_cli:main',
        ],
    },
)
