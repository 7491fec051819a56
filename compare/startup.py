"""The first thing a report-writing command does (compare.run, compare.sweep): signals become interrupts.

Imported before anything heavy, so that a SIGINT or SIGTERM while the suite's modules are
still being imported ends the run like any later signal: one line and exit 130, not a
KeyboardInterrupt traceback (or the ImportError an extension reports when it is interrupted
in its own start-up). main() then installs the recording handler of models/interrupts.py.
"""

import os
import signal
import sys

INTERRUPTED = 130
_received = []


def _signal(signum, _frame):
    _received.append(signum)
    raise KeyboardInterrupt(f"signal {signum}")


def _uncaught(kind, error, trace):
    if issubclass(kind, KeyboardInterrupt) or (issubclass(kind, ImportError) and _received):
        print("interrupted: nothing written", file=sys.stderr)
        os._exit(INTERRUPTED)
    sys.__excepthook__(kind, error, trace)


def guard(module_name: str) -> None:
    """When `module_name` runs as the program (__main__), catch a signal that arrives while it imports."""
    if module_name == "__main__":
        sys.excepthook = _uncaught
        for number in (signal.SIGINT, signal.SIGTERM):
            signal.signal(number, _signal)
