"""TPS material library and TPS concepts (layer stacks) of TPSOPT (AIAA 2010-1122 sec. II.D).

The numbers live in ``data/tps_materials.toml``: one row per property value with its ``status``
(``"V"`` verified, ``"S"`` sourced, ``"U"`` unverified, as in the project reference file
``atmosphere_thermal_structure.md`` sec. 4.2) and ``source``. Most thermal values are ``"U"``:
confirm them against TPSX or NASA RP-1289 before design use.

Property functions ``k(T)``, ``rho(T)``, ``cp(T)`` accept scalar or array ``T`` in K, real or
complex (complex step): tables are piecewise linear in T
(``astpe_mdao.numerics.csmath.cs_interp``) and held constant outside the tabulated range (zero
slope there; a modelling choice of this module, to avoid extrapolating sparse tables); decisions
use real parts only. A ``range = [lo, hi]`` of
the source is used through its midpoint for properties and its lower end for temperature limits.

Effective layers of the concepts (models of this module; their parameters are in the data file):

* radiation gap of height L between two grey faces of emissivity eps: the linearised exchange
  q = sigma eps_eff (T1^4 - T2^4) ~ 4 sigma eps_eff T^3 (T1 - T2), eps_eff = 1/(2/eps - 1)
  (parallel grey plates, any heat-transfer text, e.g. Incropera and DeWitt, eq. 13.24), gives an
  equivalent conductivity k = 4 eps_eff sigma T^3 L + k_gas with T the local temperature. The
  gap is massless (rho = cp = 0): use a solver whose cells may have zero heat capacity
  (implicit), or put the gap in one cell.
* honeycomb core: solid conduction along the cell walls in parallel, k = phi k_s(T),
  rho = phi rho_s, cp = cp_s, with phi the relative density (core / solid). Radiation and gas
  conduction inside the cells are neglected (Swann and Pittman, NASA TN D-714, 1961, give the
  fuller model; citation recalled, not re-checked).
* standoff: insulation pierced by posts of area fraction f, parallel paths:
  k = (1 - f) k_i + f k_p, rho = (1 - f) rho_i + f rho_p, rho cp mass-weighted.

Units: SI (m, kg/m^3, W/(m K), J/(kg K), K).
"""

import tomllib
from dataclasses import dataclass, field
from importlib import resources

import numpy as np

from astpe_mdao.constants import SIGMA_SB as SIGMA
from astpe_mdao.numerics.csmath import cs_interp

_LB = 0.45359237  # kg per lb (exact, international pound)
_FT = 0.3048  # m per ft (exact)
_IN = 0.0254  # m per in (exact)
_BTU = 1055.05585262  # J per Btu (International Table Btu, exact)
_RANKINE = 5.0 / 9.0  # K per degree F (exact)

_UNITS = {
    "kg/m^3": 1.0,
    "g/cm^3": 1000.0,
    "lb/ft^3": _LB / _FT**3,
    "lb/in^3": _LB / _IN**3,
    "W/(m K)": 1.0,
    "Btu in/(ft^2 h F)": _BTU * _IN / (_FT**2 * 3600.0 * _RANKINE),
    "J/(kg K)": 1.0,
    "Btu/(lb F)": _BTU / (_LB * _RANKINE),
    "-": 1.0,
    "m": 1.0,
    "mm": 1e-3,
    "in": _IN,
}
"""SI factor of each unit the data file may use (exact definitions of the pound, foot, Btu)."""

STATUSES = ("V", "S", "U")
"""Status tags, best first (reference file sec. header)."""
PROPERTIES = ("rho", "k", "cp", "T_limit_multi", "T_limit_single", "emissivity")
ROLES = ("surface", "insulation", "bondline", "structure")
_CELL = 2e-3
"""Target cell size of the n_cells suggestion, m (meshing heuristic of this module, not data)."""


def _temperature_to_K(value, unit):
    """A temperature in K, C or F converted to K (exact offsets 273.15 K and 459.67 F)."""
    if unit == "K":
        return float(value)
    if unit == "C":
        return float(value) + 273.15
    if unit == "F":
        return (float(value) + 459.67) * _RANKINE
    raise ValueError(f"temperature unit must be one of K, C, F, got {unit!r}")


