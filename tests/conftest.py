"""Shared fixtures: the paper's parameter sets."""

import pytest

from models import builtin_parameter_file, load_parameters


@pytest.fixture(scope="session")
def section41():
    return load_parameters(builtin_parameter_file("tan2017_section41"))


@pytest.fixture(scope="session")
def section5():
    return load_parameters(builtin_parameter_file("tan2017_section5"))
