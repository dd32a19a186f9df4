"""Linearly implicit (Rosenbrock) integrator for stiff ODEs, complex-step safe.

Finite-rate chemistry in the quasi-one-dimensional combustor (issue 4) is stiff (chemical time
scales of 1e-9 s against flow times of 1e-4 s), the states are small (10-20 unknowns) and the
whole march must carry a complex-step perturbation. :func:`solve_stiff` is written for exactly that.

Method
------
A Rosenbrock method in the form of Hairer and Wanner, *Solving Ordinary Differential Equations
II*, 2nd ed., Springer 1996, section IV.7, eq. (7.4') (the "C-form" without matrix-vector products
with the Jacobian), as implemented in their code RODAS and in KPP (Sandu et al., below)::

    G       = I / (h gamma) - J(t_n, y_n)
    G k_i   = f(t_n + alpha_i h, y_n + sum_j a_ij k_j) + sum_j (c_ij / h) k_j + h gamma_i f_t
    y_n+1   = y_n + sum_i m_i k_i,        err = sum_i e_i k_i

Why Rosenbrock rather than BDF with Newton: no nonlinear iteration, so (i) one LU of ``G`` per step
and no convergence test to fail, (ii) the discrete solution is an explicit, analytic function of
``y0`` and the parameters for a given step sequence, so complex arithmetic delivers the *exact*
derivative of the discrete solution (a Newton solve would carry a derivative accurate only to its
iteration tolerance), (iii) RODAS is L-stable and stiffly accurate, which is what chemistry with
fast-equilibrating radicals needs. The analytic Jacobian is required (Rosenbrock
methods lose order with an inexact one).

Tableau: RODAS (``method="rodas4"``), 6 stages, order 4 with an embedded order-3 error estimate,
stiffly accurate and L-stable, with a stiffly-consistent dense output of order 3: Hairer and
Wanner (1996), section VI.4, coefficients of their Fortran code ``rodas.f``, METH=1 (the same
values appear in KPP's ``Rodas4`` and in OrdinaryDiffEq.jl). Stiffly accurate means
y_n+1 = (argument of stage 6) + k_6 and err = k_6, which the implementation exploits. Measured
against the third-order 4-stage RODAS3 of Sandu et al. (Atmos. Environ. 31(20), 1997) on
Robertson's problem and a 10-species stiff chain at rtol 1e-5..1e-9, RODAS4 needed 2.5-4x fewer
steps and fewer f evaluations, so it is the only method offered.

Non-autonomous problems need f_t = df/dt. Pass ``dfdt(t, y)``; or ``autonomous=True`` when f does
not depend on t; otherwise f_t is a one-sided difference in t with step
sqrt(eps) max(|t|, t_end - t0) (as KPP's ``ros_FunTimeDerivative``; backward near t_end, so f is
never evaluated outside t_span), which costs one extra f per step and is complex-safe (the
difference of two complex evaluations at real times) but not exact: it rounds the imaginary part
of f_t to ~sqrt(eps) relative, differently for every complex step h, which made the complex-step
derivatives of the combustor depend on h by 1e-10. A complex-step caller should pass an exact
``dfdt`` (the combustor does).

Step-size control: error norm ``sqrt(mean((err / (atol + rtol max(|y_n|, |y_n+1|)))**2))``, factor
``0.9 err**(-1/q)`` (q = embedded order + 1) bounded to [0.2, 6], with the predictive controller of
Gustafsson (HW II section IV.8, as in ``rodas.f``); no increase after a rejection.

Complex step
------------
When ``y0`` (or ``fun``/``jac`` through a closure) is complex, every stage is computed in complex
arithmetic (complex LU), but *every decision* -- error norm, step size, acceptance, event sign
changes, root finding -- uses real parts only, and the step size is a real float. The imaginary
part of the result is therefore the exact derivative of the discrete solution for the step
sequence taken (frozen, as it should be: the step-size controller is not part of the model). The
real parts equal the real run's up to rounding: complex LAPACK/BLAS kernels round differently
from the real ones, and the cancellation inside the error estimate (err ~ rtol |y|) amplifies
that to ~1e-8 relative in the step sizes (measured on Robertson's problem: the same accepted and
rejected steps, t within 3e-8 relative). Central differences of the real solver differ from the
complex step by the effect of the step sequence moving with the parameter, of the order of the
local error tolerance divided by the difference step (see the tests).

Dense output and events
-----------------------
Between step points the solution is RODAS's dense output (above), built from the stages, so it
stays accurate for stiff components (a cubic Hermite interpolant through f_n, f_n+1 is not: h f
amplifies the error of a stiff component by h |lambda|; on Robertson's problem it gave 1e-7
relative errors in y2 at rtol 1e-11). ``t_eval`` points (which may be complex, e.g. a duct length
carrying a perturbation) are evaluated on it in complex arithmetic; at a complex end time
``t_end`` the state is ``y(Re t_end) + f (t_end - Re t_end)``, the exact first-order sensitivity.

An event ``g(t, y)`` (scalar) is detected by a sign change of Re g at step points and located by
the Illinois (modified regula falsi) iteration on Re g(t, y_interp(t)) to a few ulps of t. The
complex-step derivative of the location follows from the implicit-function theorem applied to
g(t_e, y_interp(t_e; p); p) = 0: with g_c = g(t*, y_interp(t*)) evaluated in complex arithmetic at
the real root t* and g' = d Re g / dt along the interpolant (central difference of width 1e-6 h),
``t_e = t* - i Im(g_c) / g'``; the event state is then the interpolant evaluated at the complex
t_e, which adds the dy/dt dt_e term automatically.

Linear algebra uses LAPACK ``getrf``/``getrs`` through ``scipy.linalg.lapack`` (real or complex
double). This is plain (complex) arithmetic, so it carries the perturbation exactly; numpy offers
no reusable LU, and ``numpy.linalg.solve`` per stage is ~5x slower for these sizes.
"""

