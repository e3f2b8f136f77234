"""ament_python package acme_ur: installs into lib/acme_ur for `ros2 run`, or into a venv's bin/."""
from setuptools import find_packages, setup

package_name = 'acme_ur'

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
    description='ACME next to a Universal Robots cobot: a mock UR (ur_robot_driver interfaces) and the cell example.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'ur_mock = acme_ur.ur_mock:main',
            'acme-ur-mock = acme_ur.ur_mock:main',
            'ur_cell = acme_ur.ur_cell:main',
            'acme-ur-cell = acme_ur.ur_cell:main',
        ],
    },
)
