"""Load a Cantera YAML mechanism into plain numpy arrays.

Cantera (https://cantera.org, ``ct.Solution``) is used here only to *parse* the mechanism: the
result, :class:`Mechanism`, is a frozen dataclass of numpy arrays and tuples (picklable), and
:mod:`astpe_mdao.chemistry.thermo` and :mod:`astpe_mdao.chemistry.kinetics` evaluate it with numpy
alone. Units are Cantera's: SI with kmol (kg/kmol, J/kmol, m^3/kmol/s, kmol/m^3).

Supported (anything else raises ``ValueError`` naming the species or reaction):

- phase: ``ideal-gas`` with ``bulk`` (gas) kinetics;
- thermo: NASA-7 polynomials in two temperature ranges (Cantera ``NasaPoly2``);
- reactions: elementary Arrhenius; three-body Arrhenius (efficiencies and default efficiency,
  including a specific collider such as ``H + O2 + O2``); falloff and chemically-activated with
  the Lindemann or Troe (3- or 4-parameter) form; explicit ``orders`` (fractional and, with
  ``nonreactant-orders``, non-reactant); reversible or irreversible.

Not supported: PLOG, Chebyshev, SRI and Tsang falloff, Blowers-Masel, sticking or interface
reactions, negative reaction orders, NASA-9/Shomate/constant-cp thermo, non-ideal phases.
"""

import re
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from astpe_mdao.constants import GAS_CONSTANT  # [J/(kmol K)], CODATA 2018, as cantera's

#: Standard pressure of the NASA-7 thermo data and of the equilibrium constants [Pa] (1 atm).
P_STANDARD = 101325.0

_PACKAGE_MECHANISMS = Path(__file__).resolve().parent / "mechanisms"

_SUPPORTED = (
    "supported: elementary Arrhenius, three-body Arrhenius, falloff or chemically-activated "
    "with Lindemann or Troe, explicit non-negative orders"
)


class MechanismError(ValueError):
    """A mechanism file cannot be found, read or parsed; ``str(err)`` is one line.

    Attributes
    ----------
    path : str
        The file (and phase) as resolved by :func:`load_mechanism`.
    reason : str
        The essential reason on one line (for a Cantera error: :func:`mechanism_error_reason`).
    """

    def __init__(self, path, reason):
        self.path, self.reason = str(path), reason
        super().__init__(f"cannot load mechanism {self.path}: {reason}")


#: A line of Cantera's error frame: a row of asterisks, or "<Type> thrown by <function>:".
_FRAME_LINE = re.compile(r"^(\*+|\w+ thrown by .*:)$")


def mechanism_error_reason(exc, max_len=300):
    """The essential reason of a mechanism loading error, on one line.

    A ``CanteraError`` message is a block framed by rows of asterisks: a "<Type> thrown by
    <function>:" header, the reason (possibly over several lines: the file name and the folders
    searched, or "Error on line N of FILE:" and the YAML parser's message), then advice or an
    excerpt of the file. Only the reason is kept, its lines joined.

    Parameters
    ----------
    exc : BaseException
        The error (a :class:`MechanismError` gives its ``reason``).
    max_len : int
        Longer reasons are cut and end in "...".

    Returns
    -------
    str
    """
    if isinstance(exc, MechanismError):
        return exc.reason
    lines = []
    for line in str(exc).splitlines():
        s = line.strip()
        if _FRAME_LINE.match(s) or (not s and not lines):
            continue
        # A blank line ends the reason (advice follows), and so does Cantera's excerpt of the
        # file ("|  Line |" rows, ">" marking the offending line) or a quoted YAML node.
        if not s or s.startswith(("|", ">", "'''")):
            break
        lines.append(s)
    text = " ".join(" ".join(lines).split()).rstrip(":") or f"{type(exc).__name__} (no message)"
    return text if len(text) <= max_len else text[: max_len - 3] + "..."


