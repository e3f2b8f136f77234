"""Builds ``acme_avc._cstep`` (the compiled step, :mod:`acme_avc.compiled`) with cffi: ``make env`` runs it.

    .venv/bin/python src/acme_avc/acme_avc/cstep/build.py

cffi's API mode: gcc compiles avc_step.c with the generated wrapper into an extension module,
written next to the package's sources (the packages are installed editable) under ``build/cstep``
first. Without it the pure-Python step runs (``step: auto``).
"""
from pathlib import Path
import shutil
import sys

import cffi

HERE = Path(__file__).resolve().parent
PACKAGE = HERE.parent
ROOT = PACKAGE.parents[2]


def builder():
    """The cffi builder: the declarations of avc_step.h, the event callback into Python."""
    ffi = cffi.FFI()
    header = (HERE / 'avc_step.h').read_text()
    # cffi's parser takes declarations only: drop the preprocessor lines, give the array sizes.
    declarations = '\n'.join(line for line in header.splitlines() if not line.startswith('#'))
    ffi.cdef(declarations.replace('AVC_MAX_HARMONICS', '8').replace('AVC_MAX_HISTORY', '16'))
    ffi.cdef('extern "Python" void avc_event(void *, int);')
    ffi.set_source('acme_avc._cstep', '#include "avc_step.h"', sources=[str(HERE / 'avc_step.c')],
                   include_dirs=[str(HERE)], libraries=['m'],
                   # No FMA contraction, no fast math: the same doubles as the Python reference.
                   extra_compile_args=['-O2', '-ffp-contract=off', '-fno-fast-math', '-Wall'])
    return ffi


def main():
    tmp = ROOT / 'build' / 'cstep'
    tmp.mkdir(parents=True, exist_ok=True)
    built = Path(builder().compile(tmpdir=str(tmp), verbose=False))
    target = PACKAGE / built.name
    shutil.copyfile(built, target)
    print(f'acme_avc._cstep: {target.relative_to(ROOT)}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
