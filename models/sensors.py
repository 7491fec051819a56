"""Sensor outputs every model can give besides deflection and moment (a bump test's instruments).

- vertical acceleration at chosen stations x [m/s^2], positive downward (the second
  derivative of the deflection), column "acceleration_x{x}_m_s2";
- the strain at the bottom fibre at mid-span [-], tension positive, from the girder's
  mid-span moment: epsilon = M c_b / (E I), c_b = bridge.bottom_fibre_distance_m (only when
  the parameter file gives it), column "midspan_bottom_fibre_strain".
"""

import numpy as np

STRAIN = "midspan_bottom_fibre_strain"


def acceleration_name(x_m: float) -> str:
    return f"acceleration_x{float(x_m)!r}_m_s2"



def check_stations(params, stations_m) -> None:
    """Each station strictly inside the span (a support does not move)."""
    span = params.bridge.span_m
    for x in stations_m:
        if not 0 < x < span:
            raise ValueError(f"acceleration station x = {x!r} m: expected strictly inside the span (0, {span}) m")


def sensor_columns(params, moment_Nm, accelerations: dict) -> dict[str, np.ndarray]:
    """{column: samples}: the accelerations {x: samples} and, where the file gives c_b, the strain."""
    columns = {acceleration_name(x): np.asarray(a, float) for x, a in accelerations.items()}
    b = params.bridge
    if b.bottom_fibre_distance_m is not None:
        columns[STRAIN] = np.asarray(moment_Nm, float) * b.bottom_fibre_distance_m / b.bending_stiffness_Nm2
    return columns
