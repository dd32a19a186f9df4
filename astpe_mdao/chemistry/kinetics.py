"""Gas-phase kinetics of a :class:`~astpe_mdao.chemistry.mechanism.Mechanism` in numpy.

Vectorised over states and complex-step safe in every input (DESIGN.md section 4). Units are
Cantera's: concentrations ``C`` [kmol/m^3], rates [kmol/(m^3 s)], ``T`` [K]. Inputs: ``T`` scalar
or shape ``(S,)``, ``C`` shape ``(K,)`` or ``(S, K)``; a scalar ``T`` with a 1-D ``C`` gives
single-state results without the leading axis.

Formulas (those of Cantera 3, https://cantera.org/stable/reference/kinetics/rate-constants.html,
which the tests check to 1e-10):

- Arrhenius: ``k = A T^b exp(-Ea / (R T))``.
- Three-body: the rate of progress is multiplied by ``[M] = sum_k eps_k C_k`` (efficiencies with
  the default efficiency filled in; a specific collider has efficiency 1 and default 0).
- Falloff: ``Pr = k0 [M] / kinf``, ``k = kinf Pr/(1 + Pr) F``; chemically activated:
  ``k = k0 F/(1 + Pr)``. Lindemann ``F = 1``. Troe (Gilbert, Luther and Troe, Ber. Bunsenges.
  Phys. Chem. 87, 1983; Cantera's form): ``Fcent = (1-A) exp(-T/T3) + A exp(-T/T1)
  + exp(-T2/T)`` (a term is dropped when its T3, T1 or T2 is zero), ``log10 F = log10 Fcent /
  (1 + f1^2)``, ``f1 = (log10 Pr + c)/(n - 0.14 (log10 Pr + c))``, ``c = -0.4 - 0.67 log10
  Fcent``, ``n = 0.75 - 1.27 log10 Fcent``; ``log10 Pr`` is floored at -300 (Cantera's
  ``SmallNumber = 1e-300``), decided on the real part (Cantera also floors ``Fcent`` at 1e-300
  and adds 1e-300 to ``kinf`` in ``Pr``; both are immaterial for physical data and omitted).
- Equilibrium constant in concentration units: ``Kc = exp(-sum nu_k g0_k/RT) (p0/(R T))^sum nu``
  with ``p0 = 101325 Pa``; reverse rate constant ``kr = kf / Kc`` for reversible reactions.
- Rates of progress ``q = k prod_k C_k^order_k``; net production ``omega_k = sum_r nu_rk (qf_r -
  qr_r)``; mass source ``dY_k/dt = omega_k W_k / rho``.

Fractional orders (regularisation)
    ``C^a`` with non-integer ``a`` has an unbounded derivative at ``C = 0`` and is undefined (or
    complex) below it. An order ``a`` is split as ``n + f`` (``n = floor(a)``, ``0 < f < 1``); the
    integer part is a plain power and the fractional part uses :func:`regularized_power`:
    ``C^f`` for ``Re C >= c_min`` and, below, the cubic ``c_min^f p(C/c_min)`` with ``p(0) = 0``
    and ``p, p', p''`` matching ``x^f`` at ``x = 1`` (so the extension is C^2 at ``c_min``,
    analytic elsewhere, strictly increasing for every real ``C``, zero at ``C = 0`` and negative
    below, with slope ``c_min^(f-1) p'(0)`` at zero). ``c_min`` defaults to :data:`C_MIN` =
    1e-20 kmol/m^3 (about 6e6 molecules per m^3, chemically nothing). Cantera instead returns 0
    for ``C <= 0`` and ``C^f`` above; the two agree for ``C >= c_min``. Integer orders (all of
    ``h2o2.yaml`` and ``gri30.yaml``) use plain products and are not regularised.

Jacobian
    :func:`jacobian` gives ``d omega/dT`` at constant concentrations and ``d omega_k/d C_j`` at
    constant ``T``, analytically, including the temperature dependence of Arrhenius rates, falloff
    (``k0``, ``kinf``, ``Fcent``) and ``Kc`` (van 't Hoff: ``d ln Kc/dT = (sum nu h/RT - sum
    nu)/T``), and the concentration dependence through orders, ``[M]`` and ``Pr``.
    :func:`mass_source_jacobian` converts it to mass fractions. The falloff derivatives use
    ``ln k = ln kinf + ln Pr - ln(1 + Pr) + ln10 log10 F(L, log10 Fcent)`` with the partials of
    Troe's ``log10 F`` with respect to ``L = log10 Pr`` and ``log10 Fcent`` written out in
    :func:`_falloff`; ``dk/d[M]`` is formed without dividing by ``[M]``, so it is finite at
    ``[M] = 0`` (except for chemically-activated Troe, whose ``d F/d Pr`` is genuinely singular
    there). The tests check every entry against complex step to 1e-8 of the row maximum.

Implementation
    No Python loop over reactions or species: forward and reverse "half reactions" are stacked;
    ``ln|k|`` of all of them (reverse: ``ln kf - ln Kc``) and of the falloff low limits is one
    product of the basis ``[1, T, T^2, T^3, T^4, 1/T, ln T]`` with a matrix precomputed for each
    interval between the species' NASA-7 mid temperatures (``d ln k/dT`` likewise); concentration
    products are gathered through index arrays, ``omega = q @ N`` is one matrix product, and the
    Jacobian is assembled from precomputed sparse triplets with ``np.add.reduceat`` (the plan is
    built once per mechanism and cached on it). A single state (scalar ``T``, 1-D ``C``) runs on
    1-D arrays. Negative pre-exponential factors are carried as a sign.
"""

