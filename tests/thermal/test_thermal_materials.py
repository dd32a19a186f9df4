"""TPS material library and concepts (astpe_mdao.thermal.materials)."""

import tomllib
from importlib import resources

import numpy as np
import pytest

from astpe_mdao.numerics.csmath import complex_step
from astpe_mdao.thermal import materials as m

EXPECTED = {
    "li900", "li2200", "aetb8", "frci12", "afrsi", "qfelt", "ab312", "rtv560", "rcg",
    "al2024", "ti6al4v", "inconel718", "rcc",
}


def _data():
    text = resources.files("astpe_mdao.thermal").joinpath("data/tps_materials.toml").read_text()
    return tomllib.loads(text)


def test_library_holds_the_brief_materials():
    assert EXPECTED <= set(m.names())


@pytest.mark.parametrize("name", m.names())
def test_every_material_loads_and_is_positive(name):
    mat = m.tps_material(name)
    T = np.linspace(200.0, 2000.0, 19)
    for f in (mat.k, mat.rho, mat.cp):
        v = f(T)
        assert v.shape == T.shape and np.all(np.isfinite(v)) and np.all(v > 0.0)
    assert mat.T_limit is not None and mat.T_limit > 300.0
    assert mat.status in m.STATUSES and mat.source


def test_every_row_has_source_and_status():
    data = _data()
    for entry in data["material"]:
        for row in entry["rows"]:
            assert row["status"] in ("V", "S", "U"), (entry["name"], row)
            assert row["source"].strip(), (entry["name"], row)
    for c in data["concept"]:
        for layer in c["layers"]:
            assert layer["status"] in ("V", "S", "U") and layer["source"].strip()
    for key, par in data["effective"].items():
        assert par["status"] in ("V", "S", "U") and par["source"].strip(), key


def test_unverified_rows_say_why():
    """A [U] row's source gives a reason (range, assumption, proxy, placeholder, not checked)."""
    words = ("[U]", "assum", "proxy", "placeholder", "not ", "no ", "recalled", "U as", "U because")
    for entry in _data()["material"]:
        for row in entry["rows"]:
            if row["status"] == "U":
                assert any(w in row["source"] for w in words), (entry["name"], row)


@pytest.mark.parametrize("name", m.names())
def test_tables_are_monotone(name):
    """Table temperatures increase; k and cp of these materials do not decrease with T."""
    mat = m.tps_material(name)
    for p in ("k", "cp", "rho"):
        prop = mat.props[p]
        if prop.T.size:
            assert np.all(np.diff(prop.T) > 0.0)
            if p in ("k", "cp"):
                assert np.all(np.diff(prop.values) >= 0.0), (name, p)


@pytest.mark.parametrize("name", [n for n in m.names() if m.tps_material(n).props["k"].T.size])
def test_complex_step_of_k_is_the_table_slope(name):
    prop = m.tps_material(name).props["k"]
    T0, T1 = prop.T[0], prop.T[1]
    Tm = 0.5 * (T0 + T1)
    slope = (prop.values[1] - prop.values[0]) / (T1 - T0)
    d = complex_step(m.tps_material(name).k, Tm)
    assert d == pytest.approx(slope, rel=1e-12)
    # outside the table the property is held constant (zero slope)
    assert complex_step(m.tps_material(name).k, prop.T[-1] + 100.0) == 0.0
    # vectorised complex input keeps its shape
    out = m.tps_material(name).k(np.array([Tm, Tm]) + 1e-30j)
    assert out.shape == (2,) and np.iscomplexobj(out)


def test_constant_properties_are_complex_safe():
    mat = m.tps_material("rtv560")
    v = mat.cp(400.0 + 1e-30j)
    assert np.imag(v) == 0.0 and np.real(v) == pytest.approx(1260.0)


def test_unit_conversions():
    assert m.tps_material("li900").rho(300.0) == pytest.approx(144.166, rel=1e-5)  # 9 lb/ft^3
    inc = m.tps_material("inconel718")
    assert inc.cp(300.0) == pytest.approx(435.4, rel=1e-3)  # 0.104 Btu/(lb F)
    assert inc.k((70.0 + 459.67) * 5.0 / 9.0) == pytest.approx(77.0 * 0.1442279, rel=1e-6)
    assert m.tps_material("al2024").T_limit == pytest.approx(449.817, rel=1e-5)  # 350 F


def test_name_lookup_is_forgiving():
    assert m.tps_material("LI-900").name == "li900"
    assert m.tps_material("Ti-6Al-4V").name == "ti6al4v"


