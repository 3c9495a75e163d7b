"""The one declared protocol schema (issue 14, item 1): the same declaration refuses bad values in
TOML, JSON, dicts and objects built in Python, each in one line naming the field and what is
allowed; its JSON Schema accepts the bundled examples and refuses bad files. Also the protocol
cases of the issue's "What was seen"."""

import json
import math
import re
import tomllib
from dataclasses import replace
from pathlib import Path

import pytest

from powerstroke.errors import InputError
from powerstroke.protocols import (Activate, Hold, LengthStep, LengthTrace, LoadClamp, Protocol, Ramp, json_schema,
                                   load_protocol, protocol_from_dict)
from powerstroke.protocols.limits import TEMPERATURE_RANGE_C, temperature_problem
from powerstroke.protocols.loader import allowed_keys, file_keys
from powerstroke.protocols.schema import STEP_KINDS

EXAMPLES = Path(__file__).resolve().parents[1] / "examples" / "protocols"
ACTIVATE = {"kind": "activate", "duration": "400 ms"}


def _one_line_error(build) -> str:
    with pytest.raises(InputError) as err:
        build()
    message = str(err.value)
    assert "\n" not in message, message
    return message


# --- protocols built in Python are validated where they are built -----------------------------

def test_the_issues_python_protocol_is_refused_in_one_line_naming_the_field():
    message = _one_line_error(lambda: Protocol(steps=(Hold(-5.0), LengthStep(100.0, 0.0, 1.0)), pca=99.0))
    assert message == "Hold.duration: must be positive, got -5 ms"


@pytest.mark.parametrize("build, start, fragment", [
    (lambda: LengthStep(100.0, 0.2, 1.0), "LengthStep.amplitude: ", "outside the allowed range [-20, 20] nm"),
    (lambda: LengthStep(-4.0, 0.0, 1.0), "LengthStep.duration: ", "outside the allowed range [0.01, 5] ms"),
    (lambda: LengthStep(0.0, 0.2, 1.0), "LengthStep.amplitude: ", "must be non-zero (use a hold)"),
    (lambda: Protocol(steps=(Hold(1.0),), pca=99.0), "Protocol.pca: ", "99 is outside the allowed range [0, 14]"),
    (lambda: Protocol(steps=(Hold(1.0),), atp_mM=-1.0), "Protocol.atp_mM: ", "outside the allowed range [0, 100] mM"),
    (lambda: Protocol(steps=(Hold(1.0),), name=3), "Protocol.name: ", "must be a string"),
    (lambda: Protocol(steps=(1.0,)), "Protocol.steps[0]: ", "expected a step"),
    (lambda: Hold("400 ms"), "Hold.duration: ", "expected a number in ms (internal unit), got '400 ms'"),
    (lambda: Hold(True), "Hold.duration: ", "expected a number"),
    (lambda: LoadClamp(2.5, 0.0, 10.0), "LoadClamp.load: ", "outside the allowed range [0, 2]"),
    (lambda: LoadClamp(0.5, 20.0, 10.0), "LoadClamp.ramp: ", "20 ms is longer than the clamp's duration 10 ms"),
    (lambda: LoadClamp(0.5, 0.0, 10.0, mass=-1.0), "LoadClamp.mass: ", "outside the allowed range [0, 10]"),
    # a load clamp's muscle of 1e12 half-sarcomeres is 1e6 m long: the file's muscle_length bound
    (lambda: Protocol(steps=(LoadClamp(0.5, 0.0, 10.0, half_sarcomeres=1e12),)), "Protocol.steps[0].half_sarcomeres: ",
     "a muscle length of 1.05e+15 nm is outside the allowed range [1000, 1e+09] nm"),
])
def test_a_bad_python_built_step_is_refused_naming_the_class_and_field(build, start, fragment):
    message = _one_line_error(build)
    assert message.startswith(start) and fragment in message, message


@pytest.mark.parametrize("build, fragment", [
    # 1.875 x 6 nm / 0.01 ms = 1125 um/s: the quintic's peak (Sec. 5.2) beyond the one speed limit
    (lambda: LengthStep(6.0, 0.01, 10.0),
     "a 6 nm step in 0.01 ms peaks at 1125 um/s per half-sarcomere is faster than 1000"),
    (lambda: Ramp(1001.0, 1.0), "Ramp.velocity: 1001 nm/ms is outside the allowed range [-1000, 1000] nm/ms"),
    (lambda: LengthTrace((0.0, 0.01, 1.0), (0.0, 20.0, 20.0)), "the trace moves at 2000 um/s per half-sarcomere"),
])
def test_the_one_speed_limit_holds_for_python_built_steps(build, fragment):
    assert fragment in _one_line_error(build)