from dataclasses import dataclass

import numpy as np

from astpe_mdao.chemistry.mechanism import GAS_CONSTANT, P_STANDARD
from astpe_mdao.chemistry.thermo import _evaluate as _thermo_eval
from astpe_mdao.chemistry.thermo import concentrations as _concentrations
from astpe_mdao.chemistry.thermo import density as _density
from astpe_mdao.chemistry.thermo import mean_molecular_weight

#: Default concentration below which fractional orders are regularised [kmol/m^3].
C_MIN = 1e-20

_SMALL = 1e-300  # Cantera's SmallNumber: floor of Pr in log10(Pr)
_LN10 = np.log(10.0)


def _cubic_coeffs(f):
    """Coefficients of ``p(x) = c1 x + c2 x^2 + c3 x^3`` matching ``x^f`` to second order at 1."""
    c3 = (f - 1.0) * (f - 2.0) / 2.0
    c2 = (f - 1.0) * (3.0 - f)
    return 1.0 - c2 - c3, c2, c3


def regularized_power(C, f, c_min=C_MIN, derivative=False):
    """``C^f`` for ``0 < f < 1``, extended below ``c_min`` by a C^2 cubic through zero.

    See the module docstring. Complex-step safe (branch decided on ``Re C``).

    Returns
    -------
    value, or (value, d value / dC) when ``derivative`` is true.
    """
    C = np.asarray(C)
    f = np.asarray(f, dtype=float)
    big = np.real(C) >= c_min
    Cs = np.where(big, C, c_min)
    pw = Cs**f
    x = C / c_min
    c1, c2, c3 = _cubic_coeffs(f)
    scale = c_min**f
    val = np.where(big, pw, scale * (x * (c1 + x * (c2 + x * c3))))
    if not derivative:
        return val
    d = np.where(big, f * pw / Cs, (scale / c_min) * (c1 + x * (2.0 * c2 + x * (3.0 * c3))))
    return val, d


