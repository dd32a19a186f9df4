"""Compiled (numba) right-hand side and Jacobian of the quasi-1-D combustor, one state at a time.

The same equations as :func:`astpe_mdao.propulsion.combustor.rhs` and
:func:`~astpe_mdao.propulsion.combustor.combustor_jacobian` (see that module's docstring: AIAA
2010-1122 eqs. 2-13, velocity form eq. 11), for a :class:`~astpe_mdao.propulsion.combustor.
MixtureGas`, with the thermo and kinetics of :mod:`astpe_mdao.chemistry.compiled`. They are what
:func:`~astpe_mdao.propulsion.combustor.solve_combustor` integrates; the numpy functions stay as the
readable (and batched) reference, and the tests hold the two to rounding.

Complex-step safe: compiled for ``float64`` and ``complex128`` states and parameters, every
branch on a real part. The Jacobian's flow part (everything but the chemistry, with the source
held fixed) is in closed form (:func:`flow_jacobian`, forward-mode differentiation of
:func:`flow_rhs` by hand), in a real and in a complex run alike: a complex step of the RHS cannot
be nested in a complex run, and the central difference used there before rounded Im J to
~eps / step, which made the complex-step derivatives depend on the step (1e-11..1e-10); the
chemistry part is the analytic kinetics Jacobian, by the chain rule.

Per-call arguments, besides the state ``y = (rho, u, T, Y_1..Y_K)``:

- ``A, dA, P``: area, dA/dx and wetted perimeter at x;
- ``radd, uadd, h0add, Yadd``: for each mass addition its rate m'(x) [kg/(m s)], axial velocity,
  total enthalpy and composition (rows);
- ``cf, Tw, Prw, heat``: wall friction coefficient, wall temperature, Prandtl number, and
  whether the walls exchange heat (``heat`` = 0: adiabatic);
- ``frozen``: no chemistry;
- ``kd``: :func:`astpe_mdao.chemistry.compiled.kernel_data` of the mechanism, then the
  molecular weights ``Wk`` and ``c_min``.
"""

import numpy as np
from numba import njit

from astpe_mdao.chemistry.compiled import JIT, JIT_INTERNAL, rates, thermo
from astpe_mdao.chemistry.mechanism import GAS_CONSTANT as R_U
from astpe_mdao.propulsion.mixing import ROGERS

# Compile cost (a fresh install compiles these kernels on first use, see JIT): numba compiles
# every called kernel into an LLVM module of its own and links, re-optimises and re-emits the
# callees' code in each caller's module, so every layer of calls repeats the LLVM work of all
# below it. The thin layers between the entry points (segment_rhs, segment_jacobian_dfdt,
# rosenbrock_attempt, frozen_mach) and the kernels doing the work (rates, flow_rhs,
# flow_jacobian) are therefore inlined by numba itself (inline="always": no module of their
# own; the arithmetic is unchanged).


@njit(**JIT_INTERNAL, inline="always")
def _production(T, rho, Y, Wk, kd, c_min, frozen, want_jac):
    """S_k = omega_k W_k [kg/(m^3 s)] and, with ``want_jac``, dS/dT, dS/drho, dS/dY (without
    it, those three are placeholders of size 1)."""
    K = Y.shape[0]
    Kj = K if want_jac else 1  # the Jacobian's arrays only when asked for
    S = np.zeros(K, dtype=Y.dtype)
    dST = np.zeros(Kj, dtype=Y.dtype)
    dSr = np.zeros(Kj, dtype=Y.dtype)
    dSY = np.zeros((Kj, Kj), dtype=Y.dtype)
    if frozen:
        return S, dST, dSr, dSY
    C = np.empty(K, dtype=Y.dtype)
    for k in range(K):
        C[k] = rho * Y[k] / Wk[k]
    om = np.empty(K, dtype=Y.dtype)
    omT = np.empty(Kj, dtype=Y.dtype)
    omC = np.empty((Kj, Kj), dtype=Y.dtype)
    (low, high, t_mid, nu_r, nu_p, o_f, o_r, rev, kind, A, b, Ea_R, A0, b0, Ea0_R, eff, troe,
     is_troe) = kd
    rates(T, C, low, high, t_mid, nu_r, nu_p, o_f, o_r, rev, kind, A, b, Ea_R, A0, b0, Ea0_R,
          eff, troe, is_troe, c_min, want_jac, om, omT, omC)
    for k in range(K):
        S[k] = om[k] * Wk[k]
    if want_jac:
        # C_j = rho Y_j / W_j: dS_k/dY_j = W_k omC_kj rho / W_j,
        # dS_k/drho = W_k sum_j omC_kj C_j / rho
        for k in range(K):
            dST[k] = omT[k] * Wk[k]
            acc = 0.0 * rho
            for j in range(K):
                dSY[k, j] = Wk[k] * omC[k, j] * rho / Wk[j]
                acc = acc + omC[k, j] * C[j]
            dSr[k] = Wk[k] * acc / rho
    return S, dST, dSr, dSY