def test_python_built_values_in_bounds_are_kept_as_floats():
    """The limits themselves are allowed: 1.875 x 16/3 nm / 0.01 ms is 1000 um/s, to rounding."""
    step = LengthStep(16 / 3, 0.01, 1)
    assert step.recovery == 1.0 and isinstance(step.recovery, float)
    assert LengthStep(-4.0, 0.2).recovery == 50.0  # the declared default
    assert Ramp(-1000.0, 1.0).velocity == -1000.0
    assert Protocol(steps=[Hold(1)]).steps == (Hold(1.0),)


# --- NaN and infinity are refused everywhere a quantity is read --------------------------------

def _valid(cls):
    return {Activate: Activate(400.0), Hold: Hold(1.0), Ramp: Ramp(-1.0, 10.0), LengthStep: LengthStep(-4.0, 0.2, 50.0),
            LoadClamp: LoadClamp(0.5, 0.0, 10.0, 0.05, 0.0, 1e4)}[cls]


PYTHON_FIELDS = [(cls, name) for cls in (Activate, Hold, Ramp, LengthStep, LoadClamp)
                 for name in file_keys(cls).values() for name in [name[0]]]
PROTOCOL_FIELDS = [name for name, _ in file_keys(Protocol).values()]


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
@pytest.mark.parametrize("cls, name", PYTHON_FIELDS, ids=[f"{c.__name__}.{n}" for c, n in PYTHON_FIELDS])
def test_python_steps_refuse_nonfinite_values(cls, name, bad):
    message = _one_line_error(lambda: replace(_valid(cls), **{name: bad}))
    assert message.startswith(f"{cls.__name__}.{name}: must be finite"), message


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
@pytest.mark.parametrize("name", PROTOCOL_FIELDS)
def test_python_protocols_refuse_nonfinite_conditions(name, bad):
    message = _one_line_error(lambda: Protocol(steps=(Hold(1.0),), **{name: bad}))
    assert message.startswith(f"Protocol.{name}: must be finite"), message


def test_python_traces_refuse_nonfinite_points():
    assert "finite" in _one_line_error(lambda: LengthTrace((0.0, math.nan), (0.0, 1.0)))
    assert "finite" in _one_line_error(lambda: LengthTrace((0.0, 1.0), (0.0, math.inf)))


def _file_step(kind):
    return {"activate": ACTIVATE, "hold": {"kind": "hold", "duration": "1 ms"},
            "ramp": {"kind": "ramp", "velocity": "-1 um/s", "duration": "10 ms"},
            "length_step": {"kind": "length_step", "amplitude": "-4 nm", "duration": "0.2 ms", "recovery": "5 ms"},
            "load_clamp": {"kind": "load_clamp", "load": 0.5, "ramp": "1 ms", "duration": "10 ms", "mass": 0.05,
                           "viscosity": 0.0, "muscle_length": "10 mm"}}[kind]


FILE_FIELDS = [(kind, key, spec.unit) for kind, cls in STEP_KINDS.items() if cls is not LengthTrace
               for key, (_, spec) in file_keys(cls).items()]
TOML_NONFINITE = ["nan", "inf", "-inf", '"nan ms"', '"inf nm"', '"-inf"']


@pytest.mark.parametrize("kind, key, unit", FILE_FIELDS, ids=[f"{k}.{key}" for k, key, _ in FILE_FIELDS])
def test_files_refuse_nonfinite_values_in_every_step_field(tmp_path, kind, key, unit):
    """TOML's own nan/inf literals and quantity strings such as "nan ms" (pint reads them)."""
    for literal in TOML_NONFINITE:
        value = tomllib.loads(f"x = {literal}")["x"]
        if isinstance(value, str):
            value = f"{value.split()[0]} {unit}".strip()  # a non-finite number with the right unit
        step = dict(_file_step(kind), **{key: value})
        message = _one_line_error(lambda: protocol_from_dict({"step": [step]}, origin="p.toml"))
        assert message.startswith(f"p.toml: step[1].{key}: must be finite"), message