@dataclass(frozen=True, eq=False)
class Mechanism:
    """A gas-phase mechanism as numpy arrays (K species, R reactions, E elements).

    Attributes
    ----------
    source : str
        File the mechanism was read from, and ``phase`` name.
    species_names, element_names, equations : tuple of str
        Names of the species (K), elements (E) and reaction equations (R).
    molecular_weights : ndarray (K,)
        Molecular weights [kg/kmol].
    composition : ndarray (K, E)
        Number of atoms of each element in each species.
    nasa_low, nasa_high : ndarray (K, 7)
        NASA-7 coefficients a1..a7 of the low and high temperature ranges.
    t_mid, t_min, t_max : ndarray (K,)
        Mid (range switch), lowest and highest temperature of the thermo data [K].
    nu_reac, nu_prod : ndarray (R, K)
        Reactant and product stoichiometric coefficients (third bodies excluded).
    order_fwd, order_rev : ndarray (R, K)
        Concentration exponents of the forward and reverse rates of progress (``order_rev`` is
        zero for irreversible reactions).
    reversible : ndarray of bool (R,)
    kind : ndarray of int (R,)
        0 Arrhenius, 1 three-body, 2 falloff, 3 chemically-activated.
    A, b, Ea_R : ndarray (R,)
        Arrhenius parameters ``k = A T^b exp(-Ea_R / T)``; for falloff and chemically-activated
        reactions these are the high-pressure limit. ``Ea_R = Ea / R`` [K].
    A0, b0, Ea0_R : ndarray (R,)
        Low-pressure-limit Arrhenius parameters (zero except for falloff/chemically-activated).
    efficiencies : ndarray (R, K)
        Third-body efficiencies (default efficiency filled in); zero rows for kinds 0.
    troe : ndarray (R, 4)
        Troe A, T3, T1, T2 (T2 = 0 when absent), zero for non-Troe reactions.
    is_troe : ndarray of bool (R,)
    """

    source: str
    species_names: tuple
    element_names: tuple
    equations: tuple
    molecular_weights: np.ndarray
    composition: np.ndarray
    nasa_low: np.ndarray
    nasa_high: np.ndarray
    t_mid: np.ndarray
    t_min: np.ndarray
    t_max: np.ndarray
    nu_reac: np.ndarray
    nu_prod: np.ndarray
    order_fwd: np.ndarray
    order_rev: np.ndarray
    reversible: np.ndarray
    kind: np.ndarray
    A: np.ndarray
    b: np.ndarray
    Ea_R: np.ndarray
    A0: np.ndarray
    b0: np.ndarray
    Ea0_R: np.ndarray
    efficiencies: np.ndarray
    troe: np.ndarray
    is_troe: np.ndarray

    @property
    def n_species(self):
        """Number of species K."""
        return len(self.species_names)

    @property
    def n_reactions(self):
        """Number of reactions R."""
        return len(self.equations)

    def species_index(self, name):
        """Index of species ``name`` (ValueError naming the known species if absent)."""
        try:
            return self.species_names.index(name)
        except ValueError:
            raise ValueError(
                f"species {name!r} is not in mechanism {self.source}; "
                f"species are {', '.join(self.species_names)}"
            ) from None

    def __post_init__(self):
        for f in self.__dataclass_fields__:
            v = getattr(self, f)
            if isinstance(v, np.ndarray):
                v.setflags(write=False)


def _resolve(name_or_path):
    """Path or Cantera data-file name: an existing path, else the package's ``mechanisms/``
    folder (with or without ``.yaml``), else the name as given (Cantera searches its data path)."""
    p = Path(name_or_path)
    if p.exists():
        return str(p.resolve())
    for cand in (_PACKAGE_MECHANISMS / p.name, _PACKAGE_MECHANISMS / (p.name + ".yaml")):
        if p.parent == Path(".") and cand.exists():
            return str(cand)
    return str(name_or_path)