@njit(**JIT_INTERNAL)
def flow_rhs(y, A, dA, P, radd, uadd, h0add, Yadd, cf, Tw, Prw, heat, S, low, high, t_mid,
             Wk, out):
    """d/dx of the state with the chemical source ``S`` (K,) given (into ``out``)."""
    K = Wk.shape[0]
    rho, u, T = y[0], y[1], y[2]
    cp_R = np.empty(K, dtype=y.dtype)
    h_RT = np.empty(K, dtype=y.dtype)
    s_R = np.empty(K, dtype=y.dtype)
    thermo(T, low, high, t_mid, cp_R, h_RT, s_R)
    mdot = rho * u * A
    sYW = 0.0 * rho
    cp = 0.0 * rho
    h = 0.0 * rho
    hk = np.empty(K, dtype=y.dtype)
    for k in range(K):
        Yk = y[3 + k]
        sYW = sYW + Yk / Wk[k]
        hk[k] = h_RT[k] * R_U * T / Wk[k]
        cp = cp + Yk * cp_R[k] * R_U / Wk[k]
        h = h + Yk * hk[k]
    W = 1.0 / sYW
    R = R_U / W
    p = rho * R * T
    m_add = 0.0 * rho
    mom = 0.0 * rho
    en = 0.0 * rho
    sp = np.zeros(K, dtype=y.dtype)
    for i in range(radd.shape[0]):
        r = radd[i]
        m_add = m_add + r
        mom = mom - r * (u - uadd[i])
        en = en + r * (h0add[i] - h - 0.5 * u * u)
        for k in range(K):
            sp[k] = sp[k] + r * (Yadd[i, k] - y[3 + k])
    mom = mom - 0.5 * cf * rho * u * u * P
    if heat:
        gam = cp / (cp - R)
        m2 = u * u / (gam * R * T)
        t_aw = T * (1.0 + Prw ** (1.0 / 3.0) * 0.5 * (gam - 1.0) * m2)
        en = en + 0.5 * cf * Prw ** (-2.0 / 3.0) * rho * u * cp * (Tw - t_aw) * P
    sdYW = 0.0 * rho
    shdY = 0.0 * rho
    for k in range(K):
        dYk = (sp[k] + A * S[k]) / mdot
        out[3 + k] = dYk
        sdYW = sdYW + dYk / Wk[k]
        shdY = shdY + hk[k] * dYk
    dW = -W * W * sdYW
    F = mom / A
    E = en / mdot - shdY
    gam_f = cp / (cp - R)
    coef = rho * (u * u - gam_f * R * T) / (gam_f * u)
    du = (F - p * (m_add / mdot - dA / A + E / (cp * T) - dW / W)) / coef
    out[1] = du
    out[2] = (E - u * du) / cp
    out[0] = rho * (m_add / mdot - du / u - dA / A)


