"""Keys of results by height: exact, so that close heights (0.2 and 0.2004 m) never share one."""


def height_key(height_m: float) -> str:
    """The height's shortest exact decimal form, e.g. "0.2", "0.2004" (repr of the float)."""
    return repr(float(height_m))
