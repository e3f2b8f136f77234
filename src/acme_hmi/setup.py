"""ament_python package acme_hmi: installs into lib/acme_hmi for `ros2 run`, or into a venv's bin/."""
from glob import glob

from setuptools import find_packages, setup

package_name = 'acme_hmi'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    # The web application's assets ship inside the Python package: the panel fetches nothing from outside.
    package_data={package_name: ['static/*']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        # Its configuration files (config/<concern>.yaml; acme_common.config_files finds them here).
        ('share/' + package_name + '/config', sorted(glob('config/*.yaml'))),
    ],
    install_requires=['setuptools'],
    zip_safe=False,
    maintainer='ACME cell maintainers',
    maintainer_email='maintainers@acme-cell.example.org',
    description='Operator panel of ACME: an offline web application served by a client node of the graph.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'hmi = acme_hmi.hmi_node:main',
            'acme-hmi = acme_hmi.hmi_node:main',
        ],
    },
)
