"""Play ``core_scenario.STEPS`` and print the transcript (CPython or MicroPython)."""
import gc

import core_scenario

session = core_scenario.Session()
for name, change, milliseconds in core_scenario.STEPS:
    change(session)
    status = b''
    while milliseconds > 0:    # in chunks: the WASI build collects safely only here (run_micropython.py)
        status = session.run(min(milliseconds, 100)) or status
        milliseconds -= 100
        gc.collect()
    session.line(name, status)
print('scenario done')