def _row_value(row):
    """The row's value in its own units: ``value``, or the midpoint of ``range``."""
    if "range" in row:
        lo, hi = row["range"]
        return 0.5 * (lo + hi)
    return row["value"]


def _check_T(T):
    """``T`` as an array with positive, finite real parts; ValueError otherwise."""
    a = np.asarray(T)
    if a.dtype.kind not in "iufc":
        raise ValueError(f"T must be numeric (K), got {T!r}")
    r = np.real(a)
    if not np.all(np.isfinite(r)) or np.any(r <= 0.0):
        raise ValueError(f"T must be finite and > 0 K, got {T!r}")
    return a.astype(float) if a.dtype.kind in "iu" else a


@dataclass(frozen=True)
class Property:
    """One property of a material: a constant or a piecewise-linear table in T.

    Attributes
    ----------
    name : str
        One of ``PROPERTIES``.
    T : numpy.ndarray
        Table temperatures, K, strictly increasing (empty for a constant).
    values : numpy.ndarray
        SI values at ``T`` (one entry for a constant).
    statuses, sources : tuple of str
        Status and source of each row.
    """

    name: str
    T: np.ndarray
    values: np.ndarray
    statuses: tuple
    sources: tuple

    def __call__(self, T):
        """The property at temperature ``T`` (K), vectorised and complex-safe."""
        T = _check_T(T)
        if self.T.size == 0:
            return self.values[0] + 0.0 * T
        out = cs_interp(T, self.T, self.values)
        r = np.real(T)
        out = np.where(r < self.T[0], self.values[0] + 0.0 * T, out)
        return np.where(r > self.T[-1], self.values[-1] + 0.0 * T, out)

    @property
    def status(self):
        """The worst status of the rows."""
        return max(self.statuses, key=STATUSES.index)


def _worst(statuses):
    return max(statuses, key=STATUSES.index) if statuses else "U"


@dataclass(frozen=True)
class Material:
    """A TPS or structural material of the library (or an effective layer material).

    Attributes
    ----------
    name, label : str
        Library key and description.
    props : dict
        ``Property`` by name (``rho``, ``k``, ``cp`` always present).
    T_limit : float or None
        Multi-use temperature limit, K.
    T_limit_single : float or None
        Single-use temperature limit, K, where sourced.
    emissivity : float or None
        Total hemispherical emissivity of the surface, where relevant.
    status : str
        Worst status over all rows (``"V"``, ``"S"`` or ``"U"``).
    source : str
        The rows' sources, one per line as ``property: [status] source``.
    """

    name: str
    label: str
    props: dict = field(repr=False)
    T_limit: float | None
    T_limit_single: float | None
    emissivity: float | None
    status: str
    source: str = field(repr=False)

    def k(self, T):
        """Thermal conductivity, W/(m K), at ``T`` (K)."""
        return self.props["k"](T)

    def rho(self, T):
        """Density, kg/m^3, at ``T`` (K)."""
        return self.props["rho"](T)

    def cp(self, T):
        """Specific heat, J/(kg K), at ``T`` (K)."""
        return self.props["cp"](T)


def _build_property(mat_name, prop, rows):
    with_T = [r for r in rows if "T" in r]
    if with_T and len(with_T) != len(rows):
        raise ValueError(f"{mat_name}.{prop}: mix of tabulated and constant rows")
    if prop in ("T_limit_multi", "T_limit_single"):
        if len(rows) != 1:
            raise ValueError(f"{mat_name}.{prop}: one row expected, got {len(rows)}")
        r = rows[0]
        v = r["range"][0] if "range" in r else r["value"]
        vals = np.array([_temperature_to_K(v, r["unit"])])
        T = np.array([])
    else:
        for r in rows:
            if r["unit"] not in _UNITS:
                raise ValueError(f"{mat_name}.{prop}: unit must be one of {sorted(_UNITS)}, "
                                 f"got {r['unit']!r}")
        if with_T:
            rows = sorted(rows, key=lambda r: _temperature_to_K(r["T"], r["T_unit"]))
            T = np.array([_temperature_to_K(r["T"], r["T_unit"]) for r in rows])
            if np.any(np.diff(T) <= 0.0):
                raise ValueError(f"{mat_name}.{prop}: repeated table temperature {T.tolist()}")
        else:
            if len(rows) != 1:
                raise ValueError(f"{mat_name}.{prop}: one constant row expected")
            T = np.array([])
        vals = np.array([_row_value(r) * _UNITS[r["unit"]] for r in rows])
    for r in rows:
        if r.get("status") not in STATUSES or not r.get("source"):
            raise ValueError(f"{mat_name}.{prop}: status must be one of {STATUSES} with a "
                             f"non-empty source, got {r.get('status')!r}, {r.get('source')!r}")
    return Property(prop, T, vals, tuple(r["status"] for r in rows),
                    tuple(r["source"] for r in rows))


