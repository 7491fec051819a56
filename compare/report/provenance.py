"""Where a report came from: software versions, the git commit, the date."""

import datetime
import functools
import hashlib
import platform
import subprocess
from importlib import metadata
from pathlib import Path

PACKAGES = ("numpy", "scipy", "matplotlib", "exudyn", "mujoco")


def tool_version() -> str:
    try:
        return metadata.version("bump-audit")
    except metadata.PackageNotFoundError:
        return "unknown (not installed)"


def software_versions() -> dict[str, str]:
    versions = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = "not installed"
    return versions


def git_commit() -> str:
    """The checkout's commit (with '+changes' when the tree is dirty), or 'unknown'."""
    root = Path(__file__).resolve().parents[2]
    try:
        commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=root,
                               capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return commit + ("+changes" if dirty else "")


MODEL_PACKAGES = ("models", "analytic", "multibody")


@functools.cache
def model_code_sha256() -> str:
    """A hash of the source of every package a result depends on (models/, analytic/, multibody/,
    and the sweep's case runner): a cached result is reused only by the code that made it."""
    root = Path(__file__).resolve().parents[2]
    files = sorted(path for package in MODEL_PACKAGES for path in (root / package).rglob("*.py"))
    files += [root / "compare" / "sweep" / "cases.py", root / "compare" / "registry.py"]
    digest = hashlib.sha256()
    for path in files:
        digest.update(str(path.relative_to(root)).encode() + b"\0" + path.read_bytes())
    return digest.hexdigest()


def utc_now() -> str:
    return datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M:%S UTC")
