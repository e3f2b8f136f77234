"""Starts the workspace's colcon build as soon as its test module is collected (see ColconBuild)."""
import shutil
import tempfile


def pytest_collection_finish(session):
    if any(item.nodeid.split('::')[0].endswith('test_colcon_install.py') for item in session.items):
        from .test_colcon_install import ColconBuild

        session.config.colcon_build = ColconBuild(tempfile.mkdtemp(prefix='acme-colcon-'))


def pytest_sessionfinish(session):
    build = getattr(session.config, 'colcon_build', None)
    if build is not None:
        build.stop()
        shutil.rmtree(build.base, ignore_errors=True)