@njit(**JIT_INTERNAL)
def flow_jacobian(y, A, dA, P, radd, uadd, h0add, Yadd, cf, Tw, Prw, heat, S, low, high, t_mid,
                  Wk, J, A_x, P_x, radd_x, fx):
    """d(:func:`flow_rhs`)/dy with the source ``S`` held fixed, in closed form (into ``J``), and
    the partial derivative in x at fixed y (into ``fx``).

    Forward-mode differentiation of :func:`flow_rhs` by hand: every intermediate carries its
    gradient with respect to (y, x) (rows of length n + 1, the last entry d/dx). The x
    dependence enters through A (slope ``A_x``; dA/dx is constant on a linear duct piece), P
    (``P_x``) and the addition rates (``radd_x`` (n_add,)); S does not depend on x. Exact (no
    difference step), so in a complex-step run the imaginary parts of J and of f_x are the exact
    derivatives with respect to the outer perturbation. (Central or one-sided differences of
    the complex RHS round the imaginary part to ~eps / step relative: for f_x, the step
    sqrt(eps) made the derivatives depend on the complex step by 1e-11..1e-10.)
    """
    n0 = y.shape[0]
    n = n0 + 1  # gradient length: y, then x
    K = n0 - 3
    rho, u, T = y[0], y[1], y[2]
    cp_R = np.empty(K, dtype=y.dtype)
    h_RT = np.empty(K, dtype=y.dtype)
    s_R = np.empty(K, dtype=y.dtype)
    thermo(T, low, high, t_mid, cp_R, h_RT, s_R)
    T2 = T * T
    mdot = rho * u * A
    sYW = 0.0 * rho
    cp = 0.0 * rho
    dcpdT = 0.0 * rho
    h = 0.0 * rho
    hk = np.empty(K, dtype=y.dtype)
    cpk = np.empty(K, dtype=y.dtype)
    for k in range(K):
        Yk = y[3 + k]
        a = low[k] if T.real <= t_mid[k] else high[k]
        sYW = sYW + Yk / Wk[k]
        hk[k] = h_RT[k] * R_U * T / Wk[k]
        cpk[k] = cp_R[k] * R_U / Wk[k]
        cp = cp + Yk * cpk[k]
        dcpdT = dcpdT + Yk * ((a[1] + 2.0 * a[2] * T + 3.0 * a[3] * T2 + 4.0 * a[4] * T2 * T)
                              * R_U / Wk[k])
        h = h + Yk * hk[k]
    W = 1.0 / sYW
    R = R_U / W
    p = rho * R * T
    m_add = 0.0 * rho
    mom = 0.0 * rho
    en = 0.0 * rho
    m_add_x = 0.0 * rho
    mom_x = 0.0 * rho
    en_x = 0.0 * rho
    sp = np.zeros(K, dtype=y.dtype)
    sp_x = np.zeros(K, dtype=y.dtype)
    for i in range(radd.shape[0]):
        r = radd[i]
        rx = radd_x[i]
        m_add = m_add + r
        m_add_x = m_add_x + rx
        mom = mom - r * (u - uadd[i])
        mom_x = mom_x - rx * (u - uadd[i])
        en = en + r * (h0add[i] - h - 0.5 * u * u)
        en_x = en_x + rx * (h0add[i] - h - 0.5 * u * u)
        for k in range(K):
            sp[k] = sp[k] + r * (Yadd[i, k] - y[3 + k])
            sp_x[k] = sp_x[k] + rx * (Yadd[i, k] - y[3 + k])
    mom = mom - 0.5 * cf * rho * u * u * P
    # gradients (rows of length n) of the intermediates
    g_sYW = np.zeros(n, dtype=y.dtype)
    g_cp = np.zeros(n, dtype=y.dtype)
    g_h = np.zeros(n, dtype=y.dtype)
    for k in range(K):
        g_sYW[3 + k] = 1.0 / Wk[k] + 0.0 * rho
        g_cp[3 + k] = cpk[k]
        g_h[3 + k] = hk[k]
    g_cp[2] = dcpdT
    g_h[2] = cp  # d h_k / dT = c_p,k (NASA-7)
    g_R = R_U * g_sYW
    g_p = rho * T * g_R
    g_p[0] += R * T
    g_p[2] += rho * R
    g_mdot = np.zeros(n, dtype=y.dtype)
    g_mdot[0] = u * A
    g_mdot[1] = rho * A
    g_mdot[n0] = rho * u * A_x
    g_mom = np.zeros(n, dtype=y.dtype)
    g_mom[0] = -0.5 * cf * u * u * P
    g_mom[1] = -m_add - cf * rho * u * P
    g_mom[n0] = mom_x - 0.5 * cf * rho * u * u * P_x
    g_en = -m_add * g_h
    g_en[1] += -m_add * u
    g_en[n0] += en_x
    gam = cp / (cp - R)
    g_gam = (cp * g_R - R * g_cp) / ((cp - R) * (cp - R))
    if heat:
        m2 = u * u / (gam * R * T)
        g_m2 = -m2 * (g_gam / gam + g_R / R)
        g_m2[1] += m2 * 2.0 / u
        g_m2[2] += -m2 / T
        c1 = Prw ** (1.0 / 3.0) * 0.5
        t_aw = T * (1.0 + c1 * (gam - 1.0) * m2)
        g_taw = T * c1 * (g_gam * m2 + (gam - 1.0) * g_m2)
        g_taw[2] += 1.0 + c1 * (gam - 1.0) * m2
        c2 = 0.5 * cf * Prw ** (-2.0 / 3.0)
        dTw = Tw - t_aw
        en = en + c2 * rho * u * cp * dTw * P
        g_q = (c2 * P) * (dTw * rho * u * g_cp - rho * u * cp * g_taw)
        g_q[0] += c2 * P * dTw * u * cp
        g_q[1] += c2 * P * dTw * rho * cp
        g_q[n0] += c2 * P_x * rho * u * cp * dTw
        g_en = g_en + g_q
    out_dY = np.empty(K, dtype=y.dtype)
    sdYW = 0.0 * rho
    shdY = 0.0 * rho
    g_sdYW = np.zeros(n, dtype=y.dtype)
    g_shdY = np.zeros(n, dtype=y.dtype)
    for k in range(K):
        dYk = (sp[k] + A * S[k]) / mdot
        out_dY[k] = dYk
        sdYW = sdYW + dYk / Wk[k]
        shdY = shdY + hk[k] * dYk
        for j in range(n):
            g = -dYk * g_mdot[j] / mdot
            if j == 3 + k:
                g = g - m_add / mdot
            elif j == n0:
                g = g + (sp_x[k] + A_x * S[k]) / mdot
                fx[3 + k] = g
                g_sdYW[j] += g / Wk[k]
                g_shdY[j] += hk[k] * g
                continue
            J[3 + k, j] = g
            g_sdYW[j] += g / Wk[k]
            g_shdY[j] += hk[k] * g
        g_shdY[2] += dYk * cpk[k]
    # Q = dW / W = -W sdYW
    Q = -W * sdYW
    g_Q = W * W * sdYW * g_sYW - W * g_sdYW
    F = mom / A
    g_F = g_mom / A
    g_F[n0] += -F * A_x / A
    E = en / mdot - shdY
    g_E = (g_en - (en / mdot) * g_mdot) / mdot - g_shdY
    D = u * u - gam * R * T
    g_D = -(R * T * g_gam + gam * T * g_R)
    g_D[1] += 2.0 * u
    g_D[2] += -gam * R
    coef = rho * D / (gam * u)
    g_coef = coef * (g_D / D - g_gam / gam)
    g_coef[0] += coef / rho
    g_coef[1] += -coef / u
    cT = cp * T
    B = m_add / mdot - dA / A + E / cT - Q
    g_B = (-m_add / (mdot * mdot)) * g_mdot + g_E / cT - (E / (cT * cT)) * T * g_cp - g_Q
    g_B[2] += -(E / (cT * cT)) * cp
    g_B[n0] += m_add_x / mdot + dA * A_x / (A * A)
    du = (F - p * B) / coef
    g_du = (g_F - B * g_p - p * g_B - du * g_coef) / coef
    dT = (E - u * du) / cp
    g_dT = (g_E - u * g_du - dT * g_cp) / cp
    g_dT[1] += -du / cp
    C = m_add / mdot - du / u - dA / A
    g_C = (-m_add / (mdot * mdot)) * g_mdot - g_du / u
    g_C[1] += du / (u * u)
    g_C[n0] += m_add_x / mdot + dA * A_x / (A * A)
    for j in range(n0):
        J[0, j] = rho * g_C[j]
        J[1, j] = g_du[j]
        J[2, j] = g_dT[j]
    J[0, 0] += C
    fx[0] = rho * g_C[n0]
    fx[1] = g_du[n0]
    fx[2] = g_dT[n0]


