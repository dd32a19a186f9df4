"""Case files: SI conversion, validation errors, and a property test that nothing else escapes."""

import math
import re
from pathlib import Path

import pytest
import tomli_w
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from astpe_mdao.case import (
    SCHEMA,
    STUDIES,
    CaseError,
    load_case,
    loads_case,
    schema_markdown,
    studies_markdown,
)

ROOT = Path(__file__).resolve().parents[1]
CASES = sorted((ROOT / "cases").glob("*.toml"))
BASE = (ROOT / "cases" / "inlet_mach7.toml").read_text()


def _err(text, path="bad.toml"):
    with pytest.raises(CaseError) as info:
        loads_case(text, path)
    msg = str(info.value)
    assert "\n" not in msg
    assert msg.startswith(path + ": ")
    return info.value


@pytest.mark.parametrize("path", CASES, ids=lambda p: p.name)
def test_every_shipped_case_loads(path):
    case = load_case(path)
    assert case.name == path.stem
    assert case.study in STUDIES


SEM = (ROOT / "cases" / "sem_aero.toml").read_text()


@pytest.mark.parametrize(
    "old, new, key, text",
    [
        ('wedge_angle = "6 deg"', 'wedge_angle = "40 deg"', "vehicle.forebody.wedge_angle", "<="),
        ('span = "0.2 m"', 'span = "0.3 m"', "vehicle", "flap_span"),
        ('nozzle_ramp_angle = "12 deg"', 'nozzle_ramp_angle = "34 deg"', "vehicle", "thickness"),
        (
            'ramp_angles = ["5 deg", "5 deg"]',
            'ramp_angles = ["5 deg", "20 deg", "20 deg"]',
            "vehicle",
            "detached",
        ),
        ("[vehicle.control]", "[vehicle.inlet]\ndesign_mach = 7.0\n[vehicle.control]",
         "vehicle.inlet", "not used by study 'sem_aero'"),
    ],
)
def test_sem_case_errors_name_the_key(old, new, key, text):
    assert old in SEM
    with pytest.raises(CaseError) as err:
        loads_case(SEM.replace(old, new, 1), "sem.toml")
    assert err.value.key == key
    assert text in str(err.value)
    assert str(err.value).startswith("sem.toml: ")


def test_units_are_converted_to_si():
    case = loads_case(BASE)
    assert case.flight.altitude == pytest.approx(27000.0)
    assert case.vehicle.inlet.ramp_angles == pytest.approx([math.radians(5.5)] * 3)
    assert case.vehicle.inlet.capture_height == pytest.approx(0.25)
    case = loads_case(BASE.replace('altitude = "27 km"', 'altitude = "88582.7 ft"'))
    assert case.flight.altitude == pytest.approx(88582.7 * 0.3048)
    case = loads_case(BASE.replace('altitude = "27 km"', "altitude = 27000"))
    assert case.flight.altitude == 27000.0


def test_defaults_are_filled_in():
    case = loads_case(BASE.replace('alpha = "0 deg"\n', ""))
    assert case.flight.alpha == 0.0
    assert case.atmosphere.latitude == pytest.approx(math.radians(45.0))
    assert case.driver.type == "none"


def test_bad_array_element_names_its_index():
    e = _err(BASE.replace('"5.5 deg", "5.5 deg", "5.5 deg"', '"5.5 deg", "60 deg", "5.5 deg"'))
    assert e.key == "vehicle.inlet.ramp_angles[1]"
    assert '"60 deg"' in str(e) and "30 deg" in str(e)


def test_unknown_key_suggests_the_closest():
    e = _err(BASE.replace("mach = 7.0\naltitude", "mahc = 7.0\naltitude"))
    assert e.key == "flight.mahc"
    assert "did you mean 'mach'" in str(e)


def test_unknown_section_is_an_error():
    e = _err(BASE + "\n[fligth]\nmach = 3\n")
    assert e.key == "fligth" and "did you mean 'flight'" in str(e)