def _build_material(entry):
    name = entry["name"]
    groups = {}
    for r in entry["rows"]:
        if r["property"] not in PROPERTIES:
            raise ValueError(f"{name}: property must be one of {PROPERTIES}, got {r['property']!r}")
        groups.setdefault(r["property"], []).append(r)
    for p in ("rho", "k", "cp"):
        if p not in groups:
            raise ValueError(f"{name}: missing property {p!r}")
    props = {p: _build_property(name, p, rows) for p, rows in groups.items()}

    def scalar(p):
        return float(props[p].values[0]) if p in props else None

    lines = [f"{p}: [{s}] {src}" for p, pr in props.items()
             for s, src in zip(pr.statuses, pr.sources, strict=True)]
    return Material(
        name=name,
        label=entry["label"],
        props=props,
        T_limit=scalar("T_limit_multi"),
        T_limit_single=scalar("T_limit_single"),
        emissivity=scalar("emissivity"),
        status=_worst([pr.status for pr in props.values()]),
        source="\n".join(lines),
    )


def _load():
    text = resources.files("astpe_mdao.thermal").joinpath("data/tps_materials.toml").read_text()
    data = tomllib.loads(text)
    lib = {}
    for entry in data["material"]:
        lib[entry["name"]] = _build_material(entry)
    concepts = {c["name"]: c for c in data["concept"]}
    return data["sources"], lib, concepts, data["effective"]


SOURCES, _LIBRARY, _CONCEPTS, _EFFECTIVE = _load()


def names():
    """Names of the library materials.

    Returns
    -------
    list of str
    """
    return list(_LIBRARY)


def concept_names():
    """Names of the built-in TPS concepts.

    Returns
    -------
    list of str
    """
    return list(_CONCEPTS)


def _norm(name):
    return str(name).lower().replace("-", "").replace("_", "").replace(" ", "")


def tps_material(name):
    """A library material by name.

    Parameters
    ----------
    name : str
        One of ``names()`` (case-insensitive; ``-`` and ``_`` ignored, so ``"LI-900"`` works).

    Returns
    -------
    Material

    Raises
    ------
    ValueError
        If ``name`` is not in the library (the message lists the names).
    """
    lookup = {_norm(n): n for n in _LIBRARY}
    key = _norm(name)
    if key not in lookup:
        raise ValueError(f"name must be one of {names()}, got {name!r}")
    return _LIBRARY[lookup[key]]


def _const_prop(name, value, status, source):
    return Property(name, np.array([]), np.array([float(value)]), (status,), (source,))


class _FuncProperty:
    """A property given by a function of T (effective layers); same interface as Property."""

    def __init__(self, name, func, status, source):
        self.name, self._f, self.statuses, self.sources = name, func, (status,), (source,)

    def __call__(self, T):
        return self._f(_check_T(T))

    @property
    def status(self):
        return self.statuses[0]