@pytest.mark.parametrize("key", sorted(file_keys(Protocol)))
def test_files_refuse_nonfinite_conditions(tmp_path, key):
    path = tmp_path / "p.toml"
    for literal in ("nan", "-inf"):
        path.write_text(f"[protocol]\n{key} = {literal}\n[[step]]\nkind = \"hold\"\nduration = \"1 ms\"\n")
        message = _one_line_error(lambda: load_protocol(path))
        assert message.startswith(f"{path}: protocol.{key}: must be finite, got "), message


# --- bounds are met within float rounding, in the user's unit --------------------------------

def _clamp_with(muscle_length):
    step = dict(_file_step("load_clamp"), muscle_length=muscle_length)
    return protocol_from_dict({"step": [ACTIVATE, step]}).steps[1]


def test_muscle_length_exactly_at_its_lower_bound_is_accepted():
    """"0.001 mm" is 1e3 nm, the lower bound; in floats 0.001 x 1e6 may round either side of it."""
    assert _clamp_with("0.001 mm").half_sarcomeres == pytest.approx(1e3 / 1050.0, rel=1e-12)
    assert _clamp_with("1 m").half_sarcomeres == pytest.approx(1e9 / 1050.0, rel=1e-12)
    with pytest.raises(InputError, match=r"step\[2\]\.muscle_length: '0.000999 mm' is outside the allowed range"):
        _clamp_with("0.000999 mm")


@pytest.mark.parametrize("key, at_bound, beyond", [
    ("amplitude", "0.02 um", "0.0201 um"),  # 20 nm
    ("duration", "10 us", "9.9 us"),  # 0.01 ms
    ("duration", "0.005 s", "0.00501 s"),  # 5 ms
])
def test_length_step_bounds_in_other_units(key, at_bound, beyond):
    base = {"kind": "length_step", "amplitude": "2 nm", "duration": "1 ms"}
    protocol_from_dict({"step": [dict(base, **{key: at_bound})]})
    with pytest.raises(InputError, match=rf"step\[1\]\.{key}: '{re.escape(beyond)}' is outside the allowed range"):
        protocol_from_dict({"step": [dict(base, **{key: beyond})]})


# --- messages that misled (issue 14) -----------------------------------------------------------

def test_a_table_where_a_quantity_is_expected_asks_for_a_quantity_string(tmp_path):
    path = tmp_path / "p.toml"
    path.write_text('[[step]]\nkind = "hold"\nduration = {a = 1}\n')
    message = _one_line_error(lambda: load_protocol(path))
    assert message == (f'{path}: step[1].duration: expected a quantity string with a unit of time, such as "50 ms"; '
                       "got a table")


@pytest.mark.parametrize("head, expected", [
    ('pca = "4.5 mM"', "protocol.pca: '4.5 mM' has the wrong dimension; expected a number (dimensionless)"),
    ("pca = {a = 1}", "protocol.pca: expected a number (dimensionless), for example 4.5; got a table"),
    ('tension_floor = "1 ms"',
     "protocol.tension_floor: '1 ms' has the wrong dimension; expected a number (dimensionless)"),
])
def test_a_dimensionless_quantity_says_a_number_is_expected(tmp_path, head, expected):
    path = tmp_path / "p.toml"
    path.write_text(f"[protocol]\n{head}\n[[step]]\nkind = \"hold\"\nduration = \"1 ms\"\n")
    assert _one_line_error(lambda: load_protocol(path)) == f"{path}: {expected}"


def test_a_one_row_trace_says_it_needs_two_rows():
    assert _one_line_error(lambda: LengthTrace((0.0,), (0.0,))) == \
        "LengthTrace: a trace needs at least two rows (time, length), found 1"


def test_a_utf8_byte_order_mark_is_accepted_in_toml_and_in_the_trace_csv(tmp_path):
    """Excel and Windows editors start UTF-8 files with U+FEFF."""
    bom = "\ufeff"
    (tmp_path / "trace.csv").write_text(bom + "time [ms],length [nm]\n0,0\n1,-0.5\n2,0\n", encoding="utf-8")
    (tmp_path / "p.toml").write_text(bom + '[[step]]\nkind = "length_trace"\nfile = "trace.csv"\n', encoding="utf-8")
    step = load_protocol(tmp_path / "p.toml").steps[0]
    assert step.time == (0.0, 1.0, 2.0) and step.length == (0.0, -0.5, 0.0)


# --- temperature: where the temperature model of Sec. 5.3.3 holds ------------------------------

