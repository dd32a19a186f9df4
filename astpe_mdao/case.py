"""Case files: TOML -> validated, SI-valued objects (DESIGN.md section 2 and 5).

A case file describes a vehicle, a flight condition and a study. Every value is checked before any
computation starts; a bad file raises :class:`CaseError`, whose one-line message names the file,
the key path (``vehicle.inlet.ramp_angles[1]``), the bad value and what is allowed. Unknown keys
are errors with a did-you-mean suggestion.

Numbers are SI (angles in rad). A string ``"<number> <unit>"`` such as ``"27 km"`` or ``"5 deg"``
is converted with OpenMDAO's unit system (``openmdao.utils.units``). The format, with every key,
default and unit, is documented in ``docs/case-files.md``; :func:`schema_markdown` generates the
key tables there from the schema below, so the two cannot drift apart.
"""

import datetime as _dt
import difflib
import math
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from types import SimpleNamespace
from typing import Any

from openmdao.utils.units import convert_units, is_compatible, valid_units

STUDIES = ("inlet", "sem_aero", "combustor", "sem", "beam", "tps")
DRIVERS = ("none", "doe", "optimize", "dessqp")
OPTIMIZERS = ("SLSQP", "COBYLA", "trust-constr")
_REQUIRED = object()


class CaseError(Exception):
    """A case file is invalid. ``str(err)`` is one line naming file, key, value and what is allowed.

    Attributes
    ----------
    path : str
        The case file.
    key : str
        Dotted key path with list indices, e.g. ``vehicle.inlet.ramp_angles[1]`` ('' for the file).
    value : object
        The offending value (``None`` when the key is missing).
    allowed : str
        What would have been accepted.
    """

    def __init__(self, path, key, value, allowed):
        self.path, self.key, self.value, self.allowed = str(path), key, value, allowed
        shown = "" if value is None else f" = {_show(value)}"
        where = f"{self.path}: {key}{shown}: " if key else f"{self.path}: "
        super().__init__(f"{where}{allowed}")


def _show(value):
    text = repr(value) if not isinstance(value, str) else '"' + value + '"'
    return text if len(text) <= 60 else text[:57] + "..."


@dataclass(frozen=True)
class Field:
    """One case-file key: its type, default, SI units, bounds and documentation.

    ``kind`` is ``quantity`` (number or "<number> <unit>", stored in ``units``), ``float``, ``int``,
    ``str``, ``bool`` or ``datetime`` (a TOML datetime or ISO 8601 string, UT). ``array`` makes it
    a non-empty list of that kind with ``min_len``..``max_len`` items.
    """

    kind: str
    doc: str
    default: Any = _REQUIRED
    units: str | None = None
    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    hi_open: bool = False
    choices: tuple | None = None
    array: bool = False
    min_len: int = 1
    max_len: int = 16
    shown_units: str | None = None  # units in which bounds are quoted in messages and docs
    default_doc: str | None = None  # the docs' default column when the default is computed

    def describe_bounds(self):
        """Human-readable 'allowed' text for this field."""
        if self.choices:
            return "one of " + ", ".join(repr(c) for c in self.choices)
        u = self.shown_units or self.units or ""
        parts = []
        if self.lo is not None:
            parts.append(f"{'>' if self.lo_open else '>='} {_fmt(self.lo, self.units, u)}")
        if self.hi is not None:
            parts.append(f"{'<' if self.hi_open else '<='} {_fmt(self.hi, self.units, u)}")
        what = {
            "quantity": f"a number in {self.units} or a string '<number> <unit>'"
            if self.units not in (None, "")
            else "a number",
            "float": "a number",
            "int": "an integer",
            "str": "a string",
            "bool": "true or false",
            "datetime": "an ISO 8601 date-time (UT)",
        }[self.kind]
        if self.array:
            what = f"a list of {self.min_len} to {self.max_len} items, each {what}"
        return what + (" " + " and ".join(parts) if parts else "")


def _fmt(v, units, shown):
    if units and shown and shown != units:
        v = convert_units(v, units, shown)
    return f"{v:g}{(' ' + shown) if shown else ''}"


def _q(doc, units, default=_REQUIRED, lo=None, hi=None, shown=None, **kw):
    return Field("quantity", doc, default, units, lo, hi, shown_units=shown, **kw)


DEG = math.pi / 180.0

#: SEM (study sem_aero) case keys: section -> key -> (SEMParams field, default, shown units).
#: Bounds and meanings come from astpe_mdao.vehicle.geometry.BOUNDS (one source of truth).
SEM_KEYS = {
    "forebody": {
        "length": ("forebody_length", _REQUIRED, None),
        "span": ("span", _REQUIRED, None),
        "inner_span": ("inner_span", _REQUIRED, None),
        "planform_exponent": ("planform_exponent", 0.5, None),
        "wedge_exponent": ("wedge_exponent", 0.5, None),
        "wedge_angle": ("wedge_angle", _REQUIRED, "deg"),
    },
    "engine": {
        "design_mach": ("design_mach", _REQUIRED, None),
        "ramp_angles": ("ramp_angles", _REQUIRED, "deg"),
        "isolator_length": ("isolator_length", _REQUIRED, None),
        "combustor_constant_length": ("combustor_constant_length", _REQUIRED, None),
        "combustor_expanding_length": ("combustor_expanding_length", _REQUIRED, None),
        "combustor_area_ratio": ("combustor_area_ratio", _REQUIRED, None),
        "nozzle_length": ("nozzle_length", _REQUIRED, None),
        "nozzle_ramp_angle": ("nozzle_ramp_angle", _REQUIRED, "deg"),
        "cowl_extension": ("cowl_extension", 0.0, None),
        "cowl_thickness": ("cowl_thickness", 0.01, None),
    },
    "upper": {
        "height": ("upper_height", _REQUIRED, None),
        "nose_exponent": ("upper_nose_exponent", 2.0, None),
        "boattail_start": ("boattail_start", _REQUIRED, None),
        "base_height": ("base_height", _REQUIRED, None),
    },
    "control": {
        "chord": ("flap_chord", _REQUIRED, None),
        "span": ("flap_span", _REQUIRED, None),
    },
}

#: Which vehicle sections each study reads; the others must be absent.
STUDY_VEHICLE = {
    "inlet": ("inlet",),
    "sem_aero": ("forebody", "engine", "upper", "control", "aero"),
    "combustor": ("combustor",),
    "sem": ("forebody", "engine", "upper", "control", "aero", "scramjet"),
    "beam": ("forebody", "engine", "upper", "control", "aero", "structure"),
    "tps": ("tps",),
}

#: Top-level sections a study does not read (they must be absent from its case files).
STUDY_UNUSED = {"combustor": ("flight", "atmosphere", "analysis", "trajectory"),
                "inlet": ("analysis", "trajectory"), "sem_aero": ("analysis", "trajectory"),
                "beam": ("analysis", "trajectory"), "sem": ("trajectory",),
                "tps": ("flight", "atmosphere", "analysis")}

#: Keys of [vehicle.combustor] that [vehicle.scramjet] (study sem) takes over unchanged; the
#: duct's geometry comes from [vehicle.engine] and the entry state from the inlet.
SCRAMJET_KEYS = ("mechanism", "fuel", "mixing_length", "mixing_efficiency", "profile",
                 "injection_angle", "fuel_temperature", "fuel_speed", "pilot_species",
                 "pilot_fraction", "pilot_temperature", "pilot_speed", "pilot_angle",
                 "pilot_mixing_length", "skin_friction", "wall_temperature", "rtol", "n_out")