def radiation_gap(thickness, emissivity=None, k_gas=None):
    """Effective material of a radiation gap (model in the module docstring).

    Parameters
    ----------
    thickness : float or complex
        Gap height L, m (> 0); the equivalent k scales with it.
    emissivity : float, optional
        Emissivity of both faces, in (0, 1]; default the data file's ``gap_emissivity`` [U].
    k_gas : float, optional
        Gas conductivity, W/(m K) (>= 0); default 0 (vacuum).

    Returns
    -------
    Material
    """
    eff = _EFFECTIVE
    eps = eff["gap_emissivity"]["value"] if emissivity is None else emissivity
    kg = eff["gap_k_gas"]["value"] if k_gas is None else k_gas
    if not 0.0 < np.real(eps) <= 1.0:
        raise ValueError(f"emissivity must be in (0, 1], got {emissivity!r}")
    if np.real(kg) < 0.0:
        raise ValueError(f"k_gas must be >= 0, got {k_gas!r}")
    if np.real(thickness) <= 0.0:
        raise ValueError(f"thickness must be > 0 m, got {thickness!r}")
    eps_eff = 1.0 / (2.0 / eps - 1.0)
    st = "U" if emissivity is None else "S"
    src = ("k = 4 eps_eff sigma T^3 L + k_gas, eps_eff = 1/(2/eps - 1) (module docstring); "
           f"eps: {eff['gap_emissivity']['source'] if emissivity is None else 'user'}")
    props = {
        "k": _FuncProperty("k", lambda T: 4.0 * eps_eff * SIGMA * T**3 * thickness + kg, st, src),
        "rho": _const_prop("rho", 0.0, "S", "massless gap (model)"),
        "cp": _const_prop("cp", 0.0, "S", "massless gap (model)"),
    }
    return Material("gap", "radiation gap (effective)", props, None, None, None, st,
                    f"k: [{st}] {src}")


def honeycomb(solid="inconel718", relative_density=None):
    """Effective material of a honeycomb core (model in the module docstring).

    Parameters
    ----------
    solid : str or Material
        Core foil material.
    relative_density : float, optional
        Core density over solid density, in (0, 1]; default the data file's value [U].

    Returns
    -------
    Material
    """
    s = solid if isinstance(solid, Material) else tps_material(solid)
    phi = _EFFECTIVE["honeycomb_relative_density"]["value"] if relative_density is None \
        else relative_density
    if not 0.0 < np.real(phi) <= 1.0:
        raise ValueError(f"relative_density must be in (0, 1], got {relative_density!r}")
    st = _worst([s.status, "U" if relative_density is None else "S"])
    src = f"k = phi k_s, rho = phi rho_s, cp = cp_s of {s.name} (parallel walls, no radiation)"
    props = {
        "k": _FuncProperty("k", lambda T: phi * s.k(T), st, src),
        "rho": _FuncProperty("rho", lambda T: phi * s.rho(T), st, src),
        "cp": _FuncProperty("cp", s.cp, s.status, src),
    }
    return Material("honeycomb", f"{s.name} honeycomb core (effective)", props, s.T_limit,
                    s.T_limit_single, None, st, f"[{st}] {src}\n{s.source}")


def standoff(insulation="qfelt", post="inconel718", area_fraction=None):
    """Effective material of insulation pierced by standoff posts (parallel paths).

    Parameters
    ----------
    insulation, post : str or Material
        Insulation and post materials.
    area_fraction : float, optional
        Post area per panel area, in [0, 1); default the data file's value [U].

    Returns
    -------
    Material
    """
    i = insulation if isinstance(insulation, Material) else tps_material(insulation)
    p = post if isinstance(post, Material) else tps_material(post)
    f = _EFFECTIVE["standoff_area_fraction"]["value"] if area_fraction is None else area_fraction
    if not 0.0 <= np.real(f) < 1.0:
        raise ValueError(f"area_fraction must be in [0, 1), got {area_fraction!r}")
    st = _worst([i.status, p.status, "U" if area_fraction is None else "S"])
    src = f"parallel paths of {i.name} and {p.name} posts, post area fraction f"

    def rho(T):
        return (1.0 - f) * i.rho(T) + f * p.rho(T)

    def cp(T):
        return ((1.0 - f) * i.rho(T) * i.cp(T) + f * p.rho(T) * p.cp(T)) / rho(T)

    props = {
        "k": _FuncProperty("k", lambda T: (1.0 - f) * i.k(T) + f * p.k(T), st, src),
        "rho": _FuncProperty("rho", rho, st, src),
        "cp": _FuncProperty("cp", cp, st, src),
    }
    limits = [x for x in (i.T_limit, p.T_limit) if x is not None]
    return Material("standoff", f"{i.name} with {p.name} standoffs (effective)", props,
                    min(limits) if limits else None, None, None, st,
                    f"[{st}] {src}\n{i.source}\n{p.source}")