@njit(**JIT, inline="always")
def rhs(y, A, dA, P, radd, uadd, h0add, Yadd, cf, Tw, Prw, heat, frozen, kd, Wk, c_min):
    """d/dx of the state (the numpy :func:`~astpe_mdao.propulsion.combustor.rhs`)."""
    K = Wk.shape[0]
    # bool(False), not False: numba types a literal argument as its value and would compile
    # the kinetics (rates and its helpers) once per flag value; a runtime bool gives one
    # compilation for the RHS and the Jacobian (the Jacobian's loops are skipped at run time).
    no_jac = bool(False)  # noqa: UP018
    S, _, _, _ = _production(y[2], y[0], y[3:], Wk, kd, c_min, frozen, no_jac)
    out = np.empty(K + 3, dtype=y.dtype)
    flow_rhs(y, A, dA, P, radd, uadd, h0add, Yadd, cf, Tw, Prw, heat, S, kd[0], kd[1], kd[2],
             Wk, out)
    return out


@njit(**JIT)
def jacobian(y, A, dA, P, radd, uadd, h0add, Yadd, cf, Tw, Prw, heat, frozen, kd, Wk, c_min,
             complex_run):
    """d(rhs)/dy (the numpy :func:`~astpe_mdao.propulsion.combustor.combustor_jacobian`).

    The flow part is :func:`flow_jacobian` (closed form), the chemistry part the analytic
    kinetics Jacobian by the chain rule. ``complex_run`` (the state or the parameters carry a
    complex-step perturbation; all arguments are then complex128) is accepted for the callers
    and no longer changes the formula: the closed form is exact in real and complex arithmetic.
    """
    n = y.shape[0]
    return _jacobian_x(y, A, dA, P, radd, uadd, h0add, Yadd, cf, Tw, Prw, heat, frozen, kd, Wk,
                       c_min, 0.0 * A, 0.0 * P, np.zeros_like(radd), np.empty(n, dtype=y.dtype))


