"""Every program the READMEs tell a user to type, and every ``acme-*`` console script, is in the venv's bin/ and
answers --help (listing its exit codes) and --version."""
import ast
import re
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
VENV_BIN = Path(sys.prefix) / 'bin'
READMES = [ROOT / 'README.md', *sorted((ROOT / 'src').glob('*/README.md'))]
_FENCED = re.compile(r'^```[^\n]*\n(.*?)^```', re.M | re.S)
_PROGRAM = re.compile(r'(?:\.venv/bin/|(?<![\w./-]))(acme-[a-z0-9-]+|[a-z][a-z0-9_-]*)')


def programs_named_in(text):
    """``.venv/bin/<name>`` anywhere in a code block, and ``acme-<name>`` where a command starts."""
    names = set()
    for block in _FENCED.findall(text):
        names.update(re.findall(r'\.venv/bin/([A-Za-z0-9_-]+)', block))
        for line in block.splitlines():
            command = line.split('#', 1)[0].strip()
            for part in re.split(r'&&|\|\||[|;]', command):
                words = part.split()
                if words and re.fullmatch(r'acme-[a-z0-9-]+', words[0]):
                    names.add(words[0])
    return names


def test_the_parser_finds_what_a_reader_would_type():
    text = '```sh\n.venv/bin/acme-x --a\nacme-y --b   # acme-not-a-command\ncd x && acme-z\n```\nacme-prose\n'
    assert programs_named_in(text) == {'acme-x', 'acme-y', 'acme-z'}


def acme_console_scripts():
    names = set()
    for setup in (ROOT / 'src').glob('*/setup.py'):
        for node in ast.walk(ast.parse(setup.read_text())):
            if isinstance(node, ast.keyword) and node.arg == 'entry_points':
                names.update(s.split('=')[0].strip() for s in ast.literal_eval(node.value)['console_scripts'])
    return {name for name in names if name.startswith('acme-')}


NAMED = sorted(set().union(acme_console_scripts(), *(programs_named_in(path.read_text()) for path in READMES)))


def test_the_readmes_name_the_main_programs():
    assert {'acme-cell', 'acme-drill', 'acme-echo', 'acme-bridge'} <= set(NAMED)


def _answers(name):
    results = []
    for flag in ('--help', '--version'):
        run = subprocess.run([str(VENV_BIN / name), flag], capture_output=True, text=True, timeout=180)
        results.append((flag, run.returncode, run.stdout, run.stderr))
    return results


@pytest.fixture(scope='module')
def answers():
    present = [name for name in NAMED if (VENV_BIN / name).is_file()]
    with ThreadPoolExecutor(max_workers=4) as pool:
        return dict(zip(present, pool.map(_answers, present)))


@pytest.mark.timeout(900)   # the fixture starts every program twice; on a busy 2-core host that takes minutes
@pytest.mark.parametrize('name', NAMED)
def test_program_exists_and_answers_help_and_version(name, answers):
    assert (VENV_BIN / name).is_file(), f'a README names {name}, but {VENV_BIN / name} does not exist'
    (_, help_status, help_text, help_err), (_, version_status, version_text, _) = answers[name]
    assert help_status == 0, help_err
    assert 'exit status:' in help_text, f'{name} --help does not list its exit codes'
    assert version_status == 0 and re.search(r'\d+\.\d+\.\d+', version_text), version_text