def _combustor_schema():
    q = _q
    opt = {"default": None}
    return {
        "mechanism": Field(
            "str",
            "Cantera YAML mechanism: a file in astpe_mdao/chemistry/mechanisms/, Cantera's data "
            "path, or a path.",
            "kundu_jeta.yaml",
        ),
        "fuel": Field("str", "Fuel species of the mechanism.", "C12H23"),
        "entry_pressure": q("Entry static pressure.", "Pa", _REQUIRED, 1.0e3, 1.0e7,
                            lo_open=True),
        "entry_temperature": q("Entry static temperature.", "K", _REQUIRED, 300.0, 3000.0),
        "entry_mach": q("Entry frozen Mach number (supersonic).", "", _REQUIRED, 1.0, 6.0,
                        lo_open=True),
        "phi": q("Fuel equivalence ratio.", "", _REQUIRED, 0.0, 3.0, lo_open=True),
        "width": q("Duct width.", "m", 0.1, 0.0, 10.0, lo_open=True),
        "entry_height": q("Duct height at the entry.", "m", 0.05, 0.0, 10.0, lo_open=True),
        "constant_length": q("Constant-area length (isolator/combustor).", "m", None, 0.0,
                             20.0, default_doc="`0.75 m`; not allowed with area_x"),
        "expanding_length": q("Linearly expanding length.", "m", None, 0.0, 20.0, lo_open=True,
                              default_doc="`0.75 m`; not allowed with area_x"),
        "area_ratio": q("Exit over entry area.", "", None, 1.0, 10.0,
                        default_doc="`2.0`, or the last of area_ratios"),
        "area_x": q("Stations of a user-defined area profile A(x), from the entry (first 0, "
                    "ascending, the last is the combustor length); replaces constant_length "
                    "and expanding_length. area_ratio then scales the profile's expansion: "
                    "ratio_k' = 1 + (ratio_k - 1) (area_ratio - 1) / (ratio_last - 1), so the "
                    "exit ratio is area_ratio.", "m", None, 0.0, 20.0, array=True, min_len=2,
                    max_len=64),
        "area_ratios": Field("float", "Area over entry area A/A_entry at the area_x stations "
                             "(first 1, last > 1), linear in between.", None, lo=0.0, hi=10.0,
                             lo_open=True, array=True, min_len=2, max_len=64),
        "injector_x": q("Injector station from the entry (one injector).", "m", None, 0.0,
                        20.0, default_doc="`0.05 m`; not allowed with port_x"),
        "mixing_length": q("Mixing length.", "m", 0.5, 0.0, 20.0, lo_open=True),
        "mixing_efficiency": q("Mixed fraction of the fuel at the end of the mixing length.",
                               "", 0.9, 0.0, 1.0, lo_open=True),
        "profile": Field("str", "Mixing profile (of every port and the pilot).", "rogers",
                         choices=("rogers", "northam_anderson", "linear")),
        "injection_angle": q("Injection angle to the axis (default of the ports and the "
                             "pilot).", "rad", 0.0, 0.0, 90 * DEG, shown="deg"),
        "fuel_temperature": q("Fuel static temperature at injection (default of the ports and "
                              "the pilot).", "K", 300.0, 50.0, 2000.0),
        "fuel_speed": q("Fuel injection speed (default of the ports and the pilot).", "m/s",
                        300.0, 0.0, 3000.0),
        "port_x": q("Stations of the fuel ports from the entry, in any order (replaces "
                    "injector_x); the other port_* lists need one item per port.", "m", None,
                    0.0, 20.0, array=True),
        "port_share": Field("float", "Fraction of the fuel mass flow through each port (phi "
                            "sets the total); they sum to 1; default: equal shares.", None,
                            lo=0.0, hi=1.0, lo_open=True, array=True),
        "port_temperature": q("Fuel static temperature of each port; default "
                              "fuel_temperature.", "K", None, 50.0, 2000.0, array=True),
        "port_speed": q("Injection speed of each port (axial momentum speed cos(angle)); "
                        "default fuel_speed.", "m/s", None, 0.0, 3000.0, array=True),
        "port_angle": q("Injection angle of each port to the axis (the northam_anderson "
                        "profile depends on it); default injection_angle.", "rad", None, 0.0,
                        90 * DEG, shown="deg", array=True),
        "port_mixing_length": q("Mixing length of each port; default mixing_length. Every port "
                                "and the pilot mix to mixing_efficiency.", "m",
                                None, 0.0, 20.0, lo_open=True, array=True),
        "pilot_species": Field("str", "Pilot injectant: a species of the mechanism other than "
                               "the fuel (e.g. H2 for a hydrocarbon); default: no pilot. The "
                               "combustion efficiency stays that of the main fuel.", **opt),
        "pilot_fraction": q("Pilot mass flow over the main fuel mass flow (required with "
                            "pilot_species).", "", None, 0.0, 1.0, lo_open=True),
        "pilot_x": q("Pilot station from the entry; default: the first port (or injector_x).",
                     "m", None, 0.0, 20.0),
        "pilot_temperature": q("Pilot static temperature; default fuel_temperature.", "K",
                               None, 50.0, 2000.0),
        "pilot_speed": q("Pilot injection speed; default fuel_speed.", "m/s", None, 0.0,
                         3000.0),
        "pilot_angle": q("Pilot injection angle to the axis; default injection_angle.", "rad",
                         None, 0.0, 90 * DEG, shown="deg"),
        "pilot_mixing_length": q("Pilot mixing length; default mixing_length.", "m", None, 0.0,
                                 20.0, lo_open=True),
        "skin_friction": Field("float", "Wall skin-friction coefficient C_f.", 0.002, lo=0.0,
                               hi=0.05),
        "wall_temperature": q("Wall temperature (heat transfer by Reynolds analogy).", "K",
                              1000.0, 100.0, 4000.0),
        "rtol": Field("float", "Integrator relative tolerance.", 1e-6, lo=1e-12, hi=1e-2),
        "n_out": Field("int", "Profile output stations.", 101, lo=3, hi=10001),
    }


def _structure_schema():
    q = _q
    return {
        "material": Field("str", "Skin material (astpe_mdao.structure.materials: aluminium "
                          "2024-T3, 2219-T87, Ti-6Al-4V, Inconel 718; names as "
                          "`astpe_mdao.structure.materials.names()`).", "Ti-6Al-4V"),
        "safety_factor": Field("float", "Factor of safety on the allowable stress.", 1.5,
                               lo=1.0, hi=5.0),
        "min_gauge": q("Minimum skin thickness.", "m", 0.5e-3, 0.0, 0.1, lo_open=True,
                       shown="mm"),
        "n_modes": Field("int", "Elastic modes computed.", 6, lo=1, hi=40),
        "timoshenko": Field("bool", "Timoshenko beam (shear deformation and rotary inertia) "
                            "instead of Euler-Bernoulli.", False),
        "tps_areal_mass": q("TPS mass per wetted area, spread over the section perimeter "
                            "(until TPSOPT sizes it).", "kg/m**2", 0.0, 0.0, 1000.0),
        "item_names": Field("str", "Non-structural mass items (systems, payload, engine, "
                            "fuel), one name each; the item_* lists need one value per item.",
                            None, array=True, min_len=0, max_len=64),
        "item_mass": q("Mass of each item.", "kg", None, 0.0, 1.0e7, array=True, min_len=0,
                       max_len=64),
        "item_x0": q("Station of each item from the nose (the start of a distributed item).",
                     "m", None, 0.0, 1000.0, array=True, min_len=0, max_len=64),
        "item_x1": q("End station of a distributed item (equal to item_x0 for a point mass); "
                     "default: point masses.", "m", None, 0.0, 1000.0, array=True, min_len=0,
                     max_len=64),
        "load_alpha": q("Angle of attack of each load case at the case's Mach number and "
                        "altitude: its external-aero line load, balanced by the inertial relief "
                        "of the free beam (heave and pitch accelerations; the load factor "
                        "lift / (m g) is an output).", "rad", [0.0], -30 * DEG, 30 * DEG,
                        shown="deg", array=True, max_len=16),
    }


def _tps_schema():
    q = _q
    arr = {"array": True, "max_len": 64}
    return {
        "concept": Field("str", "TPS concept of every patch (astpe_mdao.thermal.materials."
                         "concept_names()).", "tps_a"),
        "sized_layer": Field("str", "The concept's layer to size (the insulation).", "qfelt"),
        "properties": Field("str", "Layer properties as functions of temperature, or at each "
                            "layer's reference temperature (compiled, ~100x faster).",
                            "reference", choices=("temperature", "reference")),
        "emissivity": Field("float", "Surface emissivity.", 0.85, lo=0.0, hi=1.0),
        "initial_temperature": q("Initial temperature of the stack.", "K", 300.0, 100.0,
                                 2000.0),
        "sink_areal_heat_capacity": q("rho c thickness of the structure under the bondline "
                                      "(a heat sink; 0: adiabatic back face).", "J/(m**2*K)",
                                      4865.0, 0.0, 1.0e7),
        "wall_temperature": q("Wall temperature of the heating correlations (the cold-wall "
                              "flux).", "K", 300.0, 100.0, 3000.0),
        "hot_wall": Field("bool", "Apply the hot-wall factor 1 - h_w/h_0 with the conduction's "
                          "own surface temperature (fixed-point iteration of the history).",
                          True),
        "patch_names": Field("str", "Patch names; the patch_* lists need one value per "
                             "patch.", _REQUIRED, **arr),
        "patch_x0": q("Patch start station (the heating's running length starts at 0).", "m",
                      _REQUIRED, 0.0, 1000.0, **arr),
        "patch_x1": q("Patch end station.", "m", _REQUIRED, 0.0, 1000.0, **arr),
        "patch_area": q("Patch wetted area.", "m**2", _REQUIRED, 0.0, 1.0e4, lo_open=True,
                        **arr),
        "patch_inclination": q("Local surface inclination (tangent wedge) at zero alpha.",
                               "rad", _REQUIRED, -30 * DEG, 45 * DEG, shown="deg", **arr),
        "n_shape": Field("int", "Shape functions of the thickness within a patch.", 2, lo=1,
                         hi=6),
        "min_thickness": q("Minimum sized thickness.", "m", 1.0e-3, 0.0, 1.0, lo_open=True,
                           shown="mm"),
        "initial_thickness": q("Initial (uniform) sized thickness of the optimisation; "
                               "default: the size-to-limit thickness of the hottest patch, "
                               "everywhere.", "m", None, 0.0, 1.0, lo_open=True, shown="mm"),
    }


