"""ament_python package acme_recorder: installs into lib/acme_recorder for `ros2 run`, or into a venv's bin/."""
from setuptools import find_packages, setup

package_name = 'acme_recorder'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='ACME cell maintainers',
    maintainer_email='maintainers@acme-cell.example.org',
    description='Records ACME jobs as rosbag2 directories with MCAP storage, one per job or on demand.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'record = acme_recorder.record_cli:main',
            'acme-record = acme_recorder.record_cli:main',
        ],
    },
)