import math

import numpy as np
from scipy.linalg.lapack import dgetrf, dgetrs, zgetrf, zgetrs

from astpe_mdao.errors import ConvergenceError

_EPS = np.finfo(float).eps
_SIXTH = 1.0 / 6.0


class RosenbrockTableau:
    """Coefficients of a Rosenbrock method in the C-form (HW II eq. (7.4')).

    Attributes
    ----------
    name : str
    a, c : (s, s) arrays, strictly lower triangular
    m, e : (s,) arrays, solution and error-estimate weights
    alpha, gamma_i : (s,) arrays, stage times and row sums of Gamma
    gamma : float, the diagonal of Gamma
    order, q : int, order of the method and exponent of the step controller (embedded order + 1)
    new_f : (s,) bool, whether stage i evaluates f (False: reuse the previous stage's value)
    dense : (2, s) array, coefficients of the dense output
        ``y(t_n + th h) = (1-th) y_n + th (y_n+1 + (1-th) (d_1 + th d_2))``, d_j = dense[j-1] @ k
    """

    def __init__(self, name, a, c, m, e, alpha, gamma_i, gamma, order, q, new_f, dense):
        self.name = name
        self.a = np.asarray(a, float)
        self.c = np.asarray(c, float)
        self.m = np.asarray(m, float)
        self.e = np.asarray(e, float)
        self.alpha = np.asarray(alpha, float)
        self.gamma_i = np.asarray(gamma_i, float)
        self.gamma = float(gamma)
        self.order = order
        self.q = q
        self.new_f = tuple(bool(v) for v in new_f)
        self.dense = np.asarray(dense, float)
        self.s = len(self.m)


def _lower(s, packed):
    """Strictly lower-triangular (s, s) matrix from row-wise packed entries (KPP storage)."""
    out = np.zeros((s, s))
    k = 0
    for i in range(1, s):
        for j in range(i):
            out[i, j] = packed[k]
            k += 1
    return out