@dataclass(frozen=True)
class Layer:
    """One layer of a TPS concept, outer surface first.

    Attributes
    ----------
    name : str
        Layer name within the concept.
    material : Material
        Its (possibly effective) material.
    thickness : float or complex
        Thickness, m.
    n_cells : int
        Suggested number of conduction cells: 1 for a thin skin or a gap, otherwise
        ``ceil(thickness / 2 mm)`` with at least 2 (meshing heuristic, not data).
    role : str
        One of ``ROLES``.
    model : str
        ``"thin_skin"``, ``"slab"``, ``"radiation_gap"``, ``"honeycomb"`` or ``"standoff"``.
    status, source : str
        Of the default thickness (``"user"`` when given by the caller).
    """

    name: str
    material: Material
    thickness: float
    n_cells: int
    role: str
    model: str
    status: str
    source: str

    def k(self, T):
        """Conductivity of the layer's material, W/(m K)."""
        return self.material.k(T)

    def rho(self, T):
        """Density of the layer's material, kg/m^3."""
        return self.material.rho(T)

    def cp(self, T):
        """Specific heat of the layer's material, J/(kg K)."""
        return self.material.cp(T)


def _n_cells(model, thickness):
    if model in ("thin_skin", "radiation_gap"):
        return 1
    return max(2, int(np.ceil(np.real(thickness) / _CELL)))


def concept(name, thicknesses=None, materials=None):
    """A built-in TPS concept as a list of layers, outer surface first.

    Parameters
    ----------
    name : str
        One of ``concept_names()``: ``tps_a`` and ``tps_b`` (AIAA 2010-1122 Figure 18),
        ``slab``, ``radiation_gap``, ``honeycomb``, ``standoff``, ``ablator_subliner``.
    thicknesses : sequence or dict, optional
        Layer thicknesses in m (real or complex, > 0): a sequence of one per layer, or a dict by
        layer name overriding some. Default: the data file's thicknesses (with their status).
    materials : dict, optional
        Material (library name or ``Material``) by layer name, overriding the defaults;
        required for the ``ablator`` layer of ``ablator_subliner``.

    Returns
    -------
    list of Layer

    Raises
    ------
    ValueError
        On an unknown concept or layer name, a wrong number of thicknesses, a non-positive
        thickness or a missing ablator material.
    """
    if name not in _CONCEPTS:
        raise ValueError(f"name must be one of {concept_names()}, got {name!r}")
    spec = _CONCEPTS[name]["layers"]
    lnames = [s["name"] for s in spec]
    th = {s["name"]: (s["thickness"] * _UNITS[s["unit"]], s["status"], s["source"])
          for s in spec}
    if thicknesses is not None:
        if isinstance(thicknesses, dict):
            over = thicknesses
        else:
            seq = list(np.atleast_1d(thicknesses))
            if len(seq) != len(lnames):
                raise ValueError(f"thicknesses must have {len(lnames)} entries ({lnames}) for "
                                 f"concept {name!r}, got {len(seq)}")
            over = dict(zip(lnames, seq, strict=True))
        for key, val in over.items():
            if key not in th:
                raise ValueError(f"thicknesses key must be one of {lnames}, got {key!r}")
            if not np.isfinite(np.real(val)) or np.real(val) <= 0.0:
                raise ValueError(f"thicknesses[{key!r}] must be > 0 m, got {val!r}")
            th[key] = (val, "user", "user")
    mats = dict(materials or {})
    for key in mats:
        if key not in th:
            raise ValueError(f"materials key must be one of {lnames}, got {key!r}")
    layers = []
    for s in spec:
        t, st, src = th[s["name"]]
        m = mats.get(s["name"], s["material"])
        if isinstance(m, Material):
            mat = m
        elif s["model"] == "radiation_gap" and s["name"] not in mats:
            mat = radiation_gap(t)
        elif s["model"] == "honeycomb" and s["name"] not in mats:
            mat = honeycomb()
        elif s["model"] == "standoff" and s["name"] not in mats:
            mat = standoff()
        elif m == "":
            raise ValueError(f"materials must give layer {s['name']!r} of concept {name!r} "
                             f"(one of {names()}): {_CONCEPTS[name].get('note', '')}")
        else:
            mat = tps_material(m)
        layers.append(Layer(s["name"], mat, t, _n_cells(s["model"], t), s["role"], s["model"],
                            st, src))
    return layers