def _sem_schema():
    from astpe_mdao.vehicle.geometry import BOUNDS

    out = {}
    for sec, keys in SEM_KEYS.items():
        out[sec] = {}
        for key, (name, default, shown) in keys.items():
            lo, hi, units, desc = BOUNDS[name]
            units = "" if units == "unitless" else units
            doc = desc[0].upper() + desc[1:] + "."
            arr = {"array": True, "max_len": 6} if name == "ramp_angles" else {}
            out[sec][key] = _q(doc, units, default, lo, hi, shown=shown, **arr)
    out["engine"]["gamma"] = Field(
        "float", "Ratio of specific heats of the air.", 1.4, lo=1.0, hi=1.67, lo_open=True
    )
    out["aero"] = {
        "wall_temperature": _q(
            "Wall temperature for skin friction and heating.", "K", 300.0, 100.0, 4000.0
        ),
        "transition_re_theta": Field(
            "float",
            "Transition criterion Re_theta / M_e (laminar below, turbulent above).",
            250.0,
            lo=1.0,
            hi=1.0e5,
        ),
        "structural_nodes": Field(
            "int", "Structural nodes (line loads, section properties).", 21, lo=3, hi=201
        ),
        "moment_reference": _q(
            "Moment reference point x (from the nose); default: the volume centroid.",
            "m",
            None,
            0.0,
            1000.0,
        ),
    }
    return out

#: The schema: section -> key -> Field (or nested section). Defaults are documented values.
SCHEMA = {
    "case": {
        "name": Field("str", "Case name; the default output folder is out/<name>/.", ""),
        "study": Field("str", "What the case computes.", _REQUIRED, choices=STUDIES),
        "description": Field("str", "Free text, copied into the summary.", ""),
    },
    "flight": {
        "mach": _q("Freestream Mach number.", "", _REQUIRED, 1.0, 30.0, lo_open=True),
        "altitude": _q("Geometric altitude.", "m", _REQUIRED, -5000.0, 1.0e6, shown="km"),
        "alpha": _q("Angle of attack (nose up).", "rad", 0.0, -30 * DEG, 30 * DEG, shown="deg"),
        "delta": _q(
            "Control-surface deflection, trailing edge down (studies sem_aero and sem).",
            "rad",
            0.0,
            -30 * DEG,
            30 * DEG,
            shown="deg",
        ),
    },
    "atmosphere": {
        "f107": Field(
            "float", "Daily F10.7 solar flux (previous day), sfu.", 150.0, lo=0.0, hi=400.0
        ),
        "f107a": Field("float", "81-day mean F10.7, sfu.", 150.0, lo=0.0, hi=400.0),
        "ap": Field("float", "Daily geomagnetic Ap index.", 4.0, lo=0.0, hi=400.0),
        "date": Field(
            "datetime", "Epoch of the flight (UT) for NRLMSISE-00.", "2000-03-20T12:00:00"
        ),
        "latitude": _q("Geodetic latitude.", "rad", 45 * DEG, -90 * DEG, 90 * DEG, shown="deg"),
        "longitude": _q(
            "Longitude (east positive).", "rad", 0.0, -180 * DEG, 360 * DEG, shown="deg"
        ),
    },
    "vehicle": {
        "inlet": {
            "design_mach": _q(
                "Mach number of the shock-on-lip design point.", "", _REQUIRED, 1.5, 25.0
            ),
            "ramp_angles": _q(
                "Flow turning of each compression ramp.",
                "rad",
                _REQUIRED,
                0.0,
                30 * DEG,
                shown="deg",
                lo_open=True,
                array=True,
                max_len=6,
            ),
            "capture_height": _q(
                "Lip height above the first ramp's leading edge.",
                "m",
                _REQUIRED,
                0.0,
                50.0,
                lo_open=True,
            ),
            "width": _q("Inlet span (the capture width).", "m", 1.0, 0.0, 50.0, lo_open=True),
            "gamma": Field(
                "float", "Ratio of specific heats of the air.", 1.4, lo=1.0, hi=1.67, lo_open=True
            ),
        },
        **_sem_schema(),
        "combustor": _combustor_schema(),
        "structure": _structure_schema(),
        "tps": _tps_schema(),
        "scramjet": {
            "injector_station": _q("Fuel injector station behind the combustor entrance (the "
                                   "end of the isolator).", "m", 0.05, 0.0, 20.0),
            **{k: _combustor_schema()[k] for k in SCRAMJET_KEYS},
        },
    },
    "trajectory": {
        "time": _q("Times of the trajectory table (study tps; until the trajectory issue).",
                   "s", [0.0, 1.0], 0.0, 1.0e6, array=True, min_len=2, max_len=400),
        "mach": _q("Mach number at each time.", "", [5.0, 5.0], 0.0, 30.0, array=True,
                   min_len=2, max_len=400),
        "altitude": _q("Geometric altitude at each time.", "m", [30e3, 30e3], 0.0, 86e3,
                       shown="km", array=True, min_len=2, max_len=400),
        "alpha": _q("Angle of attack at each time.", "rad", [0.0, 0.0], -30 * DEG, 30 * DEG,
                    shown="deg", array=True, min_len=2, max_len=400),
        "steps": Field("int", "Conduction time steps over the table's span.", 600, lo=10,
                       hi=100000),
    },
    "analysis": {
        "mass": _q("Vehicle mass for the trim check (study sem; lift = load_factor m g).",
                   "kg", 1000.0, 0.0, 1.0e7, lo_open=True),
        "load_factor": Field("float", "Load factor n_z of the trim check.", 1.0, lo=-10.0,
                             hi=10.0),
        "trim": Field("bool", "Find the alpha and delta that zero M_y and balance lift.", True),
        "control_sweep": _q("Deflections of the control-effectiveness sweep (Figure 13); empty: "
                            "none.", "rad", [-10 * DEG, -5 * DEG, 0.0, 5 * DEG, 10 * DEG],
                            -30 * DEG, 30 * DEG, shown="deg", array=True, min_len=0,
                            max_len=41),
        "nozzle_characteristics": Field("int", "Characteristics of the nozzle's ramp-corner "
                                        "fan.", 12, lo=2, hi=200),
    },
    "driver": {
        "type": Field(
            "str",
            "'none': one analysis; 'doe': a design of experiments over "
            "[driver.factors]; 'optimize': SciPy optimisation; 'dessqp': the hybrid "
            "differential evolution + SQP optimiser (AIAA 2010-1122 sec. II.C, "
            "astpe_mdao.optimize.driver.DESSQPDriver).",
            "none",
            choices=DRIVERS,
        ),
        "optimizer": Field(
            "str", "SciPy method for type = 'optimize'.", "SLSQP", choices=OPTIMIZERS
        ),
        "maxiter": Field("int", "Iteration limit for type = 'optimize'.", 100, lo=1, hi=100000),
        "tol": Field(
            "float",
            "Convergence tolerance for type = 'optimize'.",
            1e-8,
            lo=0.0,
            hi=1.0,
            lo_open=True,
        ),
        "seed": Field("int", "Seed of the type = 'dessqp' run (same seed, same run).", 0, lo=0,
                      hi=2**31 - 1),
        "pop_size": Field("int", "DE population size for type = 'dessqp'.", 20, lo=4, hi=10000),
        "max_generations": Field("int", "DE generation limit for type = 'dessqp'.", 50, lo=0,
                                 hi=100000),
        "max_evaluations": Field("int", "Analysis budget for type = 'dessqp' (checked after each "
                                 "generation or local search; 0: no budget).", 0, lo=0,
                                 hi=10000000),
        "strategy": Field("str", "DE mutation scheme for type = 'dessqp'.", "rand/1/bin",
                          choices=("rand/1/bin", "best/1/bin", "current-to-best/1")),
        "F": Field("float", "DE differential weight for type = 'dessqp'.", 0.7, lo=0.0, hi=2.0,
                   lo_open=True),
        "CR": Field("float", "DE crossover probability for type = 'dessqp'.", 0.9, lo=0.0,
                    hi=1.0),
        "switch": Field("str", "When type = 'dessqp' starts an SQP local search: every "
                        "switch_every generations, or when the population CV ratio exceeds "
                        "cv_threshold.", "generations", choices=("generations", "cv")),
        "switch_every": Field("int", "Generations between local searches (switch = "
                              "'generations').", 10, lo=1, hi=100000),
        "cv_threshold": Field("float", "CV ratio CV_k / CV_k-1 above which switch = 'cv' fires "
                              "(the paper uses 1.0, 1.2, 1.5).", 1.2, lo=0.0, hi=100.0,
                              lo_open=True),
        "cv_reference": Field("str", "switch = 'cv' compares the CV with the previous "
                              "generation's ('previous', the paper's rule) or with the CV at the "
                              "last local search ('last_search': the contraction since then).",
                              "previous", choices=("previous", "last_search")),
        "cv": Field("str", "Coefficient-of-variation definition: 'paper' |mean|/std or 'usual' "
                    "std/|mean|.", "paper", choices=("paper", "usual")),
        "sqp": Field("str", "Local optimiser of type = 'dessqp': SciPy SLSQP; 'ipopt' (cyipopt, "
                     "the 'ipopt' extra); pyoptsparse's SLSQP, IPOPT or SNOPT when pyoptsparse "
                     "is installed; 'auto' takes the best installed. A named backend that is not "
                     "installed is an error.", "slsqp",
                     choices=("auto", "slsqp", "ipopt", "pyoptsparse-slsqp", "pyoptsparse-ipopt",
                              "pyoptsparse-snopt")),
        "sqp_maxiter": Field("int", "Iterations of each SQP pass of type = 'dessqp'.", 100,
                             lo=1, hi=100000),
        "sqp_ftol": Field("float", "Convergence tolerance of each SQP pass (SLSQP ftol, IPOPT "
                          "tol) on the scaled objective.", 1e-10, lo=0.0, hi=1.0, lo_open=True),
        "stall_generations": Field("int", "Stop type = 'dessqp' when the best has not improved "
                                   "for this many generations (0: never).", 0, lo=0,
                                   hi=100000),
        "target": Field("float", "Stop type = 'dessqp' when a feasible best reaches this "
                        "objective value (SI units of the objective; at or above it when "
                        "maximize = true). Default: no target.", None),
        "record": Field("str", "What each analysis of type = 'dessqp' records: 'responses' "
                        "(design variables, objective, constraints; the final case records "
                        "everything) or 'all' (every output at every analysis; costs more, see "
                        "docs/optimization.md).", "responses", choices=("responses", "all")),
        "progress": Field("bool", "Progress bar of type = 'dessqp' on standard error (shown "
                          "only on a terminal).", True),
        "objective": Field("str", "Output to optimise (see 'outputs' below).", ""),
        "maximize": Field("bool", "Maximise the objective instead of minimising it.", False),
    },
    "output": {
        "dir": Field("str", "Output folder; overrides out/<name>/ (the --out option wins).", ""),
        "plots": Field("bool", "Write DIR/plots/*.png.", True),
    },
}