def load_mechanism(name_or_path, phase=None):
    """Parse a Cantera YAML mechanism into a :class:`Mechanism` (cached per file and phase).

    Parameters
    ----------
    name_or_path : str or path
        A file path, a file shipped in ``astpe_mdao/chemistry/mechanisms/``, or a file on
        Cantera's data path (``"h2o2.yaml"``, ``"gri30.yaml"``).
    phase : str, optional
        Phase name inside the file (Cantera's default: the first phase).

    Raises
    ------
    MechanismError
        The file cannot be found, read or parsed (a ``ValueError``; one line: file and reason).
    ValueError
        The file uses a thermo model, reaction type or feature that the
        numpy evaluation does not implement (the message names the species or reaction).
    """
    return _load(_resolve(name_or_path), phase)


@lru_cache(maxsize=32)
def _load(path, phase):
    import cantera as ct  # parsing only; evaluation never needs Cantera

    src = f"{path}" + (f" (phase {phase})" if phase else "")
    if Path(path).is_dir():
        raise MechanismError(src, "a folder, not a mechanism file")
    try:
        gas = ct.Solution(path, phase or "", transport_model=None)
    except (RuntimeError, OSError) as err:  # CanteraError is a RuntimeError, as are the errors
        raise MechanismError(src, mechanism_error_reason(err)) from None  # of its file reader
    return mechanism_from_solution(gas, source=src)


def _species_thermo(sp, src):
    th = sp.thermo
    if type(th).__name__ != "NasaPoly2":
        raise ValueError(
            f"species {sp.name!r} of {src} uses thermo model {type(th).__name__}; only NASA-7 "
            "polynomials (two temperature ranges, Cantera NasaPoly2) are supported"
        )
    c = np.asarray(th.coeffs, dtype=float)
    # Cantera's NasaPoly2.coeffs: [T_mid, a1..a7 (high range), a1..a7 (low range)]
    return c[0], c[8:15], c[1:8], th.min_temp, th.max_temp


def _arrhenius(rate):
    """(A, b, Ea) of a Cantera ArrheniusRate, SI-kmol units, Ea in J/kmol."""
    return rate.pre_exponential_factor, rate.temperature_exponent, rate.activation_energy


