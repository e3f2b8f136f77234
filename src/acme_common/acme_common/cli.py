"""What every ``acme-*`` program does the same way: ``--version``, exit codes in ``--help``, quiet pipes.

Pure Python (no rclpy), so that a program answers ``--help`` and ``--version`` before ROS starts.
"""
import argparse
import functools
import os
import subprocess
import sys
from importlib import metadata
from pathlib import Path

__all__ = ['EXIT_BROKEN_PIPE', 'program_parser', 'version_string', 'exits_quietly_on_closed_pipe']

EXIT_BROKEN_PIPE = 141  # 128 + SIGPIPE, what a shell reports for a program killed by a closed pipe


def version_string(package):
    """``<package> <version>``, plus ``git describe`` when the package runs from a git checkout."""
    try:
        version = metadata.version(package)
    except metadata.PackageNotFoundError:
        version = 'unknown'
    text = f'{package} {version}'
    try:
        source_dir = Path(sys.modules[package].__file__).resolve().parent
    except (KeyError, AttributeError, TypeError):
        return text
    try:
        described = subprocess.run(['git', '-C', str(source_dir), 'describe', '--always', '--dirty', '--tags'],
                                   capture_output=True, text=True, timeout=5)
    except (OSError, subprocess.SubprocessError):
        return text
    if described.returncode == 0 and described.stdout.strip():
        text += f' (git {described.stdout.strip()})'
    return text


class _VersionAction(argparse.Action):
    """``--version``: works out the version only when asked (``git describe`` costs a process)."""

    def __init__(self, option_strings, package, dest=argparse.SUPPRESS, **kwargs):
        super().__init__(option_strings, dest=dest, nargs=0, default=argparse.SUPPRESS,
                         help="show the program's version (package version, git describe) and exit", **kwargs)
        self.package = package

    def __call__(self, parser, namespace, values, option_string=None):
        print(version_string(self.package))      # on stdout, as argparse's own version action
        parser.exit()


def program_parser(prog, package, description, exit_codes, epilog=''):
    """An ArgumentParser with ``--version`` and the exit codes listed at the end of ``--help``.

    Parameters
    ----------
    prog : str
        Program name, e.g. ``acme-drill``.
    package : str
        Python package whose version ``--version`` prints (imported already).
    description : str
        First paragraph of ``--help``.
    exit_codes : dict of int to str
        Exit status -> meaning.
    epilog : str
        Text placed before the exit codes.
    """
    codes = '\n'.join(f'  {code:<4d} {meaning}' for code, meaning in sorted(exit_codes.items()))
    parser = argparse.ArgumentParser(prog=prog, description=description,
                                     epilog=(epilog.rstrip() + '\n\n' if epilog else '') + 'exit status:\n' + codes,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--version', action=_VersionAction, package=package)
    return parser


def exits_quietly_on_closed_pipe(main):
    """Wrap an entry point so that a reader closing the pipe (``| head``) ends it without a traceback."""
    @functools.wraps(main)
    def wrapper(*args, **kwargs):
        try:
            status = main(*args, **kwargs)
            sys.stdout.flush()
            return status
        except BrokenPipeError:
            # Python flushes stdout again at exit; point it at /dev/null so that flush cannot fail too.
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
            return EXIT_BROKEN_PIPE
    return wrapper
