"""Parameter sets (one TOML file per source case) and the result type shared by all models."""

from .errors import ParameterError
from .loading import builtin_parameter_file, load_parameters, parse_override
from .parameters import Bridge, BumpTest, ParameterSet, Vehicle
from .contact import ContactEvents, TireEvents
from .response import Response

__all__ = [
    "Bridge", "BumpTest", "ContactEvents", "ParameterError", "ParameterSet", "Response",
    "TireEvents", "Vehicle", "builtin_parameter_file", "load_parameters", "parse_override",
]
