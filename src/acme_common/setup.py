"""ament_python package acme_common: the Python helpers every ACME node shares (no interfaces, no nodes)."""
from setuptools import find_packages, setup

package_name = 'acme_common'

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
    description='Python helpers shared by the ACME nodes: joint names, conversions, graph and domain set-up, config files.',
    license='Apache-2.0',
)