def test_wrong_unit_dimension():
    e = _err(BASE.replace('altitude = "27 km"', 'altitude = "27 s"'))
    assert e.key == "flight.altitude" and "unit 's'" in str(e)


def test_unknown_unit():
    e = _err(BASE.replace('altitude = "27 km"', 'altitude = "27 furlongs"'))
    assert e.key == "flight.altitude"


def test_missing_required_key():
    e = _err(BASE.replace("design_mach = 7.0\n", ""))
    assert e.key == "vehicle.inlet.design_mach" and "required" in str(e)


def test_bool_is_not_a_number():
    e = _err(BASE.replace("mach = 7.0\naltitude", "mach = true\naltitude"))
    assert e.key == "flight.mach"


def test_non_finite_number():
    e = _err(BASE.replace("mach = 7.0\naltitude", "mach = nan\naltitude"))
    assert "finite" in str(e)


def test_choice_with_suggestion():
    e = _err(BASE.replace('study = "inlet"', 'study = "inelt"'))
    assert e.key == "case.study" and "did you mean 'inlet'" in str(e)


def test_invalid_toml():
    e = _err(BASE + "\n[flight\n")
    assert "invalid TOML" in str(e)


def test_infeasible_design_is_a_case_error():
    # 25 deg each at Mach 3: the second ramp's shock detaches on design.
    e = _err(
        BASE.replace('"5.5 deg", "5.5 deg", "5.5 deg"', '"25 deg", "25 deg", "25 deg"').replace(
            "design_mach = 7.0", "design_mach = 3.0"
        )
    )
    assert e.key == "vehicle.inlet.ramp_angles" and "no shock-on-lip design" in str(e)


def test_missing_file(tmp_path):
    with pytest.raises(CaseError, match="cannot read"):
        load_case(tmp_path / "none.toml")


def test_driver_tables_are_validated():
    doe = BASE + '\n[driver]\ntype = "doe"\n[driver.factors]\nmahc = [5, 6]\n'
    e = _err(doe)
    assert e.key == "driver.factors.mahc" and "did you mean 'mach'" in str(e)
    e = _err(BASE + '\n[driver]\ntype = "doe"\n')
    assert e.key == "driver.factors"
    opt = BASE + (
        '\n[driver]\ntype = "optimize"\nobjective = "ke_efficiency"\n'
        '[[driver.design_vars]]\nname = "ramp_angles"\nlower = "2 deg"\n'
    )
    e = _err(opt)
    assert e.key == "driver.design_vars[0]" and "lower and upper" in str(e)
    e = _err(
        opt.replace('objective = "ke_efficiency"', 'objective = "thrust"') + 'upper = "9 deg"\n'
    )
    assert e.key == "driver.objective"
    e = _err(BASE + '\n[driver]\ntype = "doe"\n[driver.factors]\nmach = ["5 s"]\n')
    assert e.key == "driver.factors.mach[0]"


def test_case_name_is_checked():
    e = _err(BASE.replace('name = "inlet_mach7"', 'name = "../../etc"'))
    assert e.key == "case.name"


def test_schema_markdown_lists_every_key():
    md = schema_markdown()
    for section, keys in SCHEMA.items():
        for key in keys:
            if not isinstance(keys[key], dict):
                assert f"`{key}`" in md, (section, key)


def test_docs_have_the_generated_key_tables():
    """docs/case-files.md embeds schema_markdown(); regenerate it when the schema changes."""
    doc = (ROOT / "docs" / "case-files.md").read_text()
    assert schema_markdown().strip() in doc
    assert studies_markdown().strip() in doc


# --- property-based: any document either loads or raises CaseError -------------------------

