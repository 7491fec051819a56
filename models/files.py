"""Reading input files: one place for every file error, named before any computation.

Every input file of the suite (parameter sets, slab-bridge descriptions) is TOML in
UTF-8 and goes through read_toml; a file may name another (based_on, parameters) by a
path relative to itself or by the name of a set shipped in models/data/ (resolve_named_file).
"""

import functools
import hashlib
import tomllib
from pathlib import Path

from .errors import ParameterError

DATA_DIR = Path(__file__).resolve().parent / "data"
SHIPPED_DIR = DATA_DIR / "papers"      # the published cases (each value with its source in the paper)
CASES_DIR = DATA_DIR / "cases"         # verification cases and a user's bridge (tests/ runs them)
SWEEPS_DIR = DATA_DIR / "sweeps"       # sweep specs (python -m compare.sweep --spec)
NAMED_DIRS = (SHIPPED_DIR, CASES_DIR)  # where a file is found by its name alone


def shipped_file(name: str) -> Path:
    """Path of a parameter file shipped in models/data/ by its name (e.g. "tan2017_section41",
    "nonmonotonic_deck"), or a ParameterError listing them."""
    stem = name.removesuffix(".toml")
    path = next((folder / f"{stem}.toml" for folder in NAMED_DIRS if (folder / f"{stem}.toml").is_file()), None)
    if path is None:
        shipped = sorted(p.stem for folder in NAMED_DIRS for p in folder.glob("*.toml"))
        raise ParameterError(f"no parameter set named {name!r}; shipped (in {DATA_DIR}): {', '.join(shipped)}")
    return path


def read_toml(path, what: str = "parameter file") -> dict:
    """The TOML document at path; a ParameterError naming the file and what is wrong with it."""
    path = Path(path)
    if path.is_dir():
        raise ParameterError(f"{path}: is a directory; expected a {what} (TOML)")
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        raise ParameterError(f"{path}: {what} not found") from None
    except OSError as error:
        raise ParameterError(f"{path}: cannot read the {what} ({error.strerror})") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as error:
        raise ParameterError(f"{path}: not UTF-8 text (byte {error.start}); expected a {what} in UTF-8 TOML") from None
    try:
        return _copied(_parsed(text))  # a copy: the caller may change its document
    except tomllib.TOMLDecodeError as error:
        raise ParameterError(f"{path}: not valid TOML ({error})") from None


@functools.lru_cache(maxsize=64)
def _parsed(text: str) -> dict:
    """A TOML text's document, parsed once per text (a sweep reads its base file for each of its cases)."""
    return tomllib.loads(text)


def _copied(value):
    """A TOML value's copy: its tables and arrays new, its scalars (immutable) shared."""
    if isinstance(value, dict):
        return {key: _copied(item) for key, item in value.items()}
    if isinstance(value, list):
        return [_copied(item) for item in value]
    return value


def resolve_named_file(referring: Path, key: str, value) -> Path:
    """The file that `key = value` in the file `referring` names: a path relative to it, or a shipped set."""
    if not isinstance(value, str) or not value.strip():
        raise ParameterError(f"{referring}: {key} = {value!r}: expected a file name (a path relative to this "
                             "file, or a shipped set such as \"tan2017_section41\")")
    relative = (Path(referring).parent / value)
    if relative.is_file():
        return relative.resolve()
    if relative.is_dir():
        raise ParameterError(f"{referring}: {key} = {value!r} is a directory; expected a parameter file")
    if "/" not in value and "\\" not in value:
        try:
            return shipped_file(value)
        except ParameterError as error:
            raise ParameterError(f"{referring}: {key} = {value!r}: not a file next to it; {error}") from None
    raise ParameterError(f"{referring}: {key} = {value!r}: file not found (paths are relative to {referring})")


def sha256_of(path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()