#: Tables of arrays and arrays of tables under [driver], validated by hand below.
DRIVER_TABLES = {
    "factors": "table: variable = list of values (DOE levels, full factorial)",
    "design_vars": "array of tables {name, lower, upper}",
    "constraints": "array of tables {name, lower and/or upper, or equals}",
}

#: Model inputs a study may vary (DOE factors, design variables): name -> (case key, Field).
INPUTS = {
    "inlet": {
        "mach": ("flight.mach", SCHEMA["flight"]["mach"]),
        "altitude": ("flight.altitude", SCHEMA["flight"]["altitude"]),
        "alpha": ("flight.alpha", SCHEMA["flight"]["alpha"]),
        "design_mach": ("vehicle.inlet.design_mach", SCHEMA["vehicle"]["inlet"]["design_mach"]),
        "ramp_angles": ("vehicle.inlet.ramp_angles", SCHEMA["vehicle"]["inlet"]["ramp_angles"]),
        "capture_height": (
            "vehicle.inlet.capture_height",
            SCHEMA["vehicle"]["inlet"]["capture_height"],
        ),
    },
}

INPUTS["sem_aero"] = {
    "mach": ("flight.mach", SCHEMA["flight"]["mach"]),
    "altitude": ("flight.altitude", SCHEMA["flight"]["altitude"]),
    "alpha": ("flight.alpha", SCHEMA["flight"]["alpha"]),
    "delta": ("flight.delta", SCHEMA["flight"]["delta"]),
    **{
        name: (f"vehicle.{sec}.{key}", SCHEMA["vehicle"][sec][key])
        for sec, keys in SEM_KEYS.items()
        for key, (name, _, _) in keys.items()
    },
}

SCHEMA["flight"]["phi"] = _q("Fuel equivalence ratio of the engine (study sem).", "", 0.4, 0.0,
                             3.0, lo_open=True)
_SJ = SCHEMA["vehicle"]["scramjet"]
INPUTS["sem"] = {
    **INPUTS["sem_aero"],
    "phi": ("flight.phi", SCHEMA["flight"]["phi"]),
    "injector_station": ("vehicle.scramjet.injector_station", _SJ["injector_station"]),
    "mixing_length": ("vehicle.scramjet.mixing_length", _SJ["mixing_length"]),
    "mixing_efficiency": ("vehicle.scramjet.mixing_efficiency", _SJ["mixing_efficiency"]),
    "fuel_T": ("vehicle.scramjet.fuel_temperature", _SJ["fuel_temperature"]),
    "fuel_speed": ("vehicle.scramjet.fuel_speed", _SJ["fuel_speed"]),
    "injection_angle": ("vehicle.scramjet.injection_angle", _SJ["injection_angle"]),
}

INPUTS["beam"] = {k: v for k, v in INPUTS["sem_aero"].items() if k not in ("delta", "alpha")}
INPUTS["beam"]["tps_areal_mass"] = ("vehicle.structure.tps_areal_mass",
                                    SCHEMA["vehicle"]["structure"]["tps_areal_mass"])

INPUTS["tps"] = {}

_CB = SCHEMA["vehicle"]["combustor"]
INPUTS["combustor"] = {
    "p_in": ("vehicle.combustor.entry_pressure", _CB["entry_pressure"]),
    "T_in": ("vehicle.combustor.entry_temperature", _CB["entry_temperature"]),
    "M_in": ("vehicle.combustor.entry_mach", _CB["entry_mach"]),
    "phi": ("vehicle.combustor.phi", _CB["phi"]),
    "area_ratio": ("vehicle.combustor.area_ratio", _CB["area_ratio"]),
    "mixing_length": ("vehicle.combustor.mixing_length", _CB["mixing_length"]),
    "mixing_efficiency": ("vehicle.combustor.mixing_efficiency", _CB["mixing_efficiency"]),
    # the geometry and injection inputs of the combustor component (not with every spec: see
    # unavailable_inputs)
    "width": ("vehicle.combustor.width", _CB["width"]),
    "entry_height": ("vehicle.combustor.entry_height", _CB["entry_height"]),
    "constant_length": ("vehicle.combustor.constant_length", _CB["constant_length"]),
    "expanding_length": ("vehicle.combustor.expanding_length", _CB["expanding_length"]),
    "injector_x": ("vehicle.combustor.injector_x", _CB["injector_x"]),
    "fuel_T": ("vehicle.combustor.fuel_temperature", _CB["fuel_temperature"]),
    "fuel_speed": ("vehicle.combustor.fuel_speed", _CB["fuel_speed"]),
    "injection_angle": ("vehicle.combustor.injection_angle", _CB["injection_angle"]),
}


def unavailable_inputs(data):
    """Study inputs that this case's model does not have: {name: reason}. A combustor with an
    area profile has no constant/expanding length inputs; one with fuel ports no injector_x."""
    out = {}
    if data["case"]["study"] == "combustor":
        c = data["vehicle"]["combustor"]
        if c.get("area_x") is not None:
            for k in ("constant_length", "expanding_length"):
                out[k] = "the combustor has an area profile (area_x), not two lengths"
        if c.get("port_x") is not None:
            out["injector_x"] = "the combustor has fuel ports (port_x), not one injector"
    return out

