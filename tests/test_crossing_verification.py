"""Crossings against published and independent references: VBI-2D's sprung-mass verification case, a long
low block over many links, a smooth slope change rolled over without a zero tire-force sample, and the
engines' finite pitch against the modal model's linear one."""

import dataclasses

import numpy as np
import pytest

from compare.registry import CROSSING_MODELS, model_entry
from models.scenario import Crossing, Obstacle, SprungMass

# VBI-2D's verification case (its published sprung-mass examples, a 1 ms Newmark step): a 25 m undamped girder,
# E = 3.5e10 Pa, I = 1.3901 m^4, 18358 kg/m; 5750 kg on 1595 kN/m at 25 m/s.
VBI_PEAK_SMOOTH_M = 4.1855e-4
VBI_PEAK_RAMP_M = 4.6721e-4    # the 1 cm ramp from l/3 to l/2, then level at 1 cm to the end of the span
VBI_TOLERANCE = 3e-3
VBI_SPEED_M_S = 25.0


def _run(name, params, scenario):
    entry = model_entry(name)
    return entry.run(params, scenario, entry.settings())


@pytest.fixture(scope="module")
def vbi_girder(section41):
    b = section41.bridge
    bridge = dataclasses.replace(b, span_m=25.0, youngs_modulus_Pa=3.5e10, second_moment_of_area_m4=1.3901,
                                 density_kg_m3=2500.0, cross_section_area_m2=18358.0 / 2500.0, damping_ratio=0.0,
                                 distribution_coefficient=1.0)
    test = dataclasses.replace(section41.test, rear_axle_position_m=12.5)
    return dataclasses.replace(section41, bridge=bridge, test=test)


def vbi_crossing(params, ramp: bool) -> Crossing:
    """The mass enters the span at t = 0 and leaves it at 1 s; the ramp's top runs on past the far support."""
    span = params.bridge.span_m
    obstacle = Obstacle(0.01, span / 3, span / 6, span / 2 + 5.0) if ramp else None
    return Crossing(VBI_SPEED_M_S, 0.0, span / VBI_SPEED_M_S, obstacle, SprungMass(5750.0, 1.595e6))


@pytest.mark.parametrize("ramp, published", [(False, VBI_PEAK_SMOOTH_M), (True, VBI_PEAK_RAMP_M)])
@pytest.mark.parametrize("name", CROSSING_MODELS)
def test_vbi2d_sprung_mass_case(vbi_girder, name, ramp, published):
    response = _run(name, vbi_girder, vbi_crossing(vbi_girder, ramp))
    assert response.peak_midspan_deflection_m == pytest.approx(published, rel=VBI_TOLERANCE)
