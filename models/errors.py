"""The one error type of bad input: it names the origin (file or option), the item, its value and what was expected."""


class ParameterError(ValueError):
    """A parameter file, override or run input holds a value the models cannot accept."""