@dataclass(frozen=True, eq=False)
class _Plan:
    """Index arrays for the vectorised evaluation (built once per mechanism).

    The forward rates of all R reactions and the reverse rates of the Rr reversible ones are
    stacked as R + Rr "half reactions" with net stoichiometry ``N2`` (reverse rows negated), so
    that ``omega = q2 @ N2``. Each half reaction's concentration product is the product of J
    factors ``C[idx[j][r]]`` (index K is a padding factor of one; a fractional factor is replaced
    by :func:`regularized_power`). ``[M]`` columns: Nf falloff reactions first, then the three-
    body reactions. The Jacobian is assembled from sparse triplets (source, weight, target).
    """

    K: int
    R: int
    rev: np.ndarray  # reversible reaction indices (Rr,)
    N2: np.ndarray  # (R + Rr, K)
    idx: tuple  # J arrays (R + Rr,) of species indices
    frac: tuple  # J tuples (rows, species, exponent) of fractional factors in slot j
    tms: np.ndarray  # distinct NASA-7 mid temperatures, ascending
    Mlog: np.ndarray  # (len(tms) + 1, 7, R + Rr + Nf): basis -> ln|k| (half rows, falloff k0)
    sgn: np.ndarray  # (R + Rr + Nf,) sign of the pre-exponential factor
    effT: np.ndarray  # (K, Ne) efficiencies, transposed (Ne = Nf + Ntb)
    fo: np.ndarray  # falloff reactions (Nf,)
    fo_ca: np.ndarray  # chemically activated mask (Nf,)
    tb_rows: np.ndarray  # half rows multiplied by [M]
    m_map: np.ndarray  # (R + Rr,) [M] column of each half row (Ne: none, a factor of one)
    fo_rows: np.ndarray  # half rows of falloff reactions
    fo_src: np.ndarray  # falloff position of each falloff half row
    eff_rows: np.ndarray  # half rows depending on [M]: three-body, then falloff (fwd, rev)
    eff_dense: np.ndarray  # (n, K*K): N2[r, k] * eff[r, j], the [M] part of d omega/dC
    tr_a: np.ndarray  # Troe: Fcent = sum(tr_c * exp(T tr_a + tr_bb / T)) over 3 blocks of Nf
    tr_bb: np.ndarray
    tr_c: np.ndarray
    jt: tuple  # concentration-product triplets: (src into (J, R+Rr), weight, starts, target K*K)


def _triplets(src, w, tgt):
    order = np.argsort(tgt, kind="stable")
    src, w, tgt = src[order], w[order], tgt[order]
    u, starts = np.unique(tgt, return_index=True)
    return src, w, starts, u


def _nasa_hg(mech):
    """(7, 4K) matrix mapping [1, T, T^2, T^3, T^4, 1/T, ln T] to h/RT and g/RT (low, high)."""
    out = []
    for a in (mech.nasa_low, mech.nasa_high):
        H = np.zeros((7, a.shape[0]))
        H[0:5] = (a[:, 0:5] / np.arange(1.0, 6.0)).T
        H[5] = a[:, 5]
        Sm = np.zeros_like(H)
        Sm[0] = a[:, 6]
        Sm[1:5] = (a[:, 1:5] / np.arange(1.0, 5.0)).T
        Sm[6] = a[:, 0]
        out.append((H, H - Sm))
    return np.ascontiguousarray(np.hstack([out[0][0], out[1][0], out[0][1], out[1][1]]))


