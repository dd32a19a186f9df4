"""Case files with combustor fuel ports, a pilot and an area profile: what they load to, the
errors that name file, key, value and what is allowed, and the shipped multi-port case."""

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from astpe_mdao.case import CaseError, load_case, loads_case
from astpe_mdao.propulsion.combustor import FuelPort, Pilot
from astpe_mdao.studies.combustor import combustor_spec

ROOT = Path(__file__).resolve().parents[2]
JETA = (ROOT / "cases" / "combustor_jeta.toml").read_text()
MULTI_PATH = ROOT / "cases" / "combustor_multiport.toml"
MULTI = MULTI_PATH.read_text()

#: A minimal H2-air combustor case; tests append keys to it.
H2 = """
[case]
name = "h2"
study = "combustor"
[vehicle.combustor]
mechanism = "jachimowski_h2air_9sp.yaml"
fuel = "H2"
entry_pressure = 1e5
entry_temperature = 1200.0
entry_mach = 2.5
phi = 0.4
mixing_length = 0.2
"""
DUCT = "constant_length = 0.2\nexpanding_length = 0.3\n"


def _err(text, path="bad.toml"):
    with pytest.raises(CaseError) as info:
        loads_case(text, path)
    e = info.value
    msg = str(e)
    assert "\n" not in msg and msg.startswith(path + ": ")
    if e.value is not None:
        assert e.key + " = " in msg  # the key and the value are named
    return e


def test_legacy_case_gives_the_legacy_spec():
    c = loads_case(JETA)
    spec = combustor_spec(c.data["vehicle"])
    assert spec.ports == () and spec.pilot is None and spec.area_x is None
    assert (spec.constant_length, spec.expanding_length, spec.injector_x) == (0.75, 0.75, 0.65)
    assert c.vehicle.combustor.area_ratio == 2.0


def test_legacy_defaults_are_filled_in():
    c = loads_case(H2)
    cb = c.vehicle.combustor
    assert (cb.constant_length, cb.expanding_length, cb.injector_x, cb.area_ratio) == (
        0.75, 0.75, 0.05, 2.0)
    assert cb.port_x is None and cb.pilot_species is None


def test_ports_pilot_and_profile_load_in_si():
    c = loads_case(H2 + """
port_x = ["2 cm", 0.1]
port_share = [0.25, 0.75]
port_angle = ["0 deg", "45 deg"]
port_speed = ["300 m/s", "400 m/s"]
pilot_species = "N2"
pilot_fraction = 0.1
pilot_temperature = "400 K"
area_x = [0, "20 cm", 0.5]
area_ratios = [1, 1, 1.5]
""")
    spec = combustor_spec(c.data["vehicle"])
    assert spec.ports == (
        FuelPort(0.02, 0.25, None, 300.0, 0.0, None),
        FuelPort(0.1, 0.75, None, 400.0, pytest.approx(math.pi / 4), None),
    )
    assert spec.pilot == Pilot("N2", 0.1, None, 400.0, None, None, None)
    assert spec.area_x == (0.0, 0.2, 0.5) and spec.area_ratios == (1.0, 1.0, 1.5)
    assert spec.length == 0.5
    assert c.vehicle.combustor.area_ratio == 1.5  # the profile's last ratio


def test_equal_shares_by_default():
    c = loads_case(H2 + DUCT + 'port_x = [0.02, 0.05, 0.1]\n')
    assert [p.share for p in combustor_spec(c.data["vehicle"]).ports] == [1 / 3] * 3


def test_multiport_case_loads():
    c = load_case(MULTI_PATH)
    spec = combustor_spec(c.data["vehicle"])
    assert len(spec.ports) == 2 and spec.pilot.species == "H2"
    assert sum(p.share for p in spec.ports) == pytest.approx(1.0)


@pytest.mark.parametrize("extra, key, text", [
    ("port_x = [0.02, 0.1]\nport_share = [0.5, 0.4]\n", "vehicle.combustor.port_share",
     "must sum to 1"),
    ("port_x = [0.02, 0.1]\nport_share = [0.5, 0.6]\n", "vehicle.combustor.port_share",
     "not 1.1"),
    ("port_x = [0.02, 0.1]\nport_share = [1.0]\n", "vehicle.combustor.port_share",
     "one item per port_x station (2"),
    ("port_x = [0.02, 0.1]\nport_temperature = [300, 300, 300]\n",
     "vehicle.combustor.port_temperature", "one item per port_x station"),
    ("port_x = [0.02, 0.1]\nport_angle = [\"1 deg\"]\n", "vehicle.combustor.port_angle",
     "one item per port_x station"),
    ("port_x = [0.02, 0.1]\nport_mixing_length = [0.1]\n",
     "vehicle.combustor.port_mixing_length", "one item per port_x station"),
    ("port_share = [1.0]\n", "vehicle.combustor.port_share", "needs port_x"),
    ("port_x = [0.02, 0.6]\n", "vehicle.combustor.port_x[1]", "inside the duct"),
    ("port_x = [0.02]\ninjector_x = 0.02\n", "vehicle.combustor.injector_x",
     "cannot be combined with port_x"),
    ("port_x = [0.02, 0.1]\nport_share = [0.0, 1.0]\n", "vehicle.combustor.port_share[0]",
     "> 0"),
    ("pilot_species = \"CH4\"\npilot_fraction = 0.1\n", "vehicle.combustor.pilot_species",
     "not a species of jachimowski_h2air_9sp.yaml: H2, O2"),
    ("pilot_species = \"h2o\"\npilot_fraction = 0.1\n", "vehicle.combustor.pilot_species",
     "did you mean 'H2O'"),
    ("pilot_species = \"H2\"\npilot_fraction = 0.1\n", "vehicle.combustor.pilot_species",
     "another species than the fuel"),
    ("pilot_species = \"N2\"\n", "vehicle.combustor.pilot_fraction", "is required"),
    ("pilot_fraction = 0.1\n", "vehicle.combustor.pilot_fraction", "needs pilot_species"),
    ("pilot_species = \"N2\"\npilot_fraction = 0.1\npilot_x = 0.5\n",
     "vehicle.combustor.pilot_x", "inside the duct"),
    ("pilot_species = \"N2\"\npilot_fraction = 2.0\n", "vehicle.combustor.pilot_fraction",
     "<= 1"),
    ("injector_x = 0.5\n", "vehicle.combustor.injector_x", "inside the duct"),
])
def test_port_and_pilot_errors(extra, key, text):
    e = _err(H2 + DUCT + extra)
    assert e.key == key
    assert text in str(e)