@njit(**JIT_INTERNAL, inline="always")
def _jacobian_x(y, A, dA, P, radd, uadd, h0add, Yadd, cf, Tw, Prw, heat, frozen, kd, Wk, c_min,
                A_x, P_x, radd_x, fx):
    """:func:`jacobian`, and the partial derivative of the RHS in x into ``fx`` (A, P and the
    addition rates changing with x at the rates ``A_x``, ``P_x``, ``radd_x``)."""
    n = y.shape[0]
    K = n - 3
    rho, u, T = y[0], y[1], y[2]
    jac = bool(True)  # noqa: UP018 (not a literal: see rhs)
    S, dST, dSr, dSY = _production(T, rho, y[3:], Wk, kd, c_min, frozen, jac)
    J = np.empty((n, n), dtype=y.dtype)
    low, high, t_mid = kd[0], kd[1], kd[2]
    flow_jacobian(y, A, dA, P, radd, uadd, h0add, Yadd, cf, Tw, Prw, heat, S, low, high,
                  t_mid, Wk, J, A_x, P_x, radd_x, fx)
    if frozen:
        return J
    # chemistry: J += M (A / mdot) dS/dy, M = d(drho, du, dT, dY)/d(dY_k) (combustor module)
    cp_R = np.empty(K, dtype=y.dtype)
    h_RT = np.empty(K, dtype=y.dtype)
    s_R = np.empty(K, dtype=y.dtype)
    thermo(T, low, high, t_mid, cp_R, h_RT, s_R)
    sYW = 0.0 * rho
    cp = 0.0 * rho
    for k in range(K):
        sYW = sYW + y[3 + k] / Wk[k]
        cp = cp + y[3 + k] * cp_R[k] * R_U / Wk[k]
    W = 1.0 / sYW
    R = R_U / W
    p = rho * R * T
    gam_f = cp / (cp - R)
    coef = rho * (u * u - gam_f * R * T) / (gam_f * u)
    mdot = rho * u * A
    Am = A / mdot
    ddu = np.empty(K, dtype=y.dtype)
    for k in range(K):
        hk = h_RT[k] * R_U * T / Wk[k]
        ddu[k] = -(p / coef) * (-hk / (cp * T) + W / Wk[k])
    # dS/dy columns: rho -> dSr, u -> 0, T -> dST, Y_j -> dSY[:, j]
    for c in range(n):
        if c == 1:
            continue
        acc_u = 0.0 * rho
        acc_T = 0.0 * rho
        for k in range(K):
            if c == 0:
                ds = Am * dSr[k]
            elif c == 2:
                ds = Am * dST[k]
            else:
                ds = Am * dSY[k, c - 3]
            J[3 + k, c] += ds
            acc_u = acc_u + ddu[k] * ds
            hk = h_RT[k] * R_U * T / Wk[k]
            acc_T = acc_T - hk * ds
        J[1, c] += acc_u
        J[2, c] += (acc_T - u * acc_u) / cp
        J[0, c] += -rho / u * acc_u
    return J


