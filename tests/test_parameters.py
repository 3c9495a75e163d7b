import math

import pytest

from powerstroke import THESIS, ParameterError
from powerstroke.parameters import SPECS, load_parameter_file
from powerstroke.parameters.overrides import parse_assignments


def test_every_parameter_has_unit_source_and_bounds_containing_its_value():
    for spec in SPECS:
        assert spec.source, spec.name
        lo, hi = spec.bounds
        assert lo <= spec.value <= hi, spec.name


@pytest.mark.parametrize(
    "name, internal, reason",
    [
        ("V_m", 2.1, "2.1 um/s is 2.1 nm/ms"),
        ("k", 0.715, "0.715e-3 N/m is 0.715 pN/nm"),
        ("e", 64.2, "64.2e-21 N m is 64.2 pN nm"),
        ("P_ha", 2.94, "2.94e-6 pN m/s is 2.94 pN nm/ms (e/P_ha = 21.8 ms)"),
        ("A10", -0.01777, "-17.77 per um is -0.01777 per nm"),
        ("A61", 4.25, "4.25e3 s^2/m is 4.25 ms^2/nm"),
        ("A46", 0.67, "0.67e-6 N s/m is 0.67 pN ms/nm"),
        ("A02_short", 2.068e-5, "2.068e9 per cm^2 is 2.068e-5 per nm^2"),
    ],
)
def test_unit_conversion_of_printed_values(name, internal, reason):
    assert getattr(THESIS, name) == pytest.approx(internal, rel=1e-12), reason


def test_parameter_set_is_immutable_and_variants_are_new_objects():
    with pytest.raises(AttributeError):
        THESIS.V_m = 3.0
    faster = THESIS.with_quantities({"V_m": "3 um/s"})
    assert faster.V_m == pytest.approx(3.0) and THESIS.V_m == pytest.approx(2.1)
    assert faster != THESIS and hash(faster) != hash(THESIS)


@pytest.mark.parametrize(
    "quantities, fragment",
    [
        ({"Vm": "2.1 um/s"}, "unknown parameter 'Vm'; did you mean V_m"),
        ({"V_m": "2.1"}, "a unit is required"),
        ({"V_m": 2.1}, "a unit is required"),
        ({"V_m": "2.1 N"}, "wrong dimension"),
        ({"V_m": "fast"}, "cannot read"),
        ({"c_r0": 1.5}, "outside its bounds [0.01, 1]"),
        ({"V_m": "-1 um/s"}, "outside its bounds"),
    ],
)
def test_bad_overrides_are_refused_in_one_line(quantities, fragment):
    with pytest.raises(ParameterError) as err:
        THESIS.with_quantities(quantities)
    assert fragment in str(err.value) and "\n" not in str(err.value)


def test_toml_file_overrides(tmp_path):
    path = tmp_path / "p.toml"
    path.write_text('[parameters]\nV_m = "2.5 um/s"\nc_r0 = 0.55\n')
    p = load_parameter_file(path, THESIS)
    assert (p.V_m, p.c_r0) == (pytest.approx(2.5), pytest.approx(0.55))


@pytest.mark.parametrize(
    "text, fragment",
    [("V_m = [1, 2", "not valid TOML"), ('[other]\nx = 1\n', "unknown parameter 'other'"),
     ('[parameters]\nV_m = "2 um/s"\n[extra]\n', "unknown top-level key 'extra'")],
)
def test_malformed_toml_is_refused(tmp_path, text, fragment):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ParameterError) as err:
        load_parameter_file(path, THESIS)
    assert fragment in str(err.value) and str(path) in str(err.value)


def test_cli_assignments():
    p = parse_assignments(["V_m=2.2 um/s", "c_r0=0.5"], THESIS)
    assert p.V_m == pytest.approx(2.2) and p.c_r0 == 0.5
    with pytest.raises(ParameterError, match="NAME=VALUE"):
        parse_assignments(["V_m"], THESIS)


def test_nonphysical_combination_is_refused():
    """T_am0 too short for the cycle's parts gives a negative refractory period: refused."""
    from powerstroke.model.isometric import isometric_constants

    with pytest.raises(ParameterError, match="negative invariant refractory"):
        isometric_constants(THESIS.replace(T_am0=150.0))
    assert math.isfinite(isometric_constants(THESIS).c3)
