"""The suite's error types, where every package may import them: ParameterError (bad input: it names the origin,
file or option, the item, its value and what was expected) and EngineError (an engine failed)."""


class ParameterError(ValueError):
    """A parameter file, override or run input holds a value the models cannot accept."""


def check_known_keys(path, table: dict, keys, where: str, error: type = ParameterError) -> None:
    """An `error` naming the first key of `table` (the TOML table `where` of `path`) that is not one of `keys`."""
    unknown = sorted(set(table) - set(keys))
    if unknown:
        raise error(f"{path}: unknown key {where}.{unknown[0]}; expected some of {', '.join(keys)}")


class EngineError(RuntimeError):
    """An engine failed; the message names the engine and the time it reached."""

    def __init__(self, engine: str, time_s: float, reason: str):
        super().__init__(f"{engine}: {reason} (simulation reached t = {time_s:.6g} s)")
        self.engine = engine
        self.time_s = time_s
        self.reason = reason