_scalars = st.one_of(
    st.booleans(),
    st.integers(min_value=-(10**30), max_value=10**30),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=12),
    st.sampled_from(
        [
            "5 deg",
            "27 km",
            "0.3 m",
            "1e400 m",
            "3 m**2",
            "x y z",
            "7",
            "-1 km",
            "inlet",
            "doe",
            "optimize",
            "SLSQP",
            "mach",
            "ramp_angles",
            "1000 K",
            "2000-01-01T00:00:00",
            "1 degK",
            "5 rad/s",
            "nan deg",
            "",
        ]
    ),
    st.datetimes(),
)
_keys = st.one_of(
    st.sampled_from(
        [
            "case",
            "flight",
            "vehicle",
            "inlet",
            "driver",
            "factors",
            "mach",
            "altitude",
            "alpha",
            "ramp_angles",
            "design_mach",
            "capture_height",
            "study",
            "name",
            "type",
            "design_vars",
            "constraints",
            "objective",
            "lower",
            "upper",
            "equals",
            "output",
            "plots",
            "atmosphere",
            "f107",
        ]
    ),
    st.text(min_size=1, max_size=8),
)
_values = st.recursive(
    _scalars,
    lambda inner: st.one_of(st.lists(inner, max_size=4), st.dictionaries(_keys, inner, max_size=4)),
    max_leaves=12,
)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.dictionaries(_keys, _values, max_size=6))
def test_arbitrary_documents_load_or_raise_case_error(doc):
    try:
        text = tomli_w.dumps(doc)
    except (TypeError, ValueError):
        return  # not representable as TOML (e.g. mixed arrays in old writers)
    try:
        loads_case(text, "fuzz.toml")
    except CaseError as e:
        assert str(e).startswith("fuzz.toml: ")


def _leaves(d, prefix=()):
    for k, v in d.items():
        if isinstance(v, dict):
            yield from _leaves(v, prefix + (k,))
        else:
            yield prefix + (k,)


def _base_doc():
    import tomllib

    return tomllib.loads(BASE)


_PATHS = list(_leaves(_base_doc()))


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    st.lists(
        st.tuples(st.sampled_from(_PATHS), st.sampled_from(["set", "del", "add"]), _values, _keys),
        min_size=1,
        max_size=4,
    )
)
def test_mutated_valid_cases_load_or_raise_case_error(mutations):
    doc = _base_doc()
    for path, op, value, key in mutations:
        node = doc
        for p in path[:-1]:
            node = node.get(p) if isinstance(node, dict) else None
            if not isinstance(node, dict):
                break
        if not isinstance(node, dict):
            continue
        if op == "set":
            node[path[-1]] = value
        elif op == "del":
            node.pop(path[-1], None)
        else:
            node[key] = value
    try:
        text = tomli_w.dumps(doc)
    except (TypeError, ValueError):
        return
    try:
        case = loads_case(text, "mutant.toml")
    except CaseError as e:
        assert re.match(r"mutant\.toml: ", str(e))
    else:
        assert case.study in STUDIES


@settings(max_examples=300, deadline=None)
@given(st.text(max_size=300))
def test_arbitrary_text_loads_or_raises_case_error(text):
    try:
        loads_case(text, "text.toml")
    except CaseError as e:
        assert str(e).startswith("text.toml: ")


# --- study sem: the scramjet section ----------------------------------------------------------

SEM_BASE = (ROOT / "cases" / "sem_baseline.toml").read_text()