def test_the_temperature_range_holds_the_thesis_temperatures_and_no_more_than_10_degc():
    """Sc1 and Sc2 were identified between 1 and 8.1 degC (Sec. 5.3.3, line ~1358): both inside,
    room temperature (20 degC) and a mammal's 37-40 degC outside."""
    lo, hi = TEMPERATURE_RANGE_C
    assert lo <= 1.0 and 8.1 <= hi <= 10.0
    assert temperature_problem(1.0) is None and temperature_problem(8.1) is None
    assert "identified between 1 and 8.1 degC" in temperature_problem(40.0)
    assert temperature_problem(math.nan) is not None


@pytest.mark.parametrize("text, ok", [('"40 degC"', False), ('"20 degC"', False), ('"-0.5 degC"', False),
                                      ('"0 degC"', True), ('"10 degC"', True), ('"283.15 K"', True),
                                      ('"8.1 degC"', True)])
def test_a_protocol_outside_the_temperature_range_is_refused_saying_why(tmp_path, text, ok):
    path = tmp_path / "p.toml"
    path.write_text(f'[protocol]\ntemperature = {text}\n[[step]]\nkind = "activate"\nduration = "400 ms"\n')
    if ok:
        assert TEMPERATURE_RANGE_C[0] <= load_protocol(path).temperature_C <= TEMPERATURE_RANGE_C[1] + 1e-9
        return
    message = _one_line_error(lambda: load_protocol(path))
    assert message == (f"{path}: protocol.temperature: {text.replace(chr(34), chr(39))} is outside the allowed range "
                       "[0, 10] degC: the temperature model (Sc1, Sc2 of Sec. 5.3.3) was identified between 1 and "
                       "8.1 degC and is not extrapolated further")


def test_a_python_protocol_at_40_degc_is_refused():
    message = _one_line_error(lambda: Protocol(steps=(Activate(500.0),), temperature_C=40.0))
    assert message.startswith("Protocol.temperature_C: 40 degC is outside the allowed range [0, 10] degC: ")


# --- JSON protocol files: the same structure as TOML -----------------------------------------

@pytest.mark.parametrize("name", sorted(p.name for p in EXAMPLES.glob("*.toml")))
def test_every_example_as_json_loads_to_the_same_protocol(tmp_path, name):
    data = tomllib.loads((EXAMPLES / name).read_text())
    (tmp_path / "p.json").write_text(json.dumps(data))
    (tmp_path / "length_trace.csv").write_text((EXAMPLES / "length_trace.csv").read_text())
    from_json, from_toml = load_protocol(tmp_path / "p.json"), load_protocol(EXAMPLES / name)
    same_source = lambda p: [replace(s, source="") if s.kind == "length_trace" else s for s in p.steps]  # noqa: E731
    assert same_source(from_json) == same_source(from_toml)  # the trace's path differs, its points do not
    assert replace(from_json, steps=()) == replace(from_toml, steps=())


@pytest.mark.parametrize("text, fragment", [
    ('{"step": [', "not valid JSON"),
    ('[1, 2]', "protocol: a protocol is a table"),
    ('{"step": [{"kind": "hold", "duration": NaN}]}', "step[1].duration: must be finite, got nan"),
    ('{"step": [{"kind": "hold", "duration": 5}]}', "step[1].duration: a unit is required"),
    ('{"step": [{"kind": "hold", "duration": "5 ms", "speed": 1}]}', "step[1].speed: unknown key"),
])
def test_a_bad_json_protocol_is_refused_in_one_line(tmp_path, text, fragment):
    path = tmp_path / "p.json"
    path.write_text(text)
    message = _one_line_error(lambda: load_protocol(path))
    assert message.startswith(f"{path}: ") and fragment in message, message


# --- the JSON Schema export --------------------------------------------------------------------

def _errors(schema, value, where="$"):
    """The subset of JSON Schema 2020-12 that json_schema() uses, checked recursively."""
    errors = []
    types = {"object": dict, "array": list, "string": str}
    kind = schema.get("type")
    if kind == "number":
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            return [f"{where}: not a number"]
    elif kind and not isinstance(value, types[kind]):
        return [f"{where}: not a {kind}"]
    if "const" in schema and value != schema["const"]:
        errors.append(f"{where}: not {schema['const']!r}")
    if "pattern" in schema and not re.search(schema["pattern"], value):
        errors.append(f"{where}: does not match the pattern")
    for key, test in (("minimum", lambda b: value >= b), ("maximum", lambda b: value <= b),
                      ("exclusiveMinimum", lambda b: value > b)):
        if key in schema and not test(schema[key]):
            errors.append(f"{where}: {key} {schema[key]}")
    if "oneOf" in schema:
        if sum(not _errors(s, value, where) for s in schema["oneOf"]) != 1:
            errors.append(f"{where}: matches not exactly one of oneOf")
    if isinstance(value, dict):
        properties = schema.get("properties", {})
        errors += [f"{where}: {key} required" for key in schema.get("required", []) if key not in value]
        for key, item in value.items():
            if key in properties:
                errors += _errors(properties[key], item, f"{where}.{key}")
            elif schema.get("additionalProperties") is False:
                errors.append(f"{where}.{key}: not allowed")
    if isinstance(value, list):
        if len(value) < schema.get("minItems", 0):
            errors.append(f"{where}: too few items")
        errors += [e for i, item in enumerate(value) for e in _errors(schema.get("items", {}), item, f"{where}[{i}]")]
    return errors