def _build_plan(mech):
    K, R = mech.n_species, mech.n_reactions
    rev = np.flatnonzero(mech.reversible)
    nu = mech.nu_prod - mech.nu_reac
    N2 = np.vstack([nu, -nu[rev]])
    R2 = N2.shape[0]
    orders = np.vstack([mech.order_fwd, mech.order_rev[rev]])
    rows, frac = [], []
    for r in range(R2):
        ent = []
        for k in np.flatnonzero(orders[r]):
            o = orders[r, k]
            n = np.floor(o + 1e-12)
            ent += [k] * int(n)
            if o - n > 1e-12:
                frac.append((r, len(ent), k, o - n))
                ent.append(k)
        rows.append(ent)
    J = max([len(e) for e in rows] + [1])
    idx = np.full((R2, J), K, dtype=int)
    for r, e in enumerate(rows):
        idx[r, : len(e)] = e
    frac = np.array(frac, dtype=float).reshape(-1, 4)
    frac_slots = []
    for j in range(J):
        f = frac[frac[:, 1] == j]
        frac_slots.append((f[:, 0].astype(int), f[:, 2].astype(int), f[:, 3]))
    # triplets of d omega_k / d C_j from the concentration products
    src, w, tgt = [], [], []
    for j in range(J):
        for r in np.flatnonzero(idx[:, j] < K):
            for k in np.flatnonzero(N2[r]):
                src.append(j * R2 + r)
                w.append(N2[r, k])
                tgt.append(k * K + idx[r, j])
    jt = _triplets(np.array(src, dtype=int), np.array(w, dtype=float), np.array(tgt, dtype=int))
    fo = np.flatnonzero(mech.kind >= 2)
    tb = np.flatnonzero(mech.kind == 1)
    Nf = fo.size
    col = -np.ones(R, dtype=int)
    col[fo] = np.arange(Nf)
    col[tb] = Nf + np.arange(tb.size)
    eff = mech.efficiencies[np.concatenate([fo, tb])]
    Ne = eff.shape[0]
    half = np.concatenate([np.arange(R), rev])
    tb_rows = np.flatnonzero(mech.kind[half] == 1)
    fo_rows = np.flatnonzero(mech.kind[half] >= 2)
    eff_rows = np.concatenate([tb_rows, fo_rows])  # fo_rows: the Nf forward rows, then reverse
    eff_dense = (N2[eff_rows][:, :, None] * eff[col[half[eff_rows]]][:, None, :]).reshape(
        eff_rows.size, K * K
    )
    m_map = np.full(R2, Ne, dtype=int)
    m_map[tb_rows] = col[half[tb_rows]]
    # ln|k| of every half row and of the falloff low limits, linear in the basis
    # [1, T, T^2, T^3, T^4, 1/T, ln T] within each interval between distinct NASA mid
    # temperatures: ln k = ln|A| + b ln T - Ea_R / T, and for a reverse row
    # ln kr = ln kf + sum nu g0/RT + sum(nu) ln(R T / p0)
    A_all = np.concatenate([mech.A, mech.A[rev], mech.A0[fo]])
    b_all = np.concatenate([mech.b, mech.b[rev], mech.b0[fo]])
    E_all = np.concatenate([mech.Ea_R, mech.Ea_R[rev], mech.Ea0_R[fo]])
    nz = A_all != 0.0
    base = np.zeros((7, A_all.size))
    base[0] = np.log(np.where(nz, np.abs(A_all), 1.0))
    base[5] = -E_all
    base[6] = b_all
    H = _nasa_hg(mech)
    g_lo, g_hi = H[:, 2 * K : 3 * K], H[:, 3 * K :]
    tms = np.unique(mech.t_mid)
    nu_r = nu[rev]
    dn = nu_r.sum(axis=1)
    Ms = []
    for i in range(tms.size + 1):
        low = mech.t_mid >= tms[i] if i < tms.size else np.zeros(K, dtype=bool)
        Gi = np.where(low, g_lo, g_hi)
        M = base.copy()
        M[:, R : R + rev.size] += Gi @ nu_r.T
        M[0, R : R + rev.size] += dn * np.log(GAS_CONSTANT / P_STANDARD)
        M[6, R : R + rev.size] += dn
        Ms.append(M)
    fo_pos = -np.ones(R, dtype=int)
    fo_pos[fo] = np.arange(Nf)
    A_t, T3, T1, T2 = (mech.troe[fo, i] for i in range(4))
    troe = mech.is_troe[fo]
    r3 = np.where(T3 != 0.0, 1.0 / np.where(T3 != 0.0, T3, 1.0), 0.0)
    r1 = np.where(T1 != 0.0, 1.0 / np.where(T1 != 0.0, T1, 1.0), 0.0)
    return _Plan(
        K=K,
        R=R,
        rev=rev,
        N2=N2,
        idx=tuple(np.ascontiguousarray(idx[:, j]) for j in range(J)),
        frac=tuple(frac_slots),
        tms=tms,
        Mlog=np.ascontiguousarray(np.array(Ms)),
        sgn=np.where(nz, np.sign(A_all), 0.0),
        effT=np.ascontiguousarray(eff.T),
        fo=fo,
        fo_ca=mech.kind[fo] == 3,
        tb_rows=tb_rows,
        m_map=m_map,
        fo_rows=fo_rows,
        fo_src=fo_pos[half[fo_rows]],
        eff_rows=eff_rows,
        eff_dense=np.ascontiguousarray(eff_dense),
        tr_a=np.concatenate([-r3, -r1, np.zeros(Nf)]),
        tr_bb=np.concatenate([np.zeros(2 * Nf), -np.where(troe, T2, 0.0)]),
        tr_c=np.concatenate(
            [
                np.where(troe & (T3 != 0.0), 1.0 - A_t, 0.0),
                np.where(troe & (T1 != 0.0), A_t, 0.0),
                np.where(troe, (T2 != 0.0).astype(float), 1.0),  # Lindemann: Fcent = 1
            ]
        ),
        jt=jt,
    )


