"""Options are validated as given: zero and other falsy values are never replaced by a default."""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).parent.parent
PACKAGES = ("analytic", "compare", "models", "multibody")


def args_or_defaults() -> list[str]:
    """Every `args.<name> or ...` in the product: a falsy option (0, '') silently becoming the default."""
    found = []
    for package in PACKAGES:
        for path in (ROOT / package).rglob("*.py"):
            for node in ast.walk(ast.parse(path.read_text(), str(path))):
                if isinstance(node, ast.BoolOp) and isinstance(node.op, ast.Or):
                    first = node.values[0]
                    if isinstance(first, ast.Attribute) and isinstance(first.value, ast.Name) \
                            and first.value.id == "args":
                        found.append(f"{path.relative_to(ROOT)}:{node.lineno} args.{first.attr} or ...")
    return found


def test_no_option_is_replaced_by_a_default_when_falsy():
    assert args_or_defaults() == []


@pytest.mark.parametrize("option, extra", [
    ("--sampling-rate", ["--study", "test-plan"]),
    ("--record-length", ["--study", "test-plan"]),
    ("--noise-density", ["--study", "test-plan"]),
    ("--max-height", []),
])
def test_zero_is_refused_with_the_option_named(option, extra):
    done = subprocess.run([sys.executable, "-m", "compare.run", *extra, option, "0", "--out", "/nonexistent"],
                          capture_output=True, text=True)
    assert done.returncode == 2 and option in done.stderr and "expected" in done.stderr, done.stderr