def mechanism_from_solution(gas, source="<Solution>"):
    """Build a :class:`Mechanism` from a ``cantera.Solution`` (see :func:`load_mechanism`)."""
    src = source
    if gas.thermo_model != "ideal-gas":
        raise ValueError(
            f"{src}: phase thermo model {gas.thermo_model!r} is not supported (ideal-gas only)"
        )
    names = tuple(gas.species_names)
    K, R = len(names), gas.n_reactions
    idx = {n: i for i, n in enumerate(names)}
    t_mid, t_min, t_max = np.empty(K), np.empty(K), np.empty(K)
    low, high = np.empty((K, 7)), np.empty((K, 7))
    for k in range(K):
        t_mid[k], low[k], high[k], t_min[k], t_max[k] = _species_thermo(gas.species(k), src)
    if gas.kinetics_model not in ("bulk", "gas"):
        raise ValueError(
            f"{src}: kinetics model {gas.kinetics_model!r} is not supported (gas-phase bulk only)"
        )
    comp = np.array(
        [[gas.n_atoms(k, m) for m in range(gas.n_elements)] for k in range(K)], dtype=float
    ).reshape(K, gas.n_elements)

    nu_r, nu_p = np.zeros((R, K)), np.zeros((R, K))
    o_f, o_r = np.zeros((R, K)), np.zeros((R, K))
    rev = np.zeros(R, dtype=bool)
    kind = np.zeros(R, dtype=int)
    A, b, Ea = np.zeros(R), np.zeros(R), np.zeros(R)
    A0, b0, Ea0 = np.zeros(R), np.zeros(R), np.zeros(R)
    eff = np.zeros((R, K))
    troe = np.zeros((R, 4))
    is_troe = np.zeros(R, dtype=bool)
    eqs = []
    for i, rxn in enumerate(gas.reactions()):
        eq = rxn.equation
        eqs.append(eq)
        where = f"reaction {i} '{eq}' of {src}"
        rtype = rxn.reaction_type
        rate_cls = type(rxn.rate).__name__
        if rtype == "Arrhenius" and rate_cls == "ArrheniusRate":
            kind[i] = 0
        elif rtype == "three-body-Arrhenius" and rate_cls == "ArrheniusRate":
            kind[i] = 1
        elif rate_cls in ("LindemannRate", "TroeRate") and rtype.startswith(
            ("falloff-", "chemically-activated-")
        ):
            kind[i] = 3 if rxn.rate.chemically_activated else 2
        else:
            raise ValueError(
                f"{where}: reaction type {rtype!r} ({rate_cls}) is not supported; {_SUPPORTED}"
            )
        for sp, v in rxn.reactants.items():
            nu_r[i, idx[sp]] = v
        for sp, v in rxn.products.items():
            nu_p[i, idx[sp]] = v
        o_f[i] = nu_r[i]
        for sp, v in rxn.orders.items():
            if sp not in idx:
                raise ValueError(f"{where}: order given for unknown species {sp!r}")
            o_f[i, idx[sp]] = v
        if np.any(o_f[i] < 0.0):
            raise ValueError(f"{where}: negative reaction orders are not supported; {_SUPPORTED}")
        rev[i] = rxn.reversible
        if rev[i]:
            if rxn.orders and not np.array_equal(o_f[i], nu_r[i]):
                raise ValueError(
                    f"{where}: explicit orders on a reversible reaction are not supported "
                    "(thermodynamically inconsistent; make it irreversible)"
                )
            o_r[i] = nu_p[i]
            if np.any(nu_p[i] < 0.0):
                raise ValueError(f"{where}: negative product stoichiometry is not supported")
        if kind[i] in (0, 1):
            A[i], b[i], Ea[i] = _arrhenius(rxn.rate)
        else:
            A0[i], b0[i], Ea0[i] = _arrhenius(rxn.rate.low_rate)
            A[i], b[i], Ea[i] = _arrhenius(rxn.rate.high_rate)
            if rate_cls == "TroeRate":
                c = np.asarray(rxn.rate.falloff_coeffs, dtype=float)
                if c.size not in (3, 4):
                    raise ValueError(f"{where}: Troe needs 3 or 4 coefficients, got {c.size}")
                troe[i, : c.size] = c
                is_troe[i] = True
        if kind[i] != 0:
            tb = rxn.third_body
            if tb is None:
                raise ValueError(f"{where}: third-body data missing")
            if kind[i] == 1 and not tb.mass_action:
                raise ValueError(f"{where}: three-body without mass action is not supported")
            eff[i] = tb.default_efficiency
            for sp, e in tb.efficiencies.items():
                if sp in idx:  # Cantera ignores efficiencies of species not in the phase
                    eff[i, idx[sp]] = e
    mech = Mechanism(
        source=src,
        species_names=names,
        element_names=tuple(gas.element_names),
        equations=tuple(eqs),
        molecular_weights=np.array(gas.molecular_weights, dtype=float),
        composition=comp,
        nasa_low=low,
        nasa_high=high,
        t_mid=t_mid,
        t_min=t_min,
        t_max=t_max,
        nu_reac=nu_r,
        nu_prod=nu_p,
        order_fwd=o_f,
        order_rev=o_r,
        reversible=rev,
        kind=kind,
        A=A,
        b=b,
        Ea_R=Ea / GAS_CONSTANT,
        A0=A0,
        b0=b0,
        Ea0_R=Ea0 / GAS_CONSTANT,
        efficiencies=eff,
        troe=troe,
        is_troe=is_troe,
    )
    return mech