@njit(**JIT)
def frozen_mach(y, low, high, t_mid, Wk):
    """Frozen Mach number u / sqrt(gamma_f R T) of the state (real part, for the choke event)."""
    K = Wk.shape[0]
    T = y[2].real
    cp_R = np.empty(K)
    h_RT = np.empty(K)
    s_R = np.empty(K)
    thermo(T, low, high, t_mid, cp_R, h_RT, s_R)
    sYW = 0.0
    cp = 0.0
    for k in range(K):
        Yk = y[3 + k].real
        sYW += Yk / Wk[k]
        cp += Yk * cp_R[k] * R_U / Wk[k]
    R = R_U * sYW
    return y[1].real / np.sqrt(cp / (cp - R) * R * T)


# ------------------------------------------------------------------------------------------
# One integration segment, x = a + span sigma, with everything that depends on x computed here:
# the duct's linear piece and the additions' rates from their mixing-profile piece codes.
#
# segf (dtype of the run): [a, span, width, h0, slope, x0, cf, T_wall, Pr]
#   (height h = h0 + slope (x - x0); A = width h, dA/dx = width slope, P = 2 (width + h))
# addp (n_add, 6): [x0, length, mdot, u_axial, h0_injectant, c]; addc (n_add,): piece code
# (:class:`astpe_mdao.propulsion.mixing.Profile` codes) with c its constant.

# Rogers constants (AIAA 2010-1122 eq. 14, Henry and Anderson), from astpe_mdao.propulsion.mixing
# (numba freezes module globals as compile-time constants).
_RA, _RB, _RC, _RD, _RF = (ROGERS[k] for k in "abcdf")


@njit(**JIT_INTERNAL)
def profile_slope(code, c, s):
    """d eta/ds of a mixing-profile piece (codes of astpe_mdao.propulsion.mixing.Profile)."""
    if code == 0:
        return 0.0 * s
    if code == 1:
        return c + 0.0 * s
    if code == 2:
        return (_RA * s ** (_RB - 1.0) * (_RB - _RC * _RD * s ** _RD) * np.exp(-_RC * s ** _RD)
                + _RF)
    return (1.0 - c) + c * 0.176 / s


