"""Progress lines of a study run."""

import sys
import time

from models import interrupts


class Progress:
    """Progress lines on stderr: elapsed time, then what is being done. Each step of a run reports here, so each
    is also where a signal that a library swallowed (its KeyboardInterrupt caught, the signal recorded: models/
    interrupts.py) ends the run, instead of the run going on as if none had come."""

    def __init__(self, stream=None):
        self.start = time.perf_counter()
        self.stream = sys.stderr if stream is None else stream

    def __call__(self, message: str) -> None:
        interrupts.raise_if_requested()
        print(f"[{time.perf_counter() - self.start:6.1f} s] {message}", file=self.stream, flush=True)

    @property
    def elapsed_s(self) -> float:
        return time.perf_counter() - self.start
