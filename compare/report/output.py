"""Outputs that cannot lie: a report is a set of files that appears whole or not at all.

ReportSet writes every file of a report into a hidden staging directory beside the
final one, writes a manifest with the files' SHA-256 last, then swaps the staging
directory into place in one step (Linux renameat2 RENAME_EXCHANGE; elsewhere two
renames, recovered at the next run). A reader finds the old complete set or the new
one, never a mix; an interrupted run leaves no partial files behind (and the next run
removes those of a killed one). A lock on the output folder makes a second run into
it wait. Files and folders get the modes of the user's umask.
"""

import csv
import ctypes
import fcntl
import hashlib
import json
import os
import shutil
import sys
import tempfile
from pathlib import Path

import numpy as np

from models import interrupts
from models.cli import json_default

MANIFEST = "manifest.json"
RENAME_EXCHANGE = 2


def umask_mode(base: int = 0o777) -> int:
    current = os.umask(0)
    os.umask(current)
    return base & ~current


class ReportSet:
    """with ReportSet(parent, "bump_audit") as files: files.path("x.pdf") ...; files.commit()."""

    def __init__(self, parent, name: str, announce=lambda message: print(message, file=sys.stderr)):
        self.parent, self.name, self.announce = Path(parent), name, announce
        self.final = self.parent / name
        self.staging = None
        self.committed = False
        self._lock = None

    def __enter__(self) -> "ReportSet":
        self.parent.mkdir(parents=True, exist_ok=True, mode=umask_mode())
        self._lock = os.open(self.parent, os.O_RDONLY)
        try:
            fcntl.flock(self._lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            self.announce(f"waiting: another run is writing into {self.parent}")
            fcntl.flock(self._lock, fcntl.LOCK_EX)
        try:
            self._recover()
            with interrupts.deferred():  # the folder made and recorded in one step: a signal is raised after
                self.staging = Path(tempfile.mkdtemp(prefix=f".{self.name}.", suffix=".partial", dir=self.parent))
            os.chmod(self.staging, umask_mode())
        except BaseException:  # __exit__ is not called when __enter__ raises
            self.__exit__(None, None, None)
            raise
        return self

    def path(self, filename: str) -> Path:
        return self.staging / filename

    def commit(self) -> None:
        """Write the manifest last, then put the set in place of the old one in one step."""
        entries = {p.name: {"bytes": p.stat().st_size, "sha256": hashlib.sha256(p.read_bytes()).hexdigest()}
                   for p in sorted(self.staging.iterdir())}
        (self.staging / MANIFEST).write_text(json.dumps({"files": entries}, indent=2))
        replaced = None  # where the old set is once the new one is in place
        try:
            with interrupts.deferred():  # the set put in place and recorded as committed in one step
                if not self.final.exists():
                    os.rename(self.staging, self.final)
                elif _exchange(self.staging, self.final):
                    replaced = self.staging
                else:
                    old = self.staging.with_suffix(".old")
                    os.rename(self.final, old)
                    os.rename(self.staging, self.final)
                    replaced = old
                self.committed = True
        finally:  # a signal deferred to the block's end still leaves no old set behind
            if replaced is not None:
                shutil.rmtree(replaced)

    def __exit__(self, *_exc_info) -> None:
        """Remove the staging folder: the partial new set, or after the exchange the rest of the old one."""
        try:
            if self.staging is not None and self.staging.exists():
                shutil.rmtree(self.staging)
        finally:
            if self._lock is not None:
                os.close(self._lock)  # releases the lock

    def _recover(self) -> None:
        """Remove what killed runs left: partial sets; restore a set caught between two renames."""
        for stale in self.parent.glob(f".{self.name}.*.partial"):
            shutil.rmtree(stale, ignore_errors=True)
        for old in self.parent.glob(f".{self.name}.*.old"):
            if self.final.exists():
                shutil.rmtree(old, ignore_errors=True)
            else:
                os.rename(old, self.final)


def _exchange(first: Path, second: Path) -> bool:
    """Swap two paths atomically (Linux renameat2); False where the system has no such call."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        renameat2 = libc.renameat2
    except (OSError, AttributeError):
        return False
    at_cwd = -100
    result = renameat2(at_cwd, os.fsencode(first), at_cwd, os.fsencode(second), RENAME_EXCHANGE)
    return result == 0


def write_json(path: Path, data) -> None:
    """JSON with no NaN or infinity (allow_nan=False: a non-finite number is an error, never written)."""
    text = json.dumps(data, indent=2, default=json_default, allow_nan=False)
    Path(path).write_text(text)


CSV_BLOCK_ROWS = 2000  # rows formatted at once: one %-format over a block (1.5 x numpy's savetxt, row by row)


def write_csv(path: Path, columns: dict[str, np.ndarray]) -> None:
    """Columns as CSV, numbers round-trip exact (17 significant digits, numpy savetxt's "%.17g" text)."""
    names = list(columns)
    arrays = [np.asarray(columns[n]) for n in names]
    with open(path, "w", newline="") as handle:
        if arrays and all(a.dtype.kind in "fiu" for a in arrays):
            handle.write(",".join(names) + "\n")
            table = np.column_stack(arrays).astype(float)
            row = ",".join(["%.17g"] * table.shape[1]) + "\n"
            for start in range(0, len(table), CSV_BLOCK_ROWS):
                block = table[start:start + CSV_BLOCK_ROWS]
                handle.write(row * len(block) % tuple(block.ravel().tolist()))
            return
        writer = csv.writer(handle)
        writer.writerow(names)
        writer.writerows(zip(*(a.tolist() for a in arrays)))