@njit(**JIT_INTERNAL)
def profile_slope_ds(code, c, s):
    """d^2 eta/ds^2 of a mixing-profile piece (the derivative of :func:`profile_slope`)."""
    if code == 0 or code == 1:
        return 0.0 * s
    if code == 2:
        sd = s ** _RD
        g = _RB - _RC * _RD * sd
        ex = np.exp(-_RC * sd)
        return _RA * ex * s ** (_RB - 2.0) * ((_RB - 1.0) * g - _RC * _RD * _RD * sd
                                              - g * _RC * _RD * sd)
    return -c * 0.176 / (s * s)


@njit(**JIT_INTERNAL, inline="always")
def _segment_args(sg, segf, addp, addc):
    x = segf[0] + segf[1] * sg
    h = segf[3] + segf[4] * (x - segf[5])
    A = segf[2] * h
    dA = segf[2] * segf[4] + 0.0 * x
    P = 2.0 * (segf[2] + h)
    n_add = addp.shape[0]
    radd = np.empty(n_add, dtype=segf.dtype)
    for i in range(n_add):
        L = addp[i, 1]
        s = (x - addp[i, 0]) / L
        radd[i] = addp[i, 2] * profile_slope(addc[i], addp[i, 5], s) / L
    return A, dA, P, radd


@njit(**JIT)
def segment_rhs(sg, y, segf, addp, addc, Yadd, heat, frozen, kd, Wk, c_min):
    """d y / d sigma on the segment (span times the RHS)."""
    A, dA, P, radd = _segment_args(sg, segf, addp, addc)
    f = rhs(y, A, dA, P, radd, addp[:, 3].copy(), addp[:, 4].copy(), Yadd, segf[6], segf[7],
            segf[8], heat, frozen, kd, Wk, c_min)
    for i in range(f.shape[0]):
        f[i] = segf[1] * f[i]
    return f


@njit(**JIT)
def segment_jacobian(sg, y, segf, addp, addc, Yadd, heat, frozen, kd, Wk, c_min, complex_run):
    """d(d y / d sigma)/dy on the segment."""
    ft = np.empty(y.shape[0], dtype=y.dtype)
    return segment_jacobian_dfdt(sg, y, segf, addp, addc, Yadd, heat, frozen, kd, Wk, c_min,
                                 ft)


@njit(**JIT)
def segment_jacobian_dfdt(sg, y, segf, addp, addc, Yadd, heat, frozen, kd, Wk, c_min, ft):
    """d(d y / d sigma)/dy on the segment, returned, and d(d y / d sigma)/d sigma at fixed y
    into ``ft`` (the Rosenbrock method's f_t, exact: see :func:`flow_jacobian`)."""
    A, dA, P, radd = _segment_args(sg, segf, addp, addc)
    x = segf[0] + segf[1] * sg
    n_add = addp.shape[0]
    radd_x = np.empty(n_add, dtype=segf.dtype)
    for i in range(n_add):
        L = addp[i, 1]
        radd_x[i] = addp[i, 2] * profile_slope_ds(addc[i], addp[i, 5], (x - addp[i, 0]) / L) / (
            L * L)
    J = _jacobian_x(y, A, dA, P, radd, addp[:, 3].copy(), addp[:, 4].copy(), Yadd, segf[6],
                    segf[7], segf[8], heat, frozen, kd, Wk, c_min, dA, 2.0 * segf[4] + 0.0 * x,
                    radd_x, ft)
    n = y.shape[0]
    span = segf[1]
    for i in range(n):
        ft[i] = span * span * ft[i]
        for j in range(n):
            J[i, j] = span * J[i, j]
    return J


@njit(**JIT_INTERNAL)
def _lu(G, piv):
    """In-place LU with partial pivoting, the pivot chosen on |Re| (so that a complex-step run
    pivots as the real run). Returns False if a pivot's real part is zero."""
    n = G.shape[0]
    for k in range(n):
        p = k
        best = abs(G[k, k].real)
        for i in range(k + 1, n):
            v = abs(G[i, k].real)
            if v > best:
                best = v
                p = i
        if best == 0.0:
            return False
        piv[k] = p
        if p != k:
            for j in range(n):
                tmp = G[k, j]
                G[k, j] = G[p, j]
                G[p, j] = tmp
        inv = 1.0 / G[k, k]
        for i in range(k + 1, n):
            G[i, k] = G[i, k] * inv
            f = G[i, k]
            for j in range(k + 1, n):
                G[i, j] = G[i, j] - f * G[k, j]
    return True


