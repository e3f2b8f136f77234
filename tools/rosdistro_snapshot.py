#!/usr/bin/env python3
"""Refresh tests/workspace/data/rosdistro/ from a git clone of ros/rosdistro (what the package.xml test reads).

Keeps, of the commit given: every key of rosdep/base.yaml and rosdep/python.yaml with only its
``ubuntu`` rule (Jazzy's Tier 1 platform), and the names of the packages released into Jazzy
(jazzy/distribution.yaml). Usage: tools/rosdistro_snapshot.py /path/to/rosdistro [COMMIT]
"""
import json
import pathlib
import subprocess
import sys

import yaml

OUT = pathlib.Path(__file__).resolve().parents[1] / 'tests' / 'workspace' / 'data' / 'rosdistro'


def _show(repo, commit, path):
    return yaml.safe_load(subprocess.run(['git', '-C', repo, 'show', f'{commit}:{path}'], check=True,
                                         capture_output=True, text=True).stdout)


def main(repo, commit='HEAD'):
    commit = subprocess.run(['git', '-C', repo, 'rev-parse', commit], check=True, capture_output=True,
                            text=True).stdout.strip()
    date = subprocess.run(['git', '-C', repo, 'show', '-s', '--format=%cI', commit], check=True, capture_output=True,
                          text=True).stdout.strip()
    keys = {}
    for name in ('base', 'python'):
        rules = _show(repo, commit, f'rosdep/{name}.yaml')
        keys[name] = {key: (rule or {}).get('ubuntu') for key, rule in sorted(rules.items())}
    released = set()
    for repository, entry in _show(repo, commit, 'jazzy/distribution.yaml')['repositories'].items():
        release = entry.get('release')
        if release:
            released.update(release.get('packages', [repository]))
    OUT.mkdir(parents=True, exist_ok=True)
    for name, rules in keys.items():
        # One key a line: the file stays greppable and its diffs readable.
        lines = [f'{json.dumps(key)}: {json.dumps(rule, sort_keys=True)}' for key, rule in rules.items()]
        (OUT / f'rosdep-{name}-ubuntu.yaml').write_text(
            f'# ros/rosdistro {commit} ({date}) rosdep/{name}.yaml: every key, its ubuntu rule only\n'
            + '\n'.join(lines) + '\n')
    (OUT / 'jazzy-packages.txt').write_text(
        f'# ros/rosdistro {commit} ({date}) jazzy/distribution.yaml: the released package names\n'
        + '\n'.join(sorted(released)) + '\n')


if __name__ == '__main__':
    main(*sys.argv[1:])
