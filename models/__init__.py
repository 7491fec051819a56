"""Parameter sets (one TOML file per source case) and the result type shared by all models.

The names below are imported on first use (PEP 562), so that `models.interrupts` can be
imported before anything heavy when a command starts.
"""

import importlib

_EXPORTS = {
    "ParameterError": "errors", "builtin_parameter_file": "loading", "load_parameters": "loading",
    "parse_override": "loading", "Bridge": "parameters", "BumpTest": "parameters", "ParameterSet": "parameters",
    "Vehicle": "parameters", "ContactEvents": "contact", "TireEvents": "contact", "Response": "response",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    if name in _EXPORTS:
        return getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
    raise AttributeError(f"module 'models' has no attribute {name!r}")