def test_bad_names_raise_listing_the_names():
    with pytest.raises(ValueError, match="li900") as e:
        m.tps_material("unobtainium")
    assert "unobtainium" in str(e.value) and "name" in str(e.value)
    with pytest.raises(ValueError, match="tps_a"):
        m.concept("no_such_concept")


def test_bad_temperature_raises():
    with pytest.raises(ValueError, match="T must"):
        m.tps_material("li900").k(-5.0)


FIG18 = [
    ("hrsi_coating", "rcg", "surface", "thin_skin", 0.11645),
    ("ab312_outer", "ab312", "insulation", "slab", 0.17198),
    ("qfelt", "qfelt", "insulation", "slab", 2.04122),
    ("ab312_inner", "ab312", "insulation", "slab", 0.09984),
    ("rtv560", "rtv560", "bondline", "thin_skin", 0.08163),
]


@pytest.mark.parametrize("name", ["tps_a", "tps_b"])
def test_figure18_stacks(name):
    layers = m.concept(name)
    got = [(la.name, la.material.name, la.role, la.model) for la in layers]
    assert got == [f[:4] for f in FIG18]
    for la, f in zip(layers, FIG18, strict=True):
        assert la.thickness == pytest.approx(f[4] * 0.0254, rel=1e-12)
        assert la.status == "S" and "Fig. 18" in la.source
    assert m.tps_material("qfelt").rho(300.0) == pytest.approx(3.5 * 16.018463, rel=1e-6)


@pytest.mark.parametrize("name", [c for c in m.concept_names() if c != "ablator_subliner"])
def test_concepts_are_solver_ready(name):
    layers = m.concept(name)
    assert layers[0].role == "surface"
    for la in layers:
        assert la.role in m.ROLES and la.thickness > 0.0 and la.n_cells >= 1
        T = np.array([300.0, 900.0])
        for f in (la.k, la.rho, la.cp):
            assert np.all(np.isfinite(f(T)))
        assert np.all(la.k(T) > 0.0)


def test_thickness_overrides_and_errors():
    layers = m.concept("tps_a", thicknesses=[1e-3, 2e-3, 3e-3, 4e-3, 5e-3])
    assert [la.thickness for la in layers] == [1e-3, 2e-3, 3e-3, 4e-3, 5e-3]
    assert layers[2].status == "user"
    layers = m.concept("tps_b", thicknesses={"qfelt": 0.02 + 1e-30j})
    assert np.imag(layers[2].thickness) == 1e-30
    with pytest.raises(ValueError, match="5 entries"):
        m.concept("tps_a", thicknesses=[0.01])
    with pytest.raises(ValueError, match="must be > 0"):
        m.concept("tps_a", thicknesses={"qfelt": -0.01})
    with pytest.raises(ValueError, match="key must be one of"):
        m.concept("tps_a", thicknesses={"felt": 0.01})


def test_ablator_subliner_needs_an_ablator():
    with pytest.raises(ValueError, match="ablator"):
        m.concept("ablator_subliner")
    layers = m.concept("ablator_subliner", materials={"ablator": "rcc"})
    assert [la.material.name for la in layers] == ["rcc", "li900", "rtv560", "al2024"]


def test_radiation_gap_model():
    L, eps = 0.01, 0.8
    gap = m.radiation_gap(L, emissivity=eps)
    T = 1000.0
    eps_eff = 1.0 / (2.0 / eps - 1.0)
    assert gap.k(T) == pytest.approx(4.0 * eps_eff * m.SIGMA * T**3 * L, rel=1e-14)
    # the equivalent conductance k/L equals the linearised grey-plate exchange 4 eps_eff sigma T^3
    assert complex_step(gap.k, T) == pytest.approx(12.0 * eps_eff * m.SIGMA * T**2 * L)
    with pytest.raises(ValueError, match="emissivity"):
        m.radiation_gap(L, emissivity=1.5)


def test_effective_layers():
    inc = m.tps_material("inconel718")
    hc = m.honeycomb("inconel718", relative_density=0.05)
    assert hc.k(500.0) == pytest.approx(0.05 * inc.k(500.0))
    assert hc.rho(500.0) == pytest.approx(0.05 * inc.rho(500.0))
    so = m.standoff("qfelt", "inconel718", area_fraction=0.0)
    assert so.k(500.0) == pytest.approx(m.tps_material("qfelt").k(500.0))
    with pytest.raises(ValueError, match="area_fraction"):
        m.standoff(area_fraction=1.0)