def _valid_by_schema(data) -> bool:
    schema = json_schema()
    ours = not _errors(schema, data)
    try:
        import jsonschema
    except ImportError:
        return ours
    jsonschema.Draft202012Validator.check_schema(schema)
    assert jsonschema.Draft202012Validator(schema).is_valid(data) == ours
    return ours


def test_the_json_schema_is_draft_2020_12_and_survives_json():
    schema = json_schema()
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    assert json.loads(json.dumps(schema)) == schema


@pytest.mark.parametrize("name", sorted(p.name for p in EXAMPLES.glob("*.toml")))
def test_every_example_protocol_validates_against_the_json_schema(name):
    data = tomllib.loads((EXAMPLES / name).read_text())
    assert _errors(json_schema(), data) == []
    assert _valid_by_schema(data)


@pytest.mark.parametrize("bad", [
    {"step": []},
    {"step": [{"kind": "hold"}]},  # duration required
    {"step": [{"kind": "hold", "duration": 5}]},  # a bare number where a unit is required
    {"step": [{"kind": "hold", "duration": "nan ms"}]},
    {"step": [{"kind": "jump", "duration": "5 ms"}]},
    {"step": [{"kind": "hold", "duration": "5 ms", "speed": 1}]},
    {"protocol": {"pca": 15}, "step": [ACTIVATE]},
    {"protocol": {"temperature": 1}, "step": [ACTIVATE]},
    {"protcol": {}, "step": [ACTIVATE]},
    {"step": [{"kind": "load_clamp", "load": 0.5, "duration": "10 ms", "mass": "heavy"}]},
    {"step": [{"kind": "length_trace"}]},
])
def test_a_bad_protocol_does_not_validate_and_the_loader_refuses_it_too(bad):
    assert not _valid_by_schema(bad)
    with pytest.raises(InputError):
        protocol_from_dict(bad)


def test_the_schema_and_the_loader_allow_the_same_keys():
    schema = json_schema()
    assert set(schema["properties"]["protocol"]["properties"]) == allowed_keys(Protocol)
    kinds = {s["properties"]["kind"]["const"]: s for s in schema["properties"]["step"]["items"]["oneOf"]}
    assert set(kinds) == set(STEP_KINDS)
    for kind, cls in STEP_KINDS.items():
        assert set(kinds[kind]["properties"]) == allowed_keys(cls) | {"kind"}, kind


@pytest.mark.parametrize("path, words", [
    (("step", "length_step", "amplitude"), ["length", "allowed [-20, 20] nm", "non-zero"]),
    (("step", "length_step", "duration"), ["time", "allowed [0.01, 5] ms"]),
    (("step", "ramp", "velocity"), ["velocity", "allowed [-1000, 1000] nm/ms"]),
    (("step", "load_clamp", "muscle_length"), ["length", "allowed [1000, 1e+09] nm"]),
    (("protocol", "temperature"), ["temperature", "allowed [0, 10] degC", "identified between 1 and 8.1 degC"]),
    (("protocol", "atp"), ["concentration", "allowed [0, 100] mM"]),
    (("protocol", "pca"), ["a number (dimensionless)", "allowed [0, 14]"]),
])
def test_each_schema_property_names_its_dimension_and_bounds(path, words):
    schema = json_schema()
    if path[0] == "protocol":
        prop = schema["properties"]["protocol"]["properties"][path[1]]
    else:
        kinds = {s["properties"]["kind"]["const"]: s for s in schema["properties"]["step"]["items"]["oneOf"]}
        prop = kinds[path[1]]["properties"][path[2]]
    for word in words:
        assert word in prop["description"], (word, prop["description"])