def _rodas4():
    # Hairer & Wanner (1996) Table VI.4.2 / rodas.f, in KPP's packed row-wise order.
    a = [1.544, 0.9466785280815826, 0.2557011698983284, 3.314825187068521, 2.896124015972201,
         0.9986419139977817, 1.221224509226641, 6.019134481288629, 12.53708332932087,
         -0.6878860361058950]
    a = a + a[6:10] + [1.0]
    c = [-5.6688, -2.430093356833875, -0.2063599157091915, -0.1073529058151375,
         -9.594562251023355, -20.47028614809616, 7.496443313967647, -10.24680431464352,
         -33.99990352819905, 11.70890893206160, 8.083246795921522, -7.981132988064893,
         -31.52159432874371, 16.31930543123136, -6.058818238834054]
    m = a[6:10] + [1.0, 1.0]
    # dense output of order 3 (rodas.f, coefficients D21..D35)
    dense = [[10.12623508344586, -7.487995877610167, -34.80091861555747, -7.992771707568823,
              1.025137723295662, 0.0],
             [-0.6762803392801253, 6.087714651680015, 16.43084320892478, 24.76722511418386,
              -6.594389125716872, 0.0]]
    return RosenbrockTableau(
        "rodas4", _lower(6, a), _lower(6, c), m, [0, 0, 0, 0, 0, 1.0],
        [0.0, 0.386, 0.210, 0.630, 1.0, 1.0],
        [0.25, -0.1043, 0.1035, -0.3620000000000023e-01, 0.0, 0.0], 0.25, 4, 4, [1] * 6, dense)


TABLEAUX = {"rodas4": _rodas4()}


class StiffResult:
    """Result of :func:`solve_stiff`.

    Attributes
    ----------
    t : (m,) array
        Output times: the accepted step points, or ``t_eval`` (truncated at a terminal event), and
        the terminal event location as the last entry. Complex in a complex run.
    y : (n, m) array
        States at ``t`` (scipy's layout).
    t_events, y_events : list of arrays
        For each event function, the located event times (k,) and states (k, n).
    status : int
        0: reached the end of ``t_span``; 1: a terminal event occurred.
    message : str
    n_fev, n_jev, n_lu : int
        Evaluations of ``fun`` (including f_t differences and the initial-step estimate), of
        ``jac``, and LU factorisations.
    n_steps, n_rejected : int
        Accepted and rejected steps.
    """

    success = True

    def __init__(self, **kw):
        self.__dict__.update(kw)

    def __repr__(self):
        return (f"StiffResult(status={self.status}, message={self.message!r}, "
                f"n_steps={self.n_steps}, n_rejected={self.n_rejected}, n_fev={self.n_fev}, "
                f"n_jev={self.n_jev}, n_lu={self.n_lu})")


def _dense(t, tn, h, y0, y1, d):
    """Dense output on [tn, tn + h] at ``t`` (scalar or (k,) array, may be complex).

    ``d`` is the (2, n) array of dense coefficients. Returns (n,) for scalar ``t``, else (k, n).
    """
    th = (np.asarray(t) - tn) / h
    if th.ndim:
        th = th[:, None]
    th1 = 1.0 - th
    return y0 * th1 + th * (y1 + th1 * (d[0] + th * d[1]))


def _illinois(phi, a, b, ga, gb, xtol):
    """Root of ``phi`` in [a, b] with ga = phi(a), gb = phi(b) of opposite signs (real)."""
    side = 0
    c = math.inf
    for _ in range(200):
        c_new = (a * gb - b * ga) / (gb - ga)
        if not a <= c_new <= b:  # roundoff with nearly equal ga, gb
            c_new = 0.5 * (a + b)
        if abs(c_new - c) <= xtol or b - a <= xtol:
            return c_new
        c = c_new
        gc = phi(c)
        if gc == 0.0:
            return c
        if (gc > 0.0) == (gb > 0.0):
            b, gb = c, gc
            if side == -1:
                ga *= 0.5
            side = -1
        else:
            a, ga = c, gc
            if side == 1:
                gb *= 0.5
            side = 1
    return c