#: Outputs a study may use as objective or constraint: name -> SI units (and docs).
OUTPUTS = {
    "inlet": {
        "mass_capture": ("", "captured mass flow over rho V A_capture"),
        "mdot_capture": ("kg/s", "captured mass flow"),
        "M_cowl": ("", "cowl-plane Mach number"),
        "p_cowl": ("Pa", "cowl-plane static pressure"),
        "T_cowl": ("K", "cowl-plane static temperature"),
        "p0_recovery": ("", "cowl-plane total-pressure recovery"),
        "ke_efficiency": ("", "kinetic-energy efficiency"),
        "M_throat": ("", "isolator-entrance Mach number"),
        "p_throat": ("Pa", "isolator-entrance static pressure"),
        "T_throat": ("K", "isolator-entrance static temperature"),
        "p0_recovery_throat": ("", "isolator-entrance total-pressure recovery"),
        "ke_efficiency_throat": ("", "isolator-entrance kinetic-energy efficiency"),
        "throat_height": ("m", "isolator-entrance height"),
        "internal_contraction": ("", "cowl-plane over isolator-entrance height"),
        "kantrowitz_margin": ("", "Kantrowitz limit over internal contraction, minus 1"),
    },
    "sem_aero": {
        "F_x": ("N", "body-axis force, forward"),
        "F_z": ("N", "body-axis force, down"),
        "M_y": ("N*m", "pitching moment, nose up, about the moment reference point"),
        "lift": ("N", "lift"),
        "drag": ("N", "drag"),
        "C_L": ("", "lift coefficient on the planform area"),
        "C_D": ("", "drag coefficient on the planform area"),
        "C_M": ("", "pitching-moment coefficient (planform area, body length)"),
        "L_over_D": ("", "lift-to-drag ratio"),
        "hinge_moment": ("N*m", "control-surface hinge moment, trailing edge up"),
        "dF_z": ("N", "body-axis normal-force increment of the control deflection"),
        "dM_y": ("N*m", "pitching-moment increment of the control deflection"),
        "volume": ("m**3", "vehicle volume"),
        "wetted_area": ("m**2", "wetted area"),
        "planform_area": ("m**2", "planform (reference) area"),
        "capture_height": ("m", "inlet capture height"),
        "length": ("m", "vehicle length"),
    },
    "sem": {
        "F_x": ("N", "total body-axis force, forward (all subsystems)"),
        "F_z": ("N", "total body-axis force, down"),
        "M_y": ("N*m", "total pitching moment, nose up, about the moment reference point"),
        "thrust": ("N", "uninstalled thrust (stream-thrust accounting)"),
        "drag": ("N", "thrust minus the net force along the flight path"),
        "lift": ("N", "lift"),
        "net_axial_force": ("N", "net force along the flight path"),
        "specific_impulse": ("s", "fuel specific impulse"),
        "mdot_fuel": ("kg/s", "fuel mass flow"),
        "mdot_capture": ("kg/s", "captured air mass flow"),
        "combustion_efficiency": ("", "fuel burned over fuel injected"),
        "combustor_M_min": ("", "smallest frozen Mach number in the combustor"),
        "isolator_margin": ("", "isolator pressure-rise margin (< 0 unstarts)"),
        "C_L": ("", "lift coefficient"),
        "C_M": ("", "pitching-moment coefficient"),
        "hinge_moment": ("N*m", "flap hinge moment, trailing edge up"),
        "volume": ("m**3", "vehicle volume"),
        "length": ("m", "vehicle length"),
    },
    "beam": {
        "mass_structure": ("kg", "sized structural (skin) mass"),
        "mass_total": ("kg", "total mass of the beam model"),
        "x_cg": ("m", "centre of gravity from the nose"),
        "I_yy": ("kg*m**2", "pitch inertia about the centre of gravity"),
        "freq_1": ("Hz", "first elastic bending frequency"),
    },
    "tps": {
        "mass_tps": ("kg", "TPS mass (size to limit)"),
    },
    "combustor": {
        "p_exit": ("Pa", "exit static pressure"),
        "T_exit": ("K", "exit static temperature"),
        "M_exit": ("", "exit frozen Mach number"),
        "stream_thrust_exit": ("N", "exit stream thrust"),
        "combustion_efficiency": ("", "fuel burned over fuel injected"),
        "M_min": ("", "smallest frozen Mach number in the duct"),
    },
}

_UNIT_RE = re.compile(
    r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([A-Za-z_][\w*/^().\- ]*)?$"
)


class _Loader:
    def __init__(self, path):
        self.path = path

    def err(self, key, value, allowed):
        return CaseError(self.path, key, value, allowed)

    def number(self, key, raw, f):
        if isinstance(raw, bool) or not isinstance(raw, int | float | str):
            raise self.err(key, raw, f.describe_bounds())
        if isinstance(raw, str):
            if f.kind != "quantity":
                raise self.err(key, raw, f.describe_bounds())
            value = self.quantity(key, raw, f)
        else:
            try:
                value = float(raw)
            except OverflowError:
                raise self.err(key, raw, f.describe_bounds()) from None
        if not math.isfinite(value):
            raise self.err(key, raw, "must be finite: " + f.describe_bounds())
        if f.kind == "int":
            if isinstance(raw, float) and not raw.is_integer():
                raise self.err(key, raw, f.describe_bounds())
            value = int(value)
        lo_bad = f.lo is not None and (value <= f.lo if f.lo_open else value < f.lo)
        hi_bad = f.hi is not None and (value >= f.hi if f.hi_open else value > f.hi)
        if lo_bad or hi_bad:
            raise self.err(key, raw, "must be " + f.describe_bounds())
        return value

    def quantity(self, key, raw, f):
        m = _UNIT_RE.match(raw)
        if not m or len(raw) > 80 or re.search(r"\*\*\s*[-+]?\d{3,}", raw):
            raise self.err(key, raw, f.describe_bounds())
        value = float(m.group(1))
        unit = (m.group(2) or "").strip()
        if not unit:
            return value
        si = f.units or ""
        try:
            ok = valid_units(unit) and (is_compatible(unit, si) if si else False)
            if ok:
                value = convert_units(value, unit, si)
        except Exception:  # openmdao's unit parser raises several types for malformed units
            ok = False
        if not ok:
            what = f"a unit compatible with {si}" if si else "no unit (dimensionless)"
            raise self.err(key, raw, f"unit '{unit}' is not {what}: {f.describe_bounds()}")
        return float(value)

    def scalar(self, key, raw, f):
        if f.kind in ("quantity", "float", "int"):
            return self.number(key, raw, f)
        if f.kind == "str":
            if not isinstance(raw, str) or len(raw) > 2000:
                raise self.err(key, raw, f.describe_bounds())
            if f.choices and raw not in f.choices:
                hint = difflib.get_close_matches(raw, f.choices, n=1)
                extra = f" (did you mean '{hint[0]}'?)" if hint else ""
                raise self.err(key, raw, f.describe_bounds() + extra)
            return raw
        if f.kind == "bool":
            if not isinstance(raw, bool):
                raise self.err(key, raw, f.describe_bounds())
            return raw
        if f.kind == "datetime":
            if isinstance(raw, _dt.datetime):
                return raw.replace(tzinfo=None)
            if isinstance(raw, str):
                try:
                    return _dt.datetime.fromisoformat(raw).replace(tzinfo=None)
                except ValueError:
                    pass
            raise self.err(key, raw, f.describe_bounds())
        raise AssertionError(f.kind)  # schema error, not user input

    def value(self, key, raw, f):
        if not f.array:
            return self.scalar(key, raw, f)
        if not isinstance(raw, list) or not (f.min_len <= len(raw) <= f.max_len):
            raise self.err(key, raw, f.describe_bounds())
        return [self.scalar(f"{key}[{i}]", r, f) for i, r in enumerate(raw)]

    def section(self, prefix, raw, schema, extra=()):
        if not isinstance(raw, dict):
            raise self.err(prefix, raw, "must be a table")
        out = {}
        for k in raw:
            if k not in schema and k not in extra:
                names = list(schema) + list(extra)
                hint = difflib.get_close_matches(k, names, n=1)
                extra_txt = f"; did you mean '{hint[0]}'?" if hint else ""
                full = f"{prefix}.{k}" if prefix else k
                raise self.err(full, None, f"unknown key (allowed: {', '.join(names)}){extra_txt}")
        for k, spec in schema.items():
            full = f"{prefix}.{k}" if prefix else k
            if isinstance(spec, dict):
                extra_keys = tuple(DRIVER_TABLES) if full == "driver" else ()
                out[k] = self.section(full, raw.get(k, {}), spec, extra=extra_keys)
            elif k in raw:
                out[k] = self.value(full, raw[k], spec)
            elif spec.default is _REQUIRED:
                raise self.err(full, None, f"is required: {spec.describe_bounds()}")
            elif spec.default is None:
                out[k] = None
            else:
                out[k] = (
                    self.value(full, spec.default, spec) if spec.kind != "str" else spec.default
                )
        return out


def _namespace(d):
    """Sections become attribute namespaces; ``driver.factors`` stays a dict of variable names."""
    return SimpleNamespace(
        **{k: _namespace(v) if isinstance(v, dict) and k != "factors" else v for k, v in d.items()}
    )


@dataclass
class Case:
    """A validated case: every value in SI units (angles in rad).

    Attributes
    ----------
    path : Path
        The case file.
    name, study, description : str
        From ``[case]``; ``name`` defaults to the file stem.
    flight, atmosphere, vehicle, driver, output, analysis : SimpleNamespace
        The sections, attribute access by key (``analysis``: study sem only).
    data : dict
        The same values as plain nested dicts (for the summary and the recorder metadata).
    """

    path: Path
    name: str
    study: str
    description: str
    flight: SimpleNamespace
    atmosphere: SimpleNamespace
    vehicle: SimpleNamespace
    driver: SimpleNamespace
    output: SimpleNamespace
    data: dict = field(repr=False)
    analysis: SimpleNamespace = None
    trajectory: SimpleNamespace = None

    def atmosphere_options(self):
        """Keyword arguments of :func:`astpe_mdao.atmosphere.atmosphere` and the ``Atmosphere``
        component (space weather, date, latitude and longitude in deg)."""
        atm = self.atmosphere
        return {
            "f107": atm.f107,
            "f107a": atm.f107a,
            "ap": atm.ap,
            "date": atm.date.isoformat(),
            "lat": math.degrees(atm.latitude),
            "lon": math.degrees(atm.longitude),
        }


