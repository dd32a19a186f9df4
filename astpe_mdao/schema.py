"""The case-file schema primitives and the sections every study shares (DESIGN.md section 5).

:class:`Field` describes one key (type, default, SI units, bounds, documentation) and
:class:`CaseError` is the one-line error of a bad case file. The common sections (``[case]``,
``[flight]``, ``[atmosphere]``, ``[driver]``, ``[output]``) live here; each study declares its own
sections next to its model in :mod:`astpe_mdao.studies`, and :mod:`astpe_mdao.case` assembles the
whole schema and loads case files against it.
"""

import math
from dataclasses import dataclass
from typing import Any

from openmdao.utils.units import convert_units

#: Driver types of ``driver.type``.
DRIVERS = ("none", "doe", "optimize", "dessqp")
#: SciPy methods of ``driver.type = 'optimize'``.
OPTIMIZERS = ("SLSQP", "COBYLA", "trust-constr")
#: Marks a key without a default: the case file must give it.
REQUIRED = object()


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
    default: Any = REQUIRED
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
            parts.append(f"{'>' if self.lo_open else '>='} {fmt_value(self.lo, self.units, u)}")
        if self.hi is not None:
            parts.append(f"{'<' if self.hi_open else '<='} {fmt_value(self.hi, self.units, u)}")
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


def fmt_value(v, units, shown):
    """``v`` (in ``units``) as text in the ``shown`` units, e.g. ``"30 deg"``."""
    if units and shown and shown != units:
        v = convert_units(v, units, shown)
    return f"{v:g}{(' ' + shown) if shown else ''}"


def quantity(doc, units, default=REQUIRED, lo=None, hi=None, shown=None, **kw):
    """A ``quantity`` :class:`Field`: a number in SI ``units`` or a ``"<number> <unit>"`` string
    (``shown``: the units of bounds in messages and docs)."""
    return Field("quantity", doc, default, units, lo, hi, shown_units=shown, **kw)


#: One degree in radians.
DEG = math.pi / 180.0


#: ``[case]``: the case's name, its study and a description.
CASE_SECTION = {
    "name": Field("str", "Case name; the default output folder is out/<name>/.", ""),
    "study": Field("str", "What the case computes.", REQUIRED),
    "description": Field("str", "Free text, copied into the summary.", ""),
}


#: ``[flight]``: the flight condition (studies with a freestream).
FLIGHT_SECTION = {
    "mach": quantity("Freestream Mach number.", "", REQUIRED, 1.0, 30.0, lo_open=True),
    "altitude": quantity("Geometric altitude.", "m", REQUIRED, -5000.0, 1.0e6, shown="km"),
    "alpha": quantity("Angle of attack (nose up).", "rad", 0.0, -30 * DEG, 30 * DEG, shown="deg"),
    "delta": quantity(
        "Control-surface deflection, trailing edge down (studies sem_aero and sem).",
        "rad",
        0.0,
        -30 * DEG,
        30 * DEG,
        shown="deg",
    ),
}


#: ``[atmosphere]``: space weather and position for NRLMSISE-00 above 86 km.
ATMOSPHERE_SECTION = {
    "f107": Field(
        "float", "Daily F10.7 solar flux (previous day), sfu.", 150.0, lo=0.0, hi=400.0
    ),
    "f107a": Field("float", "81-day mean F10.7, sfu.", 150.0, lo=0.0, hi=400.0),
    "ap": Field("float", "Daily geomagnetic Ap index.", 4.0, lo=0.0, hi=400.0),
    "date": Field(
        "datetime", "Epoch of the flight (UT) for NRLMSISE-00.", "2000-03-20T12:00:00"
    ),
    "latitude": quantity("Geodetic latitude.", "rad", 45 * DEG, -90 * DEG, 90 * DEG, shown="deg"),
    "longitude": quantity(
        "Longitude (east positive).", "rad", 0.0, -180 * DEG, 360 * DEG, shown="deg"
    ),
}


#: ``[driver]``: what runs the model (one analysis, a DOE or an optimiser).
DRIVER_SECTION = {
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
}


#: ``[output]``: where and what ``astpe run`` writes.
OUTPUT_SECTION = {
    "dir": Field("str", "Output folder; overrides out/<name>/ (the --out option wins).", ""),
    "plots": Field("bool", "Write DIR/plots/*.png.", True),
}

FLIGHT_SECTION["phi"] = quantity("Fuel equivalence ratio of the engine (study sem).", "", 0.4,
                                 0.0, 3.0, lo_open=True)

#: Tables of arrays and arrays of tables under [driver], validated by the case loader.
DRIVER_TABLES = {
    "factors": "table: variable = list of values (DOE levels, full factorial)",
    "design_vars": "array of tables {name, lower, upper}",
    "constraints": "array of tables {name, lower and/or upper, or equals}",
}