def solve_stiff(fun, jac, t_span, y0, *, rtol=1e-6, atol=1e-12, first_step=None,
                max_step=np.inf, t_eval=None, events=None, max_steps=100000, method="rodas4",
                dfdt=None, autonomous=False, adaptive=True, attempt=None):
    """Integrate ``y' = fun(t, y)`` over ``t_span`` with a Rosenbrock method (see module doc).

    Parameters
    ----------
    fun : callable ``fun(t, y) -> (n,) array``
        Right-hand side; must accept complex ``y`` in a complex run. The run is complex when
        ``y0``, ``t_end``, ``t_eval``, ``fun(t0, y0)`` or ``jac(t0, y0)`` is complex (so complex
        parameters closed over by ``fun`` are enough). Floating-point warnings inside ``fun`` are
        silenced; a non-finite result rejects the step (step cut by 4).
    jac : callable ``jac(t, y) -> (n, n) array``
        Analytic Jacobian df/dy (dense).
    t_span : (t0, t_end)
        ``t_end > t0`` (forward integration). ``t_end`` may be complex (the perturbation is carried
        by ``y(t_end) = y(Re t_end) + f (t_end - Re t_end)``); ``t0`` must be real.
    y0 : (n,) array, real or complex
    rtol, atol : float or (n,) array
        Relative and absolute tolerances of the local error estimate.
    first_step : float, optional
        Initial step; default from Hairer-Wanner's starting-step algorithm (HW I, II.4).
    max_step : float
        Largest step.
    t_eval : array, optional
        Output times (ascending in real part, inside ``t_span``; may be complex), interpolated.
    events : callable or list of callables ``g(t, y) -> scalar``, optional
        Attributes as in scipy: ``terminal`` (bool, default False) stops the integration at the
        first zero; ``direction`` (>0: rising, <0: falling, 0: both).
    max_steps : int
        Limit on accepted plus rejected steps.
    method : {"rodas4"}
    dfdt : callable ``dfdt(t, y) -> (n,)``, optional
        Partial derivative df/dt; see ``autonomous``.
    autonomous : bool
        True if ``fun`` does not depend on ``t`` (skips f_t).
    adaptive : bool
        False: fixed steps of ``first_step`` (last one shortened), no error control (for order
        studies).
    attempt : callable, optional
        A compiled replacement of one step attempt (the LU, the stages, the error norm and, if
        accepted, f at the new point), for speed: ``attempt(t, h, y, f0, J, ft, tab, rtol,
        atol, K, y_new, f_new) -> err`` with ``ft`` None for an autonomous problem, ``tab``
        the :class:`RosenbrockTableau`, ``rtol``/``atol`` (n,) arrays, and ``K`` (s, n),
        ``y_new``, ``f_new`` (n,) output buffers (``y_new``, ``f_new`` written when err <= 1;
        err = inf for a singular matrix or non-finite values, those of ``y_new`` and
        ``f_new`` included, real or imaginary part). It must compute what this
        function does (``astpe_mdao.vehicle.combustor_kernels.rosenbrock_attempt`` does, for
        the combustor). Requires ``adaptive``.

    Returns
    -------
    StiffResult

    Raises
    ------
    ConvergenceError
        Step-size underflow (repeated rejections, non-finite f or singular iteration matrix),
        ``max_steps`` exceeded, or non-finite ``fun(t0, y0)``; the message names t and the step
        size.
    ValueError
        Invalid arguments.
    """
    tab = TABLEAUX.get(method)
    if tab is None:
        raise ValueError(f"method must be one of {sorted(TABLEAUX)}, got {method!r}")
    t0, t_end = t_span
    if np.imag(t0) != 0.0:
        raise ValueError(f"t0 must be real, got {t0!r}")
    t0 = float(np.real(t0))
    t_end_c = t_end
    t_end = float(np.real(t_end))
    if not t_end > t0:
        raise ValueError(f"t_span must be increasing, got ({t0}, {t_end})")
    y = np.array(y0, dtype=complex if np.iscomplexobj(y0) else float)
    if y.ndim != 1:
        raise ValueError(f"y0 must be one-dimensional, got shape {y.shape}")
    n = y.size
    rtol = np.asarray(rtol, float)
    atol = np.asarray(atol, float)
    if np.any(rtol <= 0) or np.any(atol < 0):
        raise ValueError(f"need rtol > 0 and atol >= 0, got rtol={rtol}, atol={atol}")
    if not max_step > 0:
        raise ValueError(f"max_step must be positive, got {max_step}")
    if not adaptive and not (first_step is not None and first_step > 0):
        raise ValueError("adaptive=False needs a positive first_step")
    # a complex run if anything carries an imaginary part, including parameters that fun or jac
    # close over (detected from their values at t0)
    with np.errstate(all="ignore"):
        f0 = np.asarray(fun(t0, y))
        J0 = np.asarray(jac(t0, y))
    cplx = any(np.iscomplexobj(v) for v in (y, f0, J0, t_end_c)) or (
        t_eval is not None and np.iscomplexobj(t_eval))
    dtype = complex if cplx else float
    y = y.astype(dtype)
    f0 = f0.astype(dtype)
    if f0.shape != (n,) or J0.shape != (n, n):
        raise ValueError(f"fun must return shape ({n},) and jac ({n}, {n}); got {f0.shape} and "
                         f"{J0.shape}")
    getrf, getrs = (zgetrf, zgetrs) if cplx else (dgetrf, dgetrs)

    # events
    if events is None:
        events = []
    elif callable(events):
        events = [events]
    terminal = [bool(getattr(ev, "terminal", False)) for ev in events]
    direction = [float(getattr(ev, "direction", 0.0)) for ev in events]
    t_events = [[] for _ in events]
    y_events = [[] for _ in events]

    # t_eval
    if t_eval is not None:
        t_eval = np.asarray(t_eval)
        te_r = np.real(t_eval).astype(float)
        if t_eval.ndim != 1 or np.any(np.diff(te_r) < 0):
            raise ValueError("t_eval must be a one-dimensional array ascending in real part")
        if te_r.size and (te_r[0] < t0 or te_r[-1] > t_end):
            raise ValueError(f"t_eval must lie within t_span ({t0}, {t_end})")
        i_eval = 0
        t_out, y_out = [], []
        while i_eval < te_r.size and te_r[i_eval] == t0:
            t_out.append(t_eval[i_eval])
            y_out.append(y.copy())
            i_eval += 1
    else:
        t_out, y_out = [t0], [y.copy()]

    nfev, njev, nlu, nacc, nrej = 1, 0, 0, 0, 0  # fun(t0, y0) above
    t = t0
    with np.errstate(all="ignore"):
        if not np.all(np.isfinite(f0)):
            raise ConvergenceError(f"stiff solver: f(t={t:.6g}, y0) is not finite")
        g_old = [float(np.real(ev(t, y))) for ev in events]

        span = t_end - t0
        if first_step is not None:
            h = float(first_step)
        else:
            yr, fr = y.real, f0.real
            sc = atol + rtol * np.abs(yr)
            d0 = math.sqrt(float(np.mean((yr / sc) ** 2)))
            d1 = math.sqrt(float(np.mean((fr / sc) ** 2)))
            h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
            h0 = min(h0, span, max_step)
            f1 = np.asarray(fun(t + h0, yr + h0 * fr)).real
            nfev += 1
            d2 = math.sqrt(float(np.mean(((f1 - fr) / sc) ** 2))) / h0
            dm = max(d1, d2)
            if not math.isfinite(dm):
                h1 = h0
            elif dm <= 1e-15:
                h1 = max(1e-6, h0 * 1e-3)
            else:
                h1 = (0.01 / dm) ** (1.0 / (tab.order + 1))
            h = min(100 * h0, h1)
        h = min(h, max_step, span)

        s = tab.s
        ac = np.stack([tab.a, tab.c])  # row 1 is rescaled by 1/h for every attempt
        ac_rows = [ac[:, i, :i] for i in range(s)]
        alpha, gam_i, new_f, gamma = tab.alpha, tab.gamma_i, tab.new_f, tab.gamma
        m_w, e_w, c_tab, dense_w = tab.m, tab.e, tab.c, tab.dense
        # stiffly accurate (RODAS): y_n+1 is the last stage argument plus k_s, err = k_s
        stiffly = (new_f[-1] and np.array_equal(m_w[:-1], tab.a[-1, :-1]) and m_w[-1] == 1.0
                   and np.array_equal(e_w, np.eye(s)[-1]))
        inv_q = 1.0 / tab.q
        eye = np.eye(n, dtype=dtype)
        eye_r = np.eye(n)
        K = np.empty((s, n), dtype)
        rows = [K[i] for i in range(s)]
        k_heads = [K[:i] for i in range(s)]
        nonaut = not autonomous
        ft = None
        if attempt is not None:
            if not adaptive:
                raise ValueError("attempt needs adaptive=True")
            rt_v = np.ascontiguousarray(np.broadcast_to(rtol, (n,)), dtype=float)
            at_v = np.ascontiguousarray(np.broadcast_to(atol, (n,)), dtype=float)
            yn_buf = np.empty(n, dtype)
            fn_buf = np.empty(n, dtype)
        h_acc = err_acc = None
        reject = False
        inplace = None
        status, message = 0, "reached the end of t_span"
        y_new = f_new = None
        dot, isfinite, sqrt, add_reduce = np.dot, np.isfinite, math.sqrt, np.add.reduce

        while True:
            # derivative information at (t, y): one Jacobian per accepted step
            if J0 is not None:
                J, J0 = J0, None
            else:
                J = jac(t, y)
            njev += 1
            if nonaut:
                if dfdt is not None:
                    ft = np.asarray(dfdt(t, y))
                else:
                    dlt = math.sqrt(_EPS) * max(abs(t), span)
                    if t + dlt > t_end:  # never evaluate f beyond t_end
                        dlt = -dlt
                    ft = (np.asarray(fun(t + dlt, y)) - f0) / dlt
                    nfev += 1
            if attempt is None:
                ayr = np.abs(y.real)
            while True:  # until accepted
                if nacc + nrej >= max_steps:
                    raise ConvergenceError(
                        f"stiff solver: max_steps={max_steps} exceeded at t={t:.6g} "
                        f"(step h={h:.3g}, t_end={t_end:.6g})")
                last = t + h >= t_end - 4 * _EPS * abs(t_end)
                if last:
                    h = t_end - t
                if h <= 16 * _EPS * abs(t) or h < 1e-300:
                    raise ConvergenceError(
                        f"stiff solver: step size underflow at t={t:.10g} (step h={h:.3g}); "
                        "repeated error-test failures, non-finite f or singular matrix")
                if attempt is not None:
                    err = attempt(t, h, y, f0, J, ft, tab, rt_v, at_v, K, yn_buf, fn_buf)
                    nlu += 1
                    nfev += s - 1
                    ok = math.isfinite(err)  # (attempt checks y_new and f_new itself)
                    if ok and err <= 1.0:
                        y_new, f_new = yn_buf.copy(), fn_buf.copy()
                        nfev += 1
                else:
                    # G^T = I/(h gamma) - J^T in C order, i.e. G in Fortran order (no copy in
                    # getrf). A real Jacobian in a complex run (the caller evaluates it at the
                    # real state): factor G in real arithmetic and solve the real and imaginary
                    # parts with the same real LU, so the real part follows the real run's
                    # arithmetic exactly (a complex LU rounds differently, which in very stiff
                    # problems changes the step sequence).
                    split = cplx and np.isrealobj(J)
                    Gt = (eye_r if split else eye) * (1.0 / (h * gamma))
                    Gt -= J.T
                    lu, piv, info = (dgetrf if split else getrf)(Gt.T, overwrite_a=True)
                    nlu += 1
                    ok = info == 0
                    if ok:
                        ac[1] = c_tab * (1.0 / h)
                        for i in range(s):
                            ki = rows[i]
                            if i == 0:
                                fi = f0
                                ki[:] = f0
                            else:
                                r2 = dot(ac_rows[i], k_heads[i])  # [a_i. k, c_i. k / h]
                                if new_f[i]:
                                    arg = y + r2[0]
                                    fi = fun(t + alpha[i] * h, arg)
                                    nfev += 1
                                np.add(r2[1], fi, out=ki)
                            if ft is not None and gam_i[i] != 0.0:
                                ki += (h * gam_i[i]) * ft
                            if split:
                                xr = dgetrs(lu, piv, np.column_stack((ki.real, ki.imag)))[0]
                                x = xr[:, 0] + 1j * xr[:, 1]
                            else:
                                x = getrs(lu, piv, ki, overwrite_b=True)[0]
                            if inplace is None:
                                inplace = np.shares_memory(x, K)
                            if not inplace:
                                ki[:] = x
                        if stiffly:
                            y_new = arg + rows[-1]
                            ev_ = rows[-1]
                        else:
                            y_new = y + dot(m_w, K)
                            ev_ = dot(e_w, K)
                        if adaptive:
                            sc = np.maximum(ayr, np.abs(y_new.real))
                            sc *= rtol
                            sc += atol
                            v = ev_.real / sc
                            err = sqrt(float(dot(v, v)) / n)
                            ok = math.isfinite(err)
                        else:
                            err = 0.0
                if ok and err <= 1.0 and attempt is None:
                    f_new = np.asarray(fun(t + h, y_new), dtype=dtype)
                    nfev += 1
                    ok = bool(isfinite(add_reduce(f_new) + add_reduce(y_new)))
                if not ok:  # singular matrix or non-finite values: cut the step hard
                    nrej += 1
                    reject = True
                    if not adaptive:
                        raise ConvergenceError(
                            f"stiff solver: non-finite solution or singular matrix at t={t:.6g} "
                            f"(fixed step h={h:.3g})")
                    h *= 0.25
                    continue
                if not adaptive:
                    h_next = h
                    break
                # h_new = h / fac, fac in [1/6, 5] (rodas.f: FAC1 = 0.2, FAC2 = 6, SAFE = 0.9)
                fac = (err if err > 1e-10 else 1e-10) ** inv_q / 0.9
                fac = 5.0 if fac > 5.0 else (_SIXTH if fac < _SIXTH else fac)
                if err <= 1.0:
                    if h_acc is not None:  # Gustafsson's predictive controller
                        fgus = (h_acc / h) * (err * err / err_acc) ** inv_q / 0.9
                        fgus = 5.0 if fgus > 5.0 else (_SIXTH if fgus < _SIXTH else fgus)
                        if fgus > fac:
                            fac = fgus
                    h_acc = h
                    err_acc = err if err > 1e-2 else 1e-2
                    h_next = h / fac
                    if reject and h_next > h:
                        h_next = h
                    reject = False
                    break
                nrej += 1
                h = h * 0.1 if nacc == 0 else h / fac
                reject = True

            # accepted step [t, t + h]
            nacc += 1
            t_new = t_end if last else t + h
            t_stop = None
            dcoef = None
            if events:
                g_new = []
                for k, ev in enumerate(events):
                    gk = float(np.real(ev(t_new, y_new)))
                    g_new.append(gk)
                    ga = g_old[k]
                    crosses = (ga < 0.0 <= gk) or (ga > 0.0 >= gk)
                    if not crosses or ga == 0.0 or (direction[k] > 0 and gk < ga) or (
                            direction[k] < 0 and gk > ga):
                        continue  # (a zero at the step start was reported with the last step)
                    if dcoef is None:
                        dcoef = dot(dense_w, K)
                    yr0, yr1, dr = y.real, y_new.real, dcoef.real

                    def phi(tt, ev=ev, tn=t, hh=h, yr0=yr0, yr1=yr1, dr=dr):
                        return float(np.real(ev(tt, _dense(tt, tn, hh, yr0, yr1, dr))))

                    xtol = 4 * _EPS * max(abs(t), abs(t_new)) + 1e-14 * h
                    tr = _illinois(phi, t, t_new, ga, gk, xtol)
                    te = tr
                    if cplx:  # implicit-function correction, see module docstring
                        gc = ev(tr, _dense(tr, t, h, y, y_new, dcoef))
                        lo, hi = max(tr - 1e-6 * h, t), min(tr + 1e-6 * h, t_new)
                        dg = (phi(hi) - phi(lo)) / (hi - lo)
                        if dg == 0.0:
                            raise ConvergenceError(
                                f"stiff solver: event {k} at t={tr:.10g} has dg/dt = 0; its "
                                "location has no derivative")
                        te = tr - 1j * (np.imag(gc) / dg)
                    ye = _dense(te, t, h, y, y_new, dcoef)
                    t_events[k].append(te)
                    y_events[k].append(ye)
                    if terminal[k] and (t_stop is None or tr < np.real(t_stop[0])):
                        t_stop = (te, ye)
                g_old = g_new
            if t_stop is not None:
                # keep only events at or before the terminal one
                for k in range(len(events)):
                    while t_events[k] and np.real(t_events[k][-1]) > np.real(t_stop[0]):
                        t_events[k].pop()
                        y_events[k].pop()
            t_hi = np.real(t_stop[0]) if t_stop is not None else t_new
            if t_eval is not None:
                j0 = i_eval
                while i_eval < te_r.size and te_r[i_eval] <= t_hi:
                    i_eval += 1
                if i_eval > j0:
                    if dcoef is None:
                        dcoef = dot(dense_w, K)
                    tt = t_eval[j0:i_eval]
                    yy = _dense(tt, t, h, y, y_new, dcoef)
                    if last and t_stop is None:  # exact end point (+ f dt for a complex t_end)
                        at_end = te_r[j0:i_eval] == t_end
                        yy[at_end] = y_new + (tt[at_end, None] - t_end) * f_new
                    t_out.extend(tt)
                    y_out.extend(yy)
            if t_stop is not None:
                if t_eval is None:
                    t_out.append(t_stop[0])
                    y_out.append(t_stop[1])
                status, message = 1, "a terminal event occurred"
                break
            if t_eval is None:
                t_out.append(t_end_c if last else t_new)
                y_out.append(y_new + (t_end_c - t_end) * f_new if last and cplx else y_new)
            t, y, f0 = t_new, y_new, f_new
            if last:
                break
            h = h_next if h_next < max_step else max_step

    events_t = [np.array(v, dtype=dtype) for v in t_events]
    events_y = [np.array(v, dtype=dtype).reshape(-1, n) for v in y_events]
    return StiffResult(
        t=np.array(t_out, dtype=dtype), y=np.array(y_out, dtype=dtype).reshape(-1, n).T,
        t_events=events_t, y_events=events_y, status=status, message=message,
        n_fev=nfev, n_jev=njev, n_lu=nlu, n_steps=nacc, n_rejected=nrej, method=tab.name)
