"""Shared fixtures: the paper's parameter sets."""

import dataclasses

import pytest

from models import builtin_parameter_file, load_parameters


@pytest.fixture(scope="session")
def section41():
    return load_parameters(builtin_parameter_file("tan2017_section41"))


@pytest.fixture(scope="session")
def section5():
    return load_parameters(builtin_parameter_file("tan2017_section5"))


def replaced(params, section, **values):
    """The parameter set with some values of one section changed."""
    return dataclasses.replace(params, **{section: dataclasses.replace(getattr(params, section), **values)})


def assert_phi_is_a_beam_of_m_over_phi(simulate, params, settings):
    """phi = 0.5 equals phi = 1 on a beam of 2m and 2EI: same deflection, half the girder moment."""
    b = params.bridge
    shared = simulate(replaced(params, "bridge", distribution_coefficient=0.5), 0.2, settings)
    doubled = replaced(params, "bridge", density_kg_m3=2 * b.density_kg_m3, youngs_modulus_Pa=2 * b.youngs_modulus_Pa)
    full = simulate(doubled, 0.2, settings)
    assert shared.midspan_deflection_m == pytest.approx(full.midspan_deflection_m, rel=1e-6, abs=1e-9)
    assert shared.midspan_moment_Nm == pytest.approx(0.5 * full.midspan_moment_Nm, rel=1e-6, abs=1e-3)
