"""`acme-description`: print (or write) ACME's URDF for the configured kinematic model and mount.

The URDF is generated from ``config/kinematics.yaml`` (chain and joint limits) and
``config/description.yaml`` (mount pose, frame prefix), so it always matches the kinematics the
graph runs. ``src/acme_description/urdf/acme.urdf`` is this program's output with the shipped
configuration (a test keeps it current). On a ROS install: ``ros2 run acme_description description``.

Exit status: 0 written, 2 bad configuration or arguments.
"""
import sys
from pathlib import Path

from acme_common.cli import EXIT_BROKEN_PIPE, exits_quietly_on_closed_pipe, program_parser

from .config import load_description_settings, load_kinematic_model
from .model import robot_description

__all__ = ['main']


@exits_quietly_on_closed_pipe
def main(argv=None):
    """Entry point of ``acme-description``."""
    parser = program_parser('acme-description', 'acme_description', __doc__.split('\n\n')[0],
                            {0: 'written', 2: 'bad configuration or arguments',
                             EXIT_BROKEN_PIPE: 'the reader closed the pipe'})
    parser.add_argument('--kinematics', type=Path, help='kinematics params file (default config/kinematics.yaml)')
    parser.add_argument('--config', type=Path, help='description params file (default config/description.yaml)')
    parser.add_argument('--prefix', help='frame prefix (default: frame_prefix of the description file)')
    parser.add_argument('-o', '--output', type=Path, help='write here instead of standard output')
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    try:
        geometry, limits = load_kinematic_model(args.kinematics)
        settings = load_description_settings(args.config)
    except (OSError, ValueError) as error:
        print(f'acme-description: {error}', file=sys.stderr)
        return 2
    prefix = settings.frame_prefix if args.prefix is None else args.prefix
    text = robot_description(geometry, limits, settings.mount, prefix=prefix)
    if args.output:
        args.output.write_text(text)
    else:
        sys.stdout.write(text)
    return 0


if __name__ == '__main__':
    sys.exit(main())
