"""ament_python package acme_sequencer: installs into lib/acme_sequencer for `ros2 run`, or into a venv's bin/."""
from glob import glob

from setuptools import find_packages, setup

package_name = 'acme_sequencer'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        # Its configuration files (config/<concern>.yaml; acme_common.config_files finds them here).
        ('share/' + package_name + '/config', sorted(glob('config/*.yaml'))),
        # The repository's sample poses files, so that the cell demo runs from an install too.
        ('share/' + package_name + '/samples', glob('../../samples/*.*')),
        ('share/' + package_name + '/samples/bad', glob('../../samples/bad/*.*')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='ACME cell maintainers',
    maintainer_email='maintainers@acme-cell.example.org',
    description='Drilling-sequence action server of ACME, poses files, hole journal and the drill command.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'sequencer = acme_sequencer.sequencer_node:main',
            'acme-sequencer = acme_sequencer.sequencer_node:main',
            'drill = acme_sequencer.drill_cli:main',
            'acme-drill = acme_sequencer.drill_cli:main',
            'cell = acme_sequencer.cell:main',
            'acme-cell = acme_sequencer.cell:main',
        ],
    },
)