def test_sem_scramjet_pilot_and_errors():
    from astpe_mdao.studies.sem import scramjet_spec

    text = SEM_BASE.replace('fuel_speed = "300 m/s"',
                            'fuel_speed = "300 m/s"\npilot_species = "H2"\npilot_fraction = 0.05')
    case = loads_case(text, "pilot.toml")
    spec = scramjet_spec(case.data["vehicle"])
    assert spec.pilot.species == "H2" and spec.pilot.fraction == 0.05
    # the duct: isolator + constant part, injector behind the isolator
    assert spec.constant_length == pytest.approx(0.3 + 0.75)
    assert spec.injector_x == pytest.approx(0.3 + 0.05)
    for old, new, key, text_ in [
        ('fuel_speed = "300 m/s"', 'fuel_speed = "300 m/s"\npilot_species = "H2"',
         "vehicle.scramjet.pilot_fraction", "go together"),
        ('fuel_speed = "300 m/s"', 'fuel_speed = "300 m/s"\npilot_species = "XY"\n'
         "pilot_fraction = 0.1", "vehicle.scramjet.pilot_species", "other than the fuel"),
        ('injector_station = "0.05 m"', 'injector_station = "1.6 m"',
         "vehicle.scramjet.injector_station", "inside the 1.5 m combustor"),
        ('fuel = "C12H23"', 'fuel = "CH4"', "vehicle.scramjet.fuel", "not a species"),
        ("[vehicle.scramjet]", "[vehicle.combustor]\nentry_mach = 2.0\n[vehicle.scramjet]",
         "vehicle.combustor", "not used by study 'sem'"),
    ]:
        with pytest.raises(CaseError) as err:
            loads_case(SEM_BASE.replace(old, new), "bad.toml")
        assert err.value.key == key and text_ in str(err.value), str(err.value)


@pytest.mark.parametrize(
    ("line", "key", "text"),
    [
        ('sqp = "snopt"', "driver.sqp", "'pyoptsparse-snopt'"),
        ("CR = 1.5", "driver.CR", "<= 1"),
        ('record = "everything"', "driver.record", "'responses'"),
        ('target = "high"', "driver.target", "a number"),
        ("F = 3.0", "driver.F", "<= 2"),
        ('switch = "always"', "driver.switch", "'generations'"),
        ("stall_generations = -1", "driver.stall_generations", ">= 0"),
        ("sqp_ftol = 0.0", "driver.sqp_ftol", "> 0"),
        ("progress = 1", "driver.progress", "true or false"),
    ],
)
def test_bad_dessqp_driver_section(line, key, text):
    """A bad [driver] key of the DE + SQP driver names the file, key, value and what is
    allowed (one line)."""
    good = (ROOT / "cases" / "inlet_umdopt.toml").read_text()
    e = _err(good.replace('type = "dessqp"\n', f'type = "dessqp"\n{line}\n'))
    assert e.key == key and text in str(e), str(e)


def test_top_level_problem_sections():
    """[objective], [[design_variables]] and [[constraints]] are the same problem as the
    driver's own keys; errors name the section the user wrote; both forms at once is an
    error."""
    top = (ROOT / "cases" / "inlet_umdopt.toml").read_text()
    a = loads_case(top, "top.toml")
    head = top[: top.index("# The optimisation problem")]
    drv = top[top.index("[driver]"):]
    nested = head + drv.replace(
        'type = "dessqp"\n',
        'type = "dessqp"\nobjective = "p0_recovery"\nmaximize = true\n',
    ) + (
        '\n[[driver.design_vars]]\nname = "ramp_angles"\nlower = "2 deg"\nupper = "12 deg"\n'
        '\n[[driver.constraints]]\nname = "T_cowl"\nlower = "600 K"\n'
    )
    b = loads_case(nested, "nested.toml")
    for key in ("objective", "maximize", "design_vars", "constraints"):
        assert getattr(a.driver, key) == getattr(b.driver, key), key
    assert a.driver.design_vars and a.driver.constraints and a.driver.maximize
    e = _err(top.replace('name = "ramp_angles"', 'name = "ramp_angle"'))
    assert e.key == "design_variables[0].name" and "did you mean 'ramp_angles'" in str(e)
    e = _err(top.replace('name = "p0_recovery"', 'name = "thrust"'))
    assert e.key == "objective.name"
    e = _err(top.replace("maximize = true", "maximise = true"))
    assert e.key == "objective.maximise"
    e = _err(top.replace('type = "dessqp"\n', 'type = "dessqp"\nobjective = "T_cowl"\n'))
    assert e.key == "objective" and "given twice" in str(e)
    e = _err(top.replace('lower = "600 K"', 'lower = "600 m"'))
    assert e.key == "constraints[0].lower"