@pytest.mark.parametrize("extra, key, text", [
    ("area_x = [0, 0.3, 0.2]\narea_ratios = [1, 1.2, 1.5]\n", "vehicle.combustor.area_x[2]",
     "must be greater than area_x[1] = 0.3 m"),
    ("area_x = [0, 0.3, 0.3]\narea_ratios = [1, 1.2, 1.5]\n", "vehicle.combustor.area_x[2]",
     "stations ascend"),
    ("area_x = [0, 0.2, 0.5]\narea_ratios = [1, 1.5]\n", "vehicle.combustor.area_ratios",
     "one item per area_x station (3"),
    ("area_x = [0.1, 0.5]\narea_ratios = [1, 1.5]\n", "vehicle.combustor.area_x[0]",
     "must be 0"),
    ("area_x = [0, 0.5]\narea_ratios = [1.1, 1.5]\n", "vehicle.combustor.area_ratios[0]",
     "must be 1"),
    ("area_x = [0, 0.5]\narea_ratios = [1, 0.9]\n", "vehicle.combustor.area_ratios[1]",
     "must be > 1"),
    ("area_x = [0, 0.5]\n", "vehicle.combustor.area_ratios", "is required with area_x"),
    ("area_ratios = [1, 1.5]\n", "vehicle.combustor.area_x", "is required with area_ratios"),
    ("area_x = [0, 0.5]\narea_ratios = [1, 1.5]\nconstant_length = 0.2\n",
     "vehicle.combustor.constant_length", "cannot be combined with area_x"),
    ("area_x = [0, 0.5]\narea_ratios = [1, 1.5]\nport_x = [0.02, 0.5]\n",
     "vehicle.combustor.port_x[1]", "last area_x station"),
    ("area_x = [0]\narea_ratios = [1]\n", "vehicle.combustor.area_x", "a list of 2 to 64"),
])
def test_area_profile_errors(extra, key, text):
    e = _err(H2 + extra)
    assert e.key == key
    assert text in str(e)


def test_bad_file_runs_nothing(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(MULTI.replace("port_share = [0.4, 0.6]", "port_share = [0.4, 0.5]"))
    out = tmp_path / "out"
    r = subprocess.run(
        [sys.executable, "-m", "astpe_mdao.cli", "run", str(bad), "--out", str(out)],
        capture_output=True, text=True,
    )
    assert r.returncode == 2
    assert str(bad) in r.stderr and "vehicle.combustor.port_share" in r.stderr
    assert "[0.4, 0.5]" in r.stderr and "sum to 1" in r.stderr
    assert not out.exists()


def test_multiport_case_runs_and_burns(tmp_path):
    from astpe_mdao.cli import main

    p = tmp_path / "combustor_multiport.toml"
    p.write_text(MULTI.replace("n_out = 151", "n_out = 31"))
    out = tmp_path / "mp"
    assert main(["run", str(p), "--out", str(out)]) == 0
    v = json.loads((out / "summary.json").read_text())
    assert v["status"] == "ok"
    assert v["values"]["M_min"]["value"] > 1.05
    assert v["values"]["T_exit"]["value"] > 2000.0
    assert 0.5 < v["values"]["combustion_efficiency"]["value"] <= 0.9 + 1e-6


def test_geometry_and_injection_inputs_are_doe_factors(tmp_path):
    """The injector station (a combustor component input) can be swept; each level is a solve
    whose exit state differs."""
    from astpe_mdao.cli import main

    p = tmp_path / "h2_doe.toml"
    p.write_text(H2 + DUCT + "injector_x = 0.02\nn_out = 11\narea_ratio = 1.5\n"
                 "[driver]\ntype = \"doe\"\n[driver.factors]\ninjector_x = [0.02, 0.04]\n")
    out = tmp_path / "doe"
    assert main(["run", str(p), "--out", str(out)]) == 0
    import openmdao.api as om

    from astpe_mdao.post.report import driver_cases

    cases, ok = driver_cases(om.CaseReader(str(out / "cases.sql")))
    assert ok.all() and len(cases) == 2
    T = {round(float(c.get_val("injector_x")[0]), 6): float(c.get_val("T_exit")[0])
         for c in cases}
    assert sorted(T) == [0.02, 0.04]
    assert abs(T[0.02] - T[0.04]) > 1.0


@pytest.mark.parametrize("name,extra,why", [
    ("injector_x", "port_x = [0.05, 0.1]\n", "fuel ports"),
    ("constant_length", "area_x = [0.0, 0.2, 0.5]\narea_ratios = [1.0, 1.0, 1.5]\n",
     "area profile"),
])
def test_a_factor_the_model_lacks_is_refused(name, extra, why):
    base = H2 + ("" if "area_x" in extra else DUCT) + extra
    e = _err(base + f"[driver]\ntype = \"doe\"\n[driver.factors]\n{name} = [0.02, 0.04]\n")
    assert e.key == f"driver.factors.{name}" and why in str(e)
