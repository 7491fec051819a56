"""Progress lines of a study run."""

import sys
import time


class Progress:
    """Progress lines on stderr: elapsed time, then what is being done."""

    def __init__(self, stream=None):
        self.start = time.perf_counter()
        self.stream = sys.stderr if stream is None else stream

    def __call__(self, message: str) -> None:
        print(f"[{time.perf_counter() - self.start:6.1f} s] {message}", file=self.stream, flush=True)

    @property
    def elapsed_s(self) -> float:
        return time.perf_counter() - self.start