def _plan(mech):
    p = mech.__dict__.get("_kinetics_plan")
    if p is None:
        p = _build_plan(mech)
        object.__setattr__(mech, "_kinetics_plan", p)
    return p


def _states(mech, T, C):
    T = np.asarray(T)
    C = np.asarray(C)
    K = mech.n_species
    if C.shape[-1:] != (K,):
        raise ValueError(
            f"concentrations have shape {C.shape}; mechanism {mech.source} has {K} species"
        )
    if T.ndim == 0 and C.ndim == 1:  # a single state: 1-D arrays throughout (fast path)
        return T, C
    if T.ndim > 1 or C.ndim > 2:
        raise ValueError("T must be scalar or (S,), C must be (K,) or (S, K)")
    T1 = np.atleast_1d(T)
    C2 = np.atleast_2d(C)
    S = max(T1.shape[0], C2.shape[0])
    if T1.shape[0] not in (1, S) or C2.shape[0] not in (1, S):
        raise ValueError(f"T has {T1.shape[0]} states and C has {C2.shape[0]}")
    return np.broadcast_to(T1, (S,)), np.broadcast_to(C2, (S, K))


def _falloff(p, Tc, invT, kinf, k0, CM, dlninf, dln0, jac):
    """Falloff factor ``phi = k / kinf`` (S, Nf) and, if ``jac``, ``d ln phi/dT`` (at constant
    ``[M]``) and ``d phi/d[M]``.

    ``phi = Pr/(1 + Pr) F`` (falloff) or ``(k0/kinf) F/(1 + Pr)`` (chemically activated); for
    both ``d ln phi/dT = (d ln Pr/dT) (1/(1 + Pr) + dlog10F/dL) + ln10 (dlog10F/dlFc)
    (dlFc/dT)`` with ``L = log10 Pr``, ``lFc = log10 Fcent``.
    """
    Pr = k0 * CM / kinf
    ok = np.real(Pr) > _SMALL
    L = np.log10(np.where(ok, Pr, _SMALL))
    ex = p.tr_c * np.exp(Tc * p.tr_a + p.tr_bb * invT)
    Nf = p.fo.size
    Fc = ex[..., :Nf] + ex[..., Nf : 2 * Nf] + ex[..., 2 * Nf :]
    lF = np.log10(Fc)
    nn = 0.75 - 1.27 * lF
    u = L - 0.4 - 0.67 * lF
    den = nn - 0.14 * u
    f1 = u / den
    q = 1.0 / (1.0 + f1 * f1)
    F = np.exp(_LN10 * lF * q)
    opr = 1.0 / (1.0 + Pr)
    ca = p.fo_ca if p.fo_ca.any() else None  # chemically activated (None: no such reaction)
    r0F = (k0 / kinf) * F * opr
    phi = Pr * opr * F if ca is None else np.where(ca, r0F, Pr * opr * F)
    if not jac:
        return phi, None, None
    # partial derivatives of log10 F with respect to L = log10 Pr and lF = log10 Fcent
    g = -2.0 * lF * f1 * q * q / (den * den)
    gL = np.where(ok, g * nn, 0.0)
    glF = q + g * (1.27 * u - 0.67 * nn)
    dex = ex * (p.tr_a - p.tr_bb * invT * invT)
    dlF = (dex[..., :Nf] + dex[..., Nf : 2 * Nf] + dex[..., 2 * Nf :]) / (Fc * _LN10)
    dlnphi = (dln0 - dlninf) * (opr + gL) + _LN10 * glF * dlF
    # d phi / d[M], written without dividing by [M] for falloff (finite at [M] = 0); the
    # chemically-activated form has a genuine (log Pr)' singularity at [M] = 0
    dphi_dM = r0F * (opr + gL)
    if ca is not None:
        CMs = np.where(np.real(CM) != 0.0, CM, 1.0)
        dphi_dM = np.where(ca, r0F * (gL / CMs - (k0 / kinf) * opr), dphi_dM)
    return phi, dlnphi, dphi_dM


