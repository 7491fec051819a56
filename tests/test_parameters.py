"""Parameter files: the paper's values load as typed, immutable objects; bad input is refused clearly."""

import dataclasses
import re

import pytest

from models import ParameterError, builtin_parameter_file, load_parameters

BASE = builtin_parameter_file("tan2017_section41")


def test_section41_values_are_the_papers(section41):
    b, v, t = section41.bridge, section41.vehicle, section41.test
    assert (b.span_m, b.second_moment_of_area_m4, b.youngs_modulus_Pa) == (20.0, 0.0832, 3.25e10)
    assert b.mass_per_length_kg_m == 2500.0  # density 2500 kg/m^3 times the assumed A = 1 m^2
    assert (v.body_mass_kg, v.axle_spacing_m, t.rear_axle_position_m) == (10000.0, 4.27, 10.0)
    assert t.bump_heights_m == (0.20, 0.25)
    assert "assumption" in section41.sources["bridge.cross_section_area_m2"]
    assert section41.sources["bridge.span_m"] == "Sec. 4.1"


def test_section5_changes_only_body_mass_slab_section_phi_design_moment_and_heights(section41, section5):
    changed = {k for k, v in section5.values().items() if section41.values()[k] != v}
    assert changed == {"vehicle.body_mass_kg", "bridge.distribution_coefficient", "bridge.second_moment_of_area_m4",
                       "bridge.cross_section_area_m2", "bridge.design_moment_Nm", "test.bump_heights_m"}
    assert section5.vehicle.body_mass_kg == 38000.0
    assert section5.bridge.design_moment_Nm == 1580.8e3


def test_objects_are_immutable(section41):
    with pytest.raises(dataclasses.FrozenInstanceError):
        section41.bridge.span_m = 30.0
    with pytest.raises(TypeError):
        section41.sources["bridge.span_m"] = "changed"


def test_lever_rule_axle_loads(section41):
    front, rear = section41.static_axle_loads_N()
    g = 9.81
    assert front == pytest.approx(1500 * g + 10000 * g * 2.05 / 4.27, rel=1e-12)
    assert rear == pytest.approx(1000 * g + 10000 * g * 2.22 / 4.27, rel=1e-12)


def test_override_is_applied_and_sourced():
    params = load_parameters(BASE, ["bridge.damping_ratio=0.02", "test.bump_heights_m=0.1,0.3"])
    assert params.bridge.damping_ratio == 0.02
    assert params.test.bump_heights_m == (0.1, 0.3)
    assert params.sources["bridge.damping_ratio"] == "--set"


def write_variant(tmp_path, old, new):
    text = BASE.read_text()
    assert old in text, f"fixture text {old!r} not in the base file"
    path = tmp_path / "variant.toml"
    path.write_text(text.replace(old, new))
    return path


BAD_FILES = [
    ("span_m = { value = 20.0", "span_m = { value = 0.0", "bridge.span_m", "> 0"),
    ("body_mass_kg = { value = 10000.0", "body_mass_kg = { value = -1.0", "vehicle.body_mass_kg", "> 0"),
    ("rear_tire_stiffness_N_m = { value = 4.6e6", "rear_tire_stiffness_N_m = { value = 0", "vehicle.rear_tire_stiffness_N_m", "> 0"),
    ("damping_ratio = { value = 0.2", "damping_ratio = { value = 1.0", "bridge.damping_ratio", "[0, 1)"),
    ("damping_ratio = { value = 0.2", "damping_ratio = { value = -0.1", "bridge.damping_ratio", "[0, 1)"),
    ("distribution_coefficient = { value = 1.0", "distribution_coefficient = { value = 0.0", "bridge.distribution_coefficient", "(0, 1]"),
    ("distribution_coefficient = { value = 1.0", "distribution_coefficient = { value = 1.2", "bridge.distribution_coefficient", "(0, 1]"),
    ("value = [0.20, 0.25]", "value = [0.20, -0.05]", "test.bump_heights_m", ">= 0"),
    ("value = [0.20, 0.25]", "value = [0.20, 4.27]", "test.bump_heights_m", "below the axle spacing"),
    ("span_m = { value = 20.0", "span_m = { value = \"twenty\"", "bridge.span_m", "not a number"),
    ("span_m = { value = 20.0", "span_m = { value = inf", "bridge.span_m", "> 0"),
    ("span_m = { value = 20.0", "span_m = { value = nan", "bridge.span_m", "> 0"),
    ("rear_axle_position_m = { value = 10.0", "rear_axle_position_m = { value = 17.0", "test.rear_axle_position_m", "on the span"),
    ("axle_spacing_m = { value = 4.27", "axle_spacing_m = { value = 4.5", "vehicle.axle_spacing_m", "r_1 + r_2"),
    ("span_m = { value = 20.0, source = \"Sec. 4.1\" }", "spam_m = 20.0", "bridge.spam_m", "unknown key"),
    ("gravity_m_s2 = { value = 9.81, source = \"assumption: not given in the paper\" }", "", "test.gravity_m_s2", "missing key"),
]