def load_case(path):
    """Read and validate a case file.

    Parameters
    ----------
    path : str or Path
        The TOML file.

    Returns
    -------
    Case

    Raises
    ------
    CaseError
        Anything wrong with the file: unreadable, bad TOML, unknown or missing keys, bad values,
        or a design that is infeasible before any computation (e.g. ramps that cannot put their
        shocks on the lip).
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise CaseError(
            path, "", None, f"cannot read the case file ({exc.__class__.__name__}: {exc})"
        ) from None
    return loads_case(text, path)


def loads_case(text, path="<string>"):
    """Validate a case given as TOML text; ``path`` is used in error messages only."""
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CaseError(path, "", None, f"invalid TOML: {exc}") from None
    except (ValueError, RecursionError) as exc:  # e.g. deeply nested arrays
        raise CaseError(path, "", None, f"invalid TOML: {exc}") from None
    ld = _Loader(path)
    case_sec = ld.section("case", raw.get("case", {}), SCHEMA["case"])
    used = STUDY_VEHICLE[case_sec["study"]]
    veh = raw.get("vehicle", {})
    if isinstance(veh, dict):
        for k in veh:
            if k in SCHEMA["vehicle"] and k not in used:
                raise ld.err(
                    f"vehicle.{k}",
                    None,
                    f"section not used by study '{case_sec['study']}' "
                    f"(it reads: {', '.join('vehicle.' + u for u in used)})",
                )
    schema = dict(SCHEMA)
    schema["vehicle"] = {k: v for k, v in SCHEMA["vehicle"].items() if k in used}
    for sec in STUDY_UNUSED.get(case_sec["study"], ()):
        if sec in raw:
            raise ld.err(sec, None, f"section not used by study '{case_sec['study']}'")
        del schema[sec]
    raw, where = _problem_sections(ld, raw)
    data = ld.section("", raw, schema, extra=tuple(PROBLEM_SECTIONS))
    data["driver"].update(_driver_tables(ld, raw.get("driver", {}), data, where))
    if not data["case"]["name"]:
        data["case"]["name"] = Path(str(path)).stem if path != "<string>" else "case"
    if not re.fullmatch(r"[A-Za-z0-9_.\-]{1,80}", data["case"]["name"]):
        raise ld.err(
            "case.name",
            data["case"]["name"],
            "1 to 80 letters, digits, '_', '-' or '.' (it names the output folder)",
        )
    _check_study(ld, data)
    for sec in STUDY_UNUSED.get(data["case"]["study"], ()):
        data[sec] = {}
    ns = {k: _namespace(v) for k, v in data.items() if k != "case"}
    return Case(
        path=Path(str(path)),
        name=data["case"]["name"],
        study=data["case"]["study"],
        description=data["case"]["description"],
        data=data,
        **ns,
    )


#: Top-level optimisation-problem sections: section -> the [driver] key it stands for.
PROBLEM_SECTIONS = {"design_variables": "design_vars", "constraints": "constraints",
                    "objective": "objective"}


def _problem_sections(ld, raw):
    """Map the top-level ``[[design_variables]]``, ``[[constraints]]`` and ``[objective]``
    sections onto ``[driver]`` (the equivalent ``[[driver.design_vars]]``,
    ``[[driver.constraints]]``, ``driver.objective`` and ``driver.maximize``).

    Returns the raw document to validate and ``where``: driver key -> the key to name in error
    messages.
    """
    where = {"design_vars": "driver.design_vars", "constraints": "driver.constraints",
             "objective": "driver.objective"}
    present = [k for k in PROBLEM_SECTIONS if k in raw]
    if not present:
        return raw, where
    raw = dict(raw)
    drv = raw.get("driver", {})
    if not isinstance(drv, dict):
        raise ld.err("driver", drv, "must be a table")
    drv = dict(drv)
    for sec in present:
        key = PROBLEM_SECTIONS[sec]
        clash = [k for k in ((key, "maximize") if sec == "objective" else (key,)) if k in drv]
        if clash:
            raise ld.err(
                sec, None,
                f"given twice: as [{sec}] and as driver.{clash[0]}; keep one of the two forms",
            )
        value = raw.pop(sec)
        if sec == "objective":
            if not isinstance(value, dict):
                raise ld.err("objective", value, "must be a table: name = '<output>', maximize")
            for k in value:
                if k not in ("name", "maximize"):
                    raise ld.err(f"objective.{k}", None, "unknown key (allowed: name, maximize)")
            if "name" not in value:
                raise ld.err("objective.name", None, "is required: a study output")
            drv["objective"] = value["name"]
            if "maximize" in value:
                if not isinstance(value["maximize"], bool):
                    raise ld.err("objective.maximize", value["maximize"], "true or false")
                drv["maximize"] = value["maximize"]
            where["objective"] = "objective.name"
        else:
            drv[key] = value
            where[key] = sec
    raw["driver"] = drv
    return raw, where


def _driver_tables(ld, raw, data, where=None):
    """Validate [driver.factors], [[driver.design_vars]] and [[driver.constraints]] (or the
    top-level [[design_variables]] and [[constraints]]; ``where`` names their keys)."""
    where = where or {"design_vars": "driver.design_vars", "constraints": "driver.constraints",
                      "objective": "driver.objective"}
    study = data["case"]["study"]
    inputs, outputs = INPUTS[study], OUTPUTS[study]
    out = {"factors": {}, "design_vars": [], "constraints": []}
    dtype = data["driver"]["type"]

    missing = unavailable_inputs(data)

    def var_name(key, name, table, what):
        if not isinstance(name, str) or name not in table:
            hint = difflib.get_close_matches(name, table, n=1) if isinstance(name, str) else []
            extra = f"; did you mean '{hint[0]}'?" if hint else ""
            raise ld.err(key, name, f"must be {what}: {', '.join(table)}{extra}")
        if table is inputs and name in missing:
            raise ld.err(key, name, f"is not an input of this case's model: {missing[name]}")
        return name

    factors = raw.get("factors", {})
    if not isinstance(factors, dict):
        raise ld.err("driver.factors", factors, "must be a table: variable = [values]")
    for name, levels in factors.items():
        key = f"driver.factors.{name}"
        var_name(key, name, inputs, "a study input")
        f = inputs[name][1]
        if f.array:
            raise ld.err(
                key,
                None,
                "array inputs cannot be DOE factors; use driver.type = "
                "'optimize' or several case files",
            )
        if not isinstance(levels, list) or not 1 <= len(levels) <= 1000:
            raise ld.err(
                key, levels, f"must be a list of 1 to 1000 values, each {f.describe_bounds()}"
            )
        out["factors"][name] = [ld.scalar(f"{key}[{i}]", v, f) for i, v in enumerate(levels)]

    for tname, table in (("design_vars", inputs), ("constraints", outputs)):
        items = raw.get(tname, [])
        if not isinstance(items, list):
            raise ld.err(
                where[tname], items, f"must be an array of tables ([[{where[tname]}]])"
            )
        for i, item in enumerate(items):
            key = f"{where[tname]}[{i}]"
            if not isinstance(item, dict):
                raise ld.err(key, item, "must be a table")
            allowed = ("name", "lower", "upper") + (("equals",) if tname == "constraints" else ())
            for k in item:
                if k not in allowed:
                    hint = difflib.get_close_matches(k, allowed, n=1)
                    extra = f"; did you mean '{hint[0]}'?" if hint else ""
                    raise ld.err(
                        f"{key}.{k}", None, f"unknown key (allowed: {', '.join(allowed)}){extra}"
                    )
            if "name" not in item:
                raise ld.err(f"{key}.name", None, "is required")
            name = var_name(
                f"{key}.name",
                item["name"],
                table,
                "a study input" if tname == "design_vars" else "a study output",
            )
            if tname == "design_vars":
                f = inputs[name][1]
            else:
                f = Field("quantity", "", units=outputs[name][0])
            entry = {"name": name}
            for bound in ("lower", "upper", "equals"):
                if bound in item:
                    entry[bound] = ld.scalar(f"{key}.{bound}", item[bound], f)
            if tname == "design_vars" and not ("lower" in entry and "upper" in entry):
                raise ld.err(key, None, "a design variable needs both lower and upper")
            if tname == "constraints" and not (set(entry) & {"lower", "upper", "equals"}):
                raise ld.err(key, None, "a constraint needs lower, upper or equals")
            if "equals" in entry and ({"lower", "upper"} & set(entry)):
                raise ld.err(
                    f"{key}.equals", item["equals"], "cannot be combined with lower or upper"
                )
            if "lower" in entry and "upper" in entry and entry["lower"] >= entry["upper"]:
                raise ld.err(f"{key}.upper", item["upper"], "must be greater than lower")
            out[tname].append(entry)

    if dtype == "doe" and not out["factors"]:
        raise ld.err("driver.factors", None, "driver.type = 'doe' needs at least one factor")
    if dtype in ("optimize", "dessqp"):
        if not out["design_vars"]:
            raise ld.err(
                where["design_vars"],
                None,
                f"driver.type = '{dtype}' needs at least one [[{where['design_vars']}]]",
            )
        obj = data["driver"]["objective"]
        var_name(where["objective"], obj, outputs, "a study output")
    return out


def sem_params(vehicle):
    """:class:`~astpe_mdao.vehicle.geometry.SEMParams` from a validated ``vehicle`` dict."""
    import numpy as np

    from astpe_mdao.vehicle.geometry import SEMParams

    kw = {}
    for sec, keys in SEM_KEYS.items():
        for key, (name, _, _) in keys.items():
            v = vehicle[sec][key]
            kw[name] = np.array(v, dtype=float) if isinstance(v, list) else v
    return SEMParams(**kw)


def _sem_key(name):
    for sec, keys in SEM_KEYS.items():
        for key, (field_name, _, _) in keys.items():
            if field_name == name:
                return f"vehicle.{sec}.{key}"
    return "vehicle"


def scramjet_spec(vehicle):
    """:class:`~astpe_mdao.vehicle.combustor.CombustorSpec` of the SEM's isolator/combustor duct
    (study sem): the duct starts at the isolator entrance; its width, heights and lengths come
    from ``[vehicle.engine]`` and ``[vehicle.forebody]`` (the entry height, the SEM's throat
    height, is a model input), the fuel and mixing from ``[vehicle.scramjet]``."""
    from astpe_mdao.vehicle.combustor import CombustorSpec, Pilot

    c, e = vehicle["scramjet"], vehicle["engine"]
    pilot = None
    if c["pilot_species"] is not None:
        pilot = Pilot(species=c["pilot_species"], fraction=c["pilot_fraction"],
                      T=c["pilot_temperature"], speed=c["pilot_speed"], angle=c["pilot_angle"],
                      mixing_length=c["pilot_mixing_length"])
    return CombustorSpec(
        mechanism=c["mechanism"], fuel=c["fuel"], width=vehicle["forebody"]["inner_span"],
        entry_height=0.05,
        constant_length=e["isolator_length"] + e["combustor_constant_length"],
        expanding_length=e["combustor_expanding_length"],
        injector_x=e["isolator_length"] + c["injector_station"],
        mixing_length=c["mixing_length"], mixing_efficiency=c["mixing_efficiency"],
        profile=c["profile"], injection_angle=c["injection_angle"],
        fuel_T=c["fuel_temperature"], fuel_speed=c["fuel_speed"], cf=c["skin_friction"],
        T_wall=c["wall_temperature"], pilot=pilot,
    )


def combustor_spec(vehicle):
    """:class:`~astpe_mdao.vehicle.combustor.CombustorSpec` from a validated ``vehicle`` dict
    (the fuel ports, the pilot and the area profile included)."""
    from astpe_mdao.vehicle.combustor import CombustorSpec, FuelPort, Pilot

    c = vehicle["combustor"]
    ports = ()
    if c["port_x"] is not None:
        n = len(c["port_x"])

        def each(key):
            return c[key] if c[key] is not None else [None] * n

        shares = c["port_share"] if c["port_share"] is not None else [1.0 / n] * n
        ports = tuple(
            FuelPort(x=x, share=sh, T=T, speed=v, angle=a, mixing_length=lm)
            for x, sh, T, v, a, lm in zip(
                c["port_x"], shares, each("port_temperature"), each("port_speed"),
                each("port_angle"), each("port_mixing_length"), strict=True))
    pilot = None
    if c["pilot_species"] is not None:
        pilot = Pilot(species=c["pilot_species"], fraction=c["pilot_fraction"], x=c["pilot_x"],
                      T=c["pilot_temperature"], speed=c["pilot_speed"], angle=c["pilot_angle"],
                      mixing_length=c["pilot_mixing_length"])
    area = c["area_x"] is not None
    return CombustorSpec(
        mechanism=c["mechanism"],
        fuel=c["fuel"],
        width=c["width"],
        entry_height=c["entry_height"],
        constant_length=0.0 if area else _default(c, "constant_length"),
        expanding_length=c["area_x"][-1] if area else _default(c, "expanding_length"),
        injector_x=ports[0].x if ports else _default(c, "injector_x"),
        mixing_length=c["mixing_length"],
        mixing_efficiency=c["mixing_efficiency"],
        profile=c["profile"],
        injection_angle=c["injection_angle"],
        fuel_T=c["fuel_temperature"],
        fuel_speed=c["fuel_speed"],
        cf=c["skin_friction"],
        T_wall=c["wall_temperature"],
        ports=ports,
        pilot=pilot,
        area_x=tuple(c["area_x"]) if area else None,
        area_ratios=tuple(c["area_ratios"]) if area else None,
    )


#: Defaults of the combustor keys whose schema default is None (they depend on other keys).
_COMBUSTOR_DEFAULTS = {"constant_length": 0.75, "expanding_length": 0.75, "injector_x": 0.05,
                       "area_ratio": 2.0}


def _default(c, key):
    return _COMBUSTOR_DEFAULTS[key] if c[key] is None else c[key]


def _check_combustor_ports(ld, c, species):
    """Check the fuel ports, the pilot and the area profile of a validated [vehicle.combustor]
    table ``c``, and fill in the defaults that depend on other keys (``area_ratio``, a study
    input, needs a value)."""
    key = "vehicle.combustor."
    area = c["area_x"] is not None
    if area != (c["area_ratios"] is not None):
        have, lack = ("area_x", "area_ratios") if area else ("area_ratios", "area_x")
        raise ld.err(key + lack, None, f"is required with {have} (the area profile A(x))")
    if area:
        xs, rs = c["area_x"], c["area_ratios"]
        for k in ("constant_length", "expanding_length"):
            if c[k] is not None:
                raise ld.err(key + k, c[k], "cannot be combined with area_x (the area profile "
                             "sets the duct; remove one of them)")
        if len(rs) != len(xs):
            raise ld.err(key + "area_ratios", rs,
                         f"must have one item per area_x station ({len(xs)} of them)")
        if xs[0] != 0.0:
            raise ld.err(key + "area_x[0]", xs[0], "must be 0 (the combustor entry)")
        for i in range(1, len(xs)):
            if not xs[i] > xs[i - 1]:
                raise ld.err(f"{key}area_x[{i}]", xs[i],
                             f"must be greater than area_x[{i - 1}] = {xs[i - 1]:g} m "
                             "(stations ascend)")
        if rs[0] != 1.0:
            raise ld.err(key + "area_ratios[0]", rs[0], "must be 1 (A/A_entry at the entry)")
        if not rs[-1] > 1.0:
            raise ld.err(f"{key}area_ratios[{len(rs) - 1}]", rs[-1],
                         "must be > 1 (area_ratio scales the expansion ratio_last - 1)")
        length = xs[-1]
        if c["area_ratio"] is None:
            c["area_ratio"] = rs[-1]
    else:
        for k in ("constant_length", "expanding_length"):
            c[k] = _default(c, k)
        length = c["constant_length"] + c["expanding_length"]
    c["area_ratio"] = _default(c, "area_ratio")
    inside = (f"must lie inside the duct (0 <= x < {length:g} m, the "
              + ("last area_x station)" if area else "constant_length + expanding_length)"))
    ports = c["port_x"] is not None
    for k in ("port_share", "port_temperature", "port_speed", "port_angle",
              "port_mixing_length"):
        if c[k] is None:
            continue
        if not ports:
            raise ld.err(key + k, c[k], "needs port_x (the port stations)")
        if len(c[k]) != len(c["port_x"]):
            raise ld.err(key + k, c[k],
                         f"must have one item per port_x station ({len(c['port_x'])} of them)")
    if ports:
        if c["injector_x"] is not None:
            raise ld.err(key + "injector_x", c["injector_x"],
                         "cannot be combined with port_x (use port_x alone)")
        for i, x in enumerate(c["port_x"]):
            if not x < length:
                raise ld.err(f"{key}port_x[{i}]", x, inside)
        if c["port_share"] is not None:
            total = math.fsum(c["port_share"])
            if not abs(total - 1.0) <= 1e-6:
                raise ld.err(key + "port_share", c["port_share"],
                             f"the shares of the fuel mass flow must sum to 1 (to 1e-6), not "
                             f"{total:.9g}")
    else:
        c["injector_x"] = _default(c, "injector_x")
        if not c["injector_x"] < length:
            raise ld.err(key + "injector_x", c["injector_x"], inside)
    pilot_keys = ("pilot_fraction", "pilot_x", "pilot_temperature", "pilot_speed",
                  "pilot_angle", "pilot_mixing_length")
    if c["pilot_species"] is None:
        for k in pilot_keys:
            if c[k] is not None:
                raise ld.err(key + k, c[k], "needs pilot_species (the pilot injectant)")
        return
    sp = c["pilot_species"]
    if sp not in species:
        hint = [n for n in species if n.upper() == sp.upper()] or difflib.get_close_matches(
            sp, species, n=1)
        extra = f" (did you mean '{hint[0]}'?)" if hint else ""
        raise ld.err(key + "pilot_species", sp,
                     f"not a species of {c['mechanism']}: {', '.join(species)}{extra}")
    if sp == c["fuel"]:
        raise ld.err(key + "pilot_species", sp,
                     f"must be another species than the fuel ({c['fuel']}): for more fuel "
                     "ports use port_x")
    if c["pilot_fraction"] is None:
        raise ld.err(key + "pilot_fraction", None,
                     "is required with pilot_species: " + _CB["pilot_fraction"].describe_bounds())
    if c["pilot_x"] is not None and not c["pilot_x"] < length:
        raise ld.err(key + "pilot_x", c["pilot_x"], inside)


def _mechanism_species(ld, section, c):
    """Species of the table ``c``'s mechanism, checked: it loads, has the fuel, and the O2 and
    N2 of the air."""
    from astpe_mdao.chemistry.mechanism import load_mechanism, mechanism_error_reason

    try:
        mech = load_mechanism(c["mechanism"])
    except Exception as exc:  # Cantera raises its own error types for unreadable files
        raise ld.err(
            f"{section}.mechanism", c["mechanism"],
            f"cannot load the mechanism: {mechanism_error_reason(exc)}",
        ) from None
    names = list(mech.species_names)
    if c["fuel"] not in names:
        raise ld.err(f"{section}.fuel", c["fuel"],
                     f"not a species of {c['mechanism']}: {', '.join(names)}")
    if "O2" not in names or "N2" not in names:
        raise ld.err(f"{section}.mechanism", c["mechanism"],
                     "the mechanism needs O2 and N2 for the air")
    return names


def _check_structure(ld, c):
    """[vehicle.structure]: a known material, item lists of one length, load lists of one."""
    from astpe_mdao.structure.materials import material, material_names

    try:
        material(c["material"])
    except ValueError:
        raise ld.err("vehicle.structure.material", c["material"],
                     f"one of {', '.join(material_names())} (case-insensitive)") from None
    n = None
    for key in ("item_names", "item_mass", "item_x0", "item_x1"):
        if c[key] is None:
            continue
        if n is None:
            n = len(c[key])
        elif len(c[key]) != n:
            raise ld.err(f"vehicle.structure.{key}", c[key],
                         f"one value per item ({n} items from the item_* lists before it)")
    if n and (c["item_mass"] is None or c["item_x0"] is None):
        raise ld.err("vehicle.structure.item_mass", c["item_mass"],
                     "items need item_mass and item_x0")
    if c["item_x1"] is not None:
        for i, (a, b) in enumerate(zip(c["item_x0"], c["item_x1"], strict=True)):
            if b < a:
                raise ld.err(f"vehicle.structure.item_x1[{i}]", b,
                             f">= item_x0[{i}] = {a:g} m")


def _check_tps(ld, data):
    """[vehicle.tps] and [trajectory]: known concept and layer, lists of one length each."""
    from astpe_mdao.thermal.materials import concept, concept_names

    c = data["vehicle"]["tps"]
    try:
        layers = concept(c["concept"])
    except ValueError:
        raise ld.err("vehicle.tps.concept", c["concept"],
                     f"one of {', '.join(concept_names())}") from None
    names = [lay.name for lay in layers]
    if c["sized_layer"] not in names:
        raise ld.err("vehicle.tps.sized_layer", c["sized_layer"],
                     f"a layer of {c['concept']}: {', '.join(names)}")
    n = len(c["patch_names"])
    for key in ("patch_x0", "patch_x1", "patch_area", "patch_inclination"):
        if len(c[key]) != n:
            raise ld.err(f"vehicle.tps.{key}", c[key], f"one value per patch ({n})")
    for i, (a, b) in enumerate(zip(c["patch_x0"], c["patch_x1"], strict=True)):
        if not b > a:
            raise ld.err(f"vehicle.tps.patch_x1[{i}]", b, f"> patch_x0[{i}] = {a:g} m")
    tr = data["trajectory"]
    m = len(tr["time"])
    for key in ("mach", "altitude", "alpha"):
        if len(tr[key]) != m:
            raise ld.err(f"trajectory.{key}", tr[key], f"one value per time ({m})")
    if any(b <= a for a, b in zip(tr["time"][:-1], tr["time"][1:], strict=True)):
        raise ld.err("trajectory.time", tr["time"], "strictly increasing times")
    if any(v <= 1.0 for v in tr["mach"]):
        raise ld.err("trajectory.mach", tr["mach"], "supersonic (> 1) at every time")


def _check_study(ld, data):
    """Feasibility checks that need a (cheap) model evaluation before anything is run."""
    if data["case"]["study"] == "combustor":

        c = data["vehicle"]["combustor"]
        names = _mechanism_species(ld, "vehicle.combustor", c)
        _check_combustor_ports(ld, c, names)
        return
    if data["case"]["study"] == "sem":
        c = data["vehicle"]["scramjet"]
        names = _mechanism_species(ld, "vehicle.scramjet", c)
        if c["pilot_species"] is not None and (c["pilot_species"] not in names
                                               or c["pilot_species"] == c["fuel"]):
            raise ld.err("vehicle.scramjet.pilot_species", c["pilot_species"],
                         f"a species of {c['mechanism']} other than the fuel: "
                         f"{', '.join(n for n in names if n != c['fuel'])}")
        if (c["pilot_species"] is None) != (c["pilot_fraction"] is None):
            raise ld.err("vehicle.scramjet.pilot_fraction", c["pilot_fraction"],
                         "pilot_species and pilot_fraction go together")
        e = data["vehicle"]["engine"]
        length = e["combustor_constant_length"] + e["combustor_expanding_length"]
        if not c["injector_station"] < length:
            raise ld.err("vehicle.scramjet.injector_station", c["injector_station"],
                         f"must lie inside the {length:g} m combustor")
    if data["case"]["study"] == "tps":
        _check_tps(ld, data)
        return
    if data["case"]["study"] == "beam":
        _check_structure(ld, data["vehicle"]["structure"])
    if data["case"]["study"] in ("sem_aero", "sem", "beam"):
        from astpe_mdao.errors import AstpeAnalysisError
        from astpe_mdao.vehicle.geometry import build_geometry

        try:
            build_geometry(sem_params(data["vehicle"]), gamma=data["vehicle"]["engine"]["gamma"])
        except ValueError as exc:
            name = str(exc).split(" ", 1)[0]
            raise ld.err(_sem_key(name), None, f"geometry: {exc}") from None
        except AstpeAnalysisError as exc:
            raise ld.err("vehicle", None, f"infeasible SEM geometry: {exc.reason}") from None
        return
    if data["case"]["study"] == "inlet":
        from astpe_mdao.errors import AstpeAnalysisError
        from astpe_mdao.vehicle.inlet import inlet_geometry

        inl = data["vehicle"]["inlet"]
        try:
            inlet_geometry(
                inl["design_mach"], inl["ramp_angles"], inl["capture_height"], inl["gamma"]
            )
        except AstpeAnalysisError as exc:
            raise ld.err(
                "vehicle.inlet.ramp_angles",
                [f"{math.degrees(a):g} deg" for a in inl["ramp_angles"]],
                f"no shock-on-lip design at design_mach = {inl['design_mach']:g}: {exc.reason}",
            ) from None


def schema_markdown():
    """Markdown tables of every key: name, type and allowed values, default, meaning."""
    lines = []

    def walk(prefix, sec):
        rows = []
        for k, spec in sec.items():
            if isinstance(spec, dict):
                continue
            d = spec.default_doc or (
                "required"
                if spec.default is _REQUIRED
                else "see meaning"
                if spec.default is None
                else (
                    f"`{spec.default!r}`"
                    if not isinstance(spec.default, float) or not spec.units
                    else f"`{_fmt(spec.default, spec.units, spec.shown_units or spec.units)}`"
                )
            )
            rows.append(f"| `{k}` | {spec.describe_bounds()} | {d} | {spec.doc} |")
        if rows:
            lines.extend(
                [
                    f"\n### `[{prefix}]`\n",
                    "| key | allowed | default | meaning |",
                    "|---|---|---|---|",
                    *rows,
                ]
            )
        for k, spec in sec.items():
            if isinstance(spec, dict):
                walk(f"{prefix}.{k}" if prefix else k, spec)

    walk("", SCHEMA)
    return "\n".join(lines)


def studies_markdown():
    """Markdown tables of each study's inputs (DOE factors, design variables) and outputs
    (objectives, constraints)."""
    lines = []
    for study in STUDIES:
        lines += [
            f"\n### Study inputs (DOE factors and design variables) of the `{study}` study\n",
            "| name | case key |",
            "|---|---|",
        ]
        lines += [f"| `{n}` | `{key}` |" for n, (key, _) in INPUTS[study].items()]
        arrays = [n for n, (_, f) in INPUTS[study].items() if f.array]
        if arrays:
            names = ", ".join(f"`{a}`" for a in arrays)
            lines.append(f"\nArray inputs ({names}) can be design variables but not DOE factors.")
        lines += [
            f"\n### Study outputs (objectives and constraints) of the `{study}` study\n",
            "| name | SI units | meaning |",
            "|---|---|---|",
        ]
        lines += [f"| `{n}` | {u or '-'} | {d} |" for n, (u, d) in OUTPUTS[study].items()]
    return "\n".join(lines)


if __name__ == "__main__":  # python -m astpe_mdao.case  -> the generated tables of case-files.md
    print(schema_markdown())
    print("\n<!-- studies -->")
    print(studies_markdown())