@njit(**JIT_INTERNAL)
def _lusolve(G, piv, b):
    n = G.shape[0]
    for k in range(n):
        p = piv[k]
        if p != k:
            tmp = b[k]
            b[k] = b[p]
            b[p] = tmp
    for i in range(n):
        acc = b[i]
        for j in range(i):
            acc = acc - G[i, j] * b[j]
        b[i] = acc
    for i in range(n - 1, -1, -1):
        acc = b[i]
        for j in range(i + 1, n):
            acc = acc - G[i, j] * b[j]
        b[i] = acc / G[i, i]


@njit(**JIT)
def rosenbrock_attempt(t, h, y, f0, J, ft, use_ft, ta, tc, alpha, gam_i, gamma, m, e, rtol,
                       atol, segf, addp, addc, Yadd, heat, frozen, kd, Wk, c_min, K, y_new,
                       f_new):
    """One Rosenbrock step attempt of :func:`astpe_mdao.numerics.stiff.solve_stiff` (its
    module docstring: C-form stages, error norm on real parts) for the segment RHS.

    Writes the stages into ``K`` (s, n) and, when the error norm is <= 1, the new state into
    ``y_new`` and its RHS into ``f_new``. Returns the error norm (inf: singular iteration
    matrix, or non-finite values in the stages, the error estimate or ``f_new``).
    """
    n = y.shape[0]
    s = ta.shape[0]
    G = np.empty((n, n), dtype=y.dtype)
    d = 1.0 / (h * gamma)
    for i in range(n):
        for j in range(n):
            G[i, j] = -J[i, j]
        G[i, i] = G[i, i] + d
    piv = np.empty(n, dtype=np.int64)
    if not _lu(G, piv):
        return np.inf
    arg = np.empty(n, dtype=y.dtype)
    b = np.empty(n, dtype=y.dtype)
    for i in range(s):
        if i == 0:
            for q in range(n):
                b[q] = f0[q]
        else:
            for q in range(n):
                acc = y[q]
                for j in range(i):
                    acc = acc + ta[i, j] * K[j, q]
                arg[q] = acc
            fi = segment_rhs(t + alpha[i] * h, arg, segf, addp, addc, Yadd, heat, frozen, kd,
                             Wk, c_min)
            for q in range(n):
                acc = fi[q]
                for j in range(i):
                    acc = acc + (tc[i, j] / h) * K[j, q]
                b[q] = acc
        if use_ft and gam_i[i] != 0.0:
            for q in range(n):
                b[q] = b[q] + (h * gam_i[i]) * ft[q]
        _lusolve(G, piv, b)
        for q in range(n):
            K[i, q] = b[q]
    err2 = 0.0
    for q in range(n):
        acc = y[q]
        ev = 0.0 * y[q]
        for i in range(s):
            acc = acc + m[i] * K[i, q]
            ev = ev + e[i] * K[i, q]
        y_new[q] = acc
        sc = atol[q] + rtol[q] * max(abs(y[q].real), abs(acc.real))
        v = ev.real / sc
        err2 += v * v
    err = np.sqrt(err2 / n)
    if not np.isfinite(err):
        return np.inf
    if err <= 1.0:
        fn = segment_rhs(t + h, y_new, segf, addp, addc, Yadd, heat, frozen, kd, Wk, c_min)
        acc = 0.0 * fn[0]
        for q in range(n):
            f_new[q] = fn[q]
            acc = acc + fn[q] + y_new[q]
        if not np.isfinite(acc):
            return np.inf  # non-finite (real or imaginary part) y_new or f_new: reject
    return err