@pytest.mark.parametrize("old, new, key, expected", BAD_FILES)
def test_bad_file_names_file_key_and_expectation(tmp_path, old, new, key, expected):
    path = write_variant(tmp_path, old, new)
    with pytest.raises(ParameterError) as error:
        load_parameters(path)
    message = str(error.value)
    assert str(path) in message
    assert key in message
    assert expected in message


BAD_OVERRIDES = [
    ("bridge.damping_ratio=abc", "'abc' is not a number"),
    ("bridge.damping_ratio=1.5", "[0, 1)"),
    ("bridge.dampingratio=0.1", "unknown key"),
    ("bridge.damping_ratio", "KEY=VALUE"),
    ("vehicle.body_mass_kg=0", "> 0"),
    ("test.bump_heights_m=0.1,-0.2", ">= 0"),
    ("vehicle.tire_linear_force_ratio_max=1.0", "> 1"),
]


@pytest.mark.parametrize("override, expected", BAD_OVERRIDES)
def test_bad_override_is_refused(override, expected):
    with pytest.raises(ParameterError, match=re.escape(expected)) as error:
        load_parameters(BASE, [override])
    assert "--set" in str(error.value)


def test_value_in_error_message(tmp_path):
    path = write_variant(tmp_path, "body_mass_kg = { value = 10000.0", "body_mass_kg = { value = -3.5")
    with pytest.raises(ParameterError, match=r"-3\.5"):
        load_parameters(path)


def test_unknown_section_and_invalid_toml(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text("[bridges]\nspan_m = 1\n")
    with pytest.raises(ParameterError, match=r"unknown section \[bridges\]"):
        load_parameters(path)
    path.write_text("span_m = = 1\n")
    with pytest.raises(ParameterError, match="not valid TOML"):
        load_parameters(path)
    with pytest.raises(ParameterError, match="not found"):
        load_parameters(tmp_path / "absent.toml")


def test_tire_range_limits_default_and_override():
    """Absent from the paper's file: the documented default 3, with its source; --set changes it."""
    params = load_parameters(BASE)
    assert params.vehicle.tire_linear_force_ratio_max == 3.0
    assert params.vehicle.tire_linear_compression_ratio_max == 3.0
    assert params.sources["vehicle.tire_linear_force_ratio_max"].startswith("default")
    changed = load_parameters(BASE, ["vehicle.tire_linear_compression_ratio_max=4.5"])
    assert changed.vehicle.tire_linear_compression_ratio_max == 4.5


def test_bump_height_check_names_the_limit(section41):
    assert section41.check_bump_height(0.25) == 0.25
    for bad in (-0.01, 4.27, float("nan"), "0.2"):
        with pytest.raises(ParameterError, match=r"expected a finite number in \[0, 4\.27\) m"):
            section41.check_bump_height(bad)


def test_with_values_replaces_checked_values_and_names_a_bad_one(section41):
    """ParameterSet.with_values: the one way a study varies a parameter; each value checked by its key's kind
    and the changed set's geometry, its source recorded; the set it came from unchanged."""
    changed = section41.with_values({"bridge.damping_ratio": 0.0, "test.rear_axle_position_m": 2.0}, "a study")
    assert changed.bridge.damping_ratio == 0.0 and changed.test.rear_axle_position_m == 2.0
    assert changed.sources["bridge.damping_ratio"] == "a study" and section41.bridge.damping_ratio != 0.0
    for values, message in (({"bridge.damping_ratio": 1.0}, "bridge.damping_ratio = 1.0"),
                            ({"bridge.span_m": 5.0}, "must lie on the span"),
                            ({"bridge.spam_m": 5.0}, "bridge.spam_m: expected a parameter key"),
                            ({"test.bump_heights_m": 0.1}, "expected a non-empty list of numbers"),
                            ({"bridge.design_moment_envelope": "linear"}, "expected one of")):
        with pytest.raises(ParameterError, match=re.escape(message)):
            section41.with_values(values)