def _evaluate(mech, T, C, c_min, jac):
    """Rates of the half reactions and (``jac``) their derivatives, for T (S,), C (S, K)."""
    p = _plan(mech)
    R, K = p.R, p.K
    lead = C.shape[:-1]  # () for a single state, (S,) otherwise
    R2 = p.N2.shape[0]
    # all rate constants (forward, reverse = forward / Kc, falloff low limits) from one product
    # of the basis [1, T, T^2, T^3, T^4, 1/T, ln T] with the matrix of the NASA-7 interval
    Tc = T[..., None]
    lnT = np.log(Tc)
    invT = 1.0 / Tc
    T2 = Tc * Tc
    B = np.concatenate((np.ones_like(Tc), Tc, T2, T2 * Tc, T2 * T2, invT, lnT), axis=-1)
    it = np.searchsorted(p.tms, np.real(T))
    if not lead:
        M = p.Mlog[it]
    elif it.min() == it.max():
        M = p.Mlog[it[0]]
    else:
        M = None  # states in different NASA-7 intervals: evaluate all intervals, pick per state
        sel = (it, np.arange(it.size))
    k_all = p.sgn * np.exp(B @ M if M is not None else np.matmul(B, p.Mlog)[sel])
    if not np.iscomplexobj(k_all) and np.iscomplexobj(C):
        k_all = k_all.astype(complex)
    k2 = k_all[..., :R2]
    if jac:
        dB = np.concatenate(
            (np.zeros_like(Tc), np.ones_like(Tc), 2.0 * Tc, 3.0 * T2, 4.0 * T2 * Tc,
             -invT * invT, invT), axis=-1
        )
        dlnk = dB @ M if M is not None else np.matmul(dB, p.Mlog)[sel]
        dlnk2 = dlnk[..., :R2]
    CM = C @ p.effT if p.effT.shape[1] else None
    if p.fo.size:
        dl = (dlnk[..., p.fo], dlnk[..., R2:]) if jac else (None, None)
        phi, dlnphi, dphi_dM = _falloff(p, Tc, invT, k2[..., p.fo], k_all[..., R2:],
                                        CM[..., : p.fo.size], *dl, jac)
        kb_fo = k2[..., p.fo_rows]  # Arrhenius (high-pressure) part of the falloff half rows
        k2[..., p.fo_rows] = kb_fo * phi[..., p.fo_src]
        if jac:
            dlnk2[..., p.fo_rows] += dlnphi[..., p.fo_src]
    kf = k2[..., :R]
    kr = k2[..., R:]
    # concentration products, factor by factor (padding column of ones)
    Cx = np.concatenate((C, np.ones(lead + (1,))), axis=-1)
    V = []
    dV = []
    for j, ix in enumerate(p.idx):
        v = Cx[..., ix]
        rows, sp, ex = p.frac[j]
        d = None
        if rows.size:
            fv, fd = regularized_power(C[..., sp], ex, c_min, derivative=True)
            v[..., rows] = fv
            if jac:
                d = np.ones_like(v)
                d[..., rows] = fd
        V.append(v)
        dV.append(d)
    P = V[0]
    for v in V[1:]:
        P = P * v
    if p.tb_rows.size:
        Mf = np.concatenate((CM, np.ones(lead + (1,))), axis=-1)[..., p.m_map]
        kM = k2 * Mf
    else:
        kM = k2
    q2 = kM * P
    out = {"kf": kf, "kr": kr, "q2": q2}
    if not jac:
        return out
    dk2_dT = k2 * dlnk2
    if p.tb_rows.size:
        dk2_dT = dk2_dT * Mf
    out["domega_dT"] = (dk2_dT * P) @ p.N2
    # d q2 / d (factor j) = kM * (product of the other factors) * (d factor j / d C)
    J = len(V)
    pre = [None] * J
    acc = None
    for j in range(J):
        pre[j] = acc
        acc = V[j] if acc is None else acc * V[j]
    A = []
    suf = None
    for j in range(J - 1, -1, -1):
        a = kM if dV[j] is None else kM * dV[j]
        if pre[j] is not None:
            a = a * pre[j]
        if suf is not None:
            a = a * suf
        suf = V[j] if suf is None else suf * V[j]
        A.append(a)
    src, w, starts, tgt = p.jt
    if lead:  # states last, so that gathers and segment sums run over contiguous rows
        At = np.concatenate([a.T for a in A[::-1]], axis=0)
        dCt = np.zeros((K * K,) + lead, dtype=At.dtype)
        dCt[tgt] = np.add.reduceat(At[src] * w[:, None], starts, axis=0)
        dC = np.ascontiguousarray(dCt.T).reshape(lead + (K, K))
    else:
        A = np.concatenate(A[::-1])
        dC = np.zeros(K * K, dtype=A.dtype)
        dC[tgt] = np.add.reduceat(A[src] * w, starts)
        dC = dC.reshape(K, K)
    if p.eff_rows.size:
        # d q / d[M] of the [M]-dependent half rows, times the efficiencies
        parts = [k2[..., p.tb_rows]]
        if p.fo.size:
            parts.append(kb_fo * dphi_dM[..., p.fo_src])
        coef = np.concatenate(parts, axis=-1) * P[..., p.eff_rows]
        dC = dC + (coef @ p.eff_dense).reshape(lead + (K, K))
    out["domega_dC"] = dC
    return out


