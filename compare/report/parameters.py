"""The parameters of a run: its rows (key, value, unit from the key's suffix, source) and their page."""

from compare.report.layout import FOOTER_BAND, ROW_HEIGHT, table

PARAMETERS_TOP = 0.94

UNIT_SUFFIXES = (("_kg_m3", "kg/m^3"), ("_kg_m2", "kg m^2"), ("_Nm2", "N m^2"), ("polar_inertias_kg_m", "kg m^2/m"),
                 ("_kg_m", "kg/m"), ("_N_s_m", "N s/m"), ("_m_s2", "m/s^2"), ("_m_s", "m/s"),
                 ("_N_m", "N/m"), ("_Nm", "N m"), ("_Pa", "Pa"), ("_kg", "kg"), ("_m4", "m^4"), ("_m2", "m^2"), ("_m", "m"),
                 ("_s", "s"), ("_Hz", "Hz"))


def unit_of(key: str) -> str:
    return next((unit for suffix, unit in UNIT_SUFFIXES if key.endswith(suffix)), "-")


def parameter_rows(params) -> list[dict]:
    return [{"key": key, "value": value, "unit": unit_of(key), "source": params.sources.get(key, "")}
            for key, value in params.values().items() if value is not None]


def parameters_page(figure, data, _histories):
    rows = [[p["key"], _value(p["value"]), p["unit"], p["source"]] for p in data["parameters"]]
    fits = (len(rows) + 1) * ROW_HEIGHT < PARAMETERS_TOP - FOOTER_BAND - 0.02
    table(figure, ["parameter", "value", "unit", "source"], rows, top=PARAMETERS_TOP, blocks=1 if fits else 2,
          cuttable=[1, 3])  # a long list or source is cut (the JSON has it whole), a key never


def _value(value) -> str:
    """A number to 6 digits; a list item by item, or "n x v" for n > 2 equal items (a deck's identical slabs)."""
    if isinstance(value, (list, tuple)):
        if len(value) > 2 and all(v == value[0] for v in value):
            return f"{len(value)} x {_value(value[0])}"
        return ", ".join(_value(v) for v in value)
    return f"{value:.6g}" if isinstance(value, float) else str(value)
