"""The one error type of bad input: it names the origin (file or option), the item, its value and what was expected."""


class ParameterError(ValueError):
    """A parameter file, override or run input holds a value the models cannot accept."""


def check_known_keys(path, table: dict, keys, where: str, error: type = ParameterError) -> None:
    """An `error` naming the first key of `table` (the TOML table `where` of `path`) that is not one of `keys`."""
    unknown = sorted(set(table) - set(keys))
    if unknown:
        raise error(f"{path}: unknown key {where}.{unknown[0]}; expected some of {', '.join(keys)}")