def forward_rate_constants(mech, T, C, c_min=C_MIN):
    """Forward rate constants ``kf`` (S, R), Cantera's convention: falloff included, the ``[M]``
    factor of three-body reactions excluded."""
    T, C = _states(mech, T, C)
    return _evaluate(mech, T, C, c_min, False)["kf"]


def equilibrium_constants(mech, T):
    """Equilibrium constants in concentration units ``Kc`` (S, R), (kmol/m^3)^sum(nu)."""
    T1 = np.atleast_1d(np.asarray(T))
    nu = mech.nu_prod - mech.nu_reac
    hRT, sR = _thermo_eval(mech, T1, (1, 2))
    dG = (hRT - sR) @ nu.T
    lnc = np.log(P_STANDARD / (GAS_CONSTANT * T1))[..., None]
    Kc = np.exp(-dG + nu.sum(axis=-1) * lnc)
    return Kc[0] if np.ndim(T) == 0 else Kc


def reverse_rate_constants(mech, T, C, c_min=C_MIN):
    """Reverse rate constants ``kr = kf / Kc`` (S, R); zero for irreversible reactions."""
    T, C = _states(mech, T, C)
    o = _evaluate(mech, T, C, c_min, False)
    kr = np.zeros_like(o["kf"])
    kr[..., _plan(mech).rev] = o["kr"]
    return kr


def rates_of_progress(mech, T, C, c_min=C_MIN):
    """Forward and reverse rates of progress ``(qf, qr)``, each (S, R) [kmol/(m^3 s)]."""
    T, C = _states(mech, T, C)
    p = _plan(mech)
    q2 = _evaluate(mech, T, C, c_min, False)["q2"]
    qf = q2[..., : p.R]
    qr = np.zeros_like(qf)
    qr[..., p.rev] = q2[..., p.R :]
    return qf, qr


def net_production_rates(mech, T, C, c_min=C_MIN):
    """Net molar production rates ``omega_k`` (S, K) [kmol/(m^3 s)]."""
    T, C = _states(mech, T, C)
    q2 = _evaluate(mech, T, C, c_min, False)["q2"]
    return q2 @ _plan(mech).N2


def jacobian(mech, T, C, c_min=C_MIN):
    """Analytic Jacobian of the net production rates.

    Returns
    -------
    omega : ndarray (S, K)
        Net production rates [kmol/(m^3 s)].
    domega_dT : ndarray (S, K)
        ``d omega_k / dT`` at constant concentrations [kmol/(m^3 s K)].
    domega_dC : ndarray (S, K, K)
        ``d omega_k / d C_j`` at constant ``T`` (entry ``[s, k, j]``) [1/s].
    """
    T, C = _states(mech, T, C)
    o = _evaluate(mech, T, C, c_min, True)
    om = o["q2"] @ _plan(mech).N2
    dT, dC = o["domega_dT"], o["domega_dC"]
    return om, dT, dC


def concentrations_TPY(mech, T, p, Y):
    """Concentrations [kmol/m^3] from temperature, pressure and mass fractions (ideal gas)."""
    return _concentrations(mech, _density(mech, T, p, Y), Y)


def mass_source(mech, T, rho, Y, c_min=C_MIN):
    """Chemical source of the mass fractions ``dY_k/dt = omega_k W_k / rho`` [1/s]."""
    rho = np.asarray(rho)
    C = _concentrations(mech, rho, Y)
    om = net_production_rates(mech, T, C, c_min)
    return om * mech.molecular_weights / rho[..., None]


def mass_source_jacobian(mech, T, rho, Y, constant="density", c_min=C_MIN):
    """Jacobian of ``Ydot = dY/dt`` (:func:`mass_source`) in mass-fraction form.

    The mass fractions are treated as K independent variables (no sum-to-one constraint).

    ``constant="density"`` (default) gives the partials of ``Ydot(T, rho, Y)``: with
    ``C_j = rho Y_j / W_j``, ``dYdot_k/dY_j = (W_k / W_j) d omega_k/d C_j`` and ``dYdot_k/dT =
    (W_k / rho) d omega_k/dT`` exactly, with no mixture-weight coupling; the third output is
    ``dYdot/drho`` at constant ``T, Y``. This is the form to use in a quasi-1-D reacting-flow
    integrator: its state fixes ``rho`` (from mass flux ``rho u A`` or from ``p`` and ``T``), so
    the flow solver chains the ``rho`` column with its own ``d rho / d state`` whatever variables
    it carries, and the chemistry block stays exact and sparse.

    ``constant="pressure"`` gives the partials of ``Ydot(T, p, Y)`` with ``rho = p W/(R T)``
    (for a constant-pressure reactor): ``dYdot/dY|p = dYdot/dY|rho + dYdot/drho drho/dY`` with
    ``drho/dY_j = -rho W / W_j`` and ``dYdot/dT|p`` adds ``dYdot/drho (-rho/T)``; the third
    output is ``dYdot/dp = dYdot/drho * rho/p``. ``rho`` is still the state's density.

    Returns
    -------
    dYdot_dT : (S, K) ; dYdot_dY : (S, K, K) (entry ``[s, k, j]``) ;
    dYdot_drho (density) or dYdot_dp (pressure) : (S, K)
    """
    if constant not in ("density", "pressure"):
        raise ValueError(f"constant must be 'density' or 'pressure', got {constant!r}")
    rho = np.asarray(rho)
    Y = np.asarray(Y)
    T = np.asarray(T)
    W = mech.molecular_weights
    C = _concentrations(mech, rho, Y)
    om, dT, dC = jacobian(mech, T, C, c_min)
    r = rho[..., None]
    Ydot = om * W / r
    dYdT = dT * W / r
    dYdY = dC * (W[:, None] / W[None, :])
    dYdrho = (dC @ C[..., None])[..., 0] * W / (r * r) - Ydot / r
    if constant == "density":
        return dYdT, dYdY, dYdrho
    Wm = mean_molecular_weight(mech, Y)[..., None]
    dYdY = dYdY + dYdrho[..., :, None] * (-r * Wm / W)[..., None, :]
    dYdT = dYdT - dYdrho * r / T[..., None]
    p = rho * GAS_CONSTANT * T / mean_molecular_weight(mech, Y)
    return dYdT, dYdY, dYdrho * r / p[..., None]
