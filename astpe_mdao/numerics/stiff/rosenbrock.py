"""The Rosenbrock step of :func:`~astpe_mdao.numerics.stiff.solve_stiff`: stages, error, control.

One :class:`RosenbrockStepper` per solve holds the tableau's arrays, the stage buffers and the
controller's memory, so that a step costs no Python objects beyond the arithmetic's arrays.
Formulas, error norm and step-size rules: the package docstring.
"""

import math

import numpy as np
from scipy.linalg.lapack import dgetrf, dgetrs, zgetrf, zgetrs

from astpe_mdao.errors import ConvergenceError
from astpe_mdao.numerics.stiff.common import _EPS

_SIXTH = 1.0 / 6.0
_dot, _isfinite, _sqrt, _add_reduce = np.dot, np.isfinite, math.sqrt, np.add.reduce


class RosenbrockStepper:
    """Step attempts and step-size control of one solve.

    Parameters
    ----------
    tab : RosenbrockTableau
    fun, jac, dfdt, attempt : callables (``dfdt``, ``attempt`` may be None)
        As for :func:`~astpe_mdao.numerics.stiff.solve_stiff`.
    n : int
        Size of the state.
    cplx : bool
        A complex run (complex stages and LU).
    rtol, atol : float or (n,) arrays
    span, t_end : float
        Length and (real) end of the integration interval.
    autonomous, adaptive : bool
    max_steps : int
    J0 : (n, n) array
        The Jacobian at the initial point (already evaluated).

    Attributes
    ----------
    nfev, njev, nlu, nacc, nrej : int
        Counts of ``fun`` (here: f_t differences, stages and the new points), ``jac``, LU
        factorisations, accepted and rejected steps. The caller adds its own ``fun`` calls.
    """

    def __init__(self, tab, fun, jac, dfdt, attempt, n, cplx, rtol, atol, span, t_end, *,
                 autonomous, adaptive, max_steps, J0):
        s = tab.s
        dtype = complex if cplx else float
        self.tab, self.fun, self.jac, self.dfdt, self.attempt = tab, fun, jac, dfdt, attempt
        self.n, self.s, self.cplx, self.dtype = n, s, cplx, dtype
        self.rtol, self.atol, self.span, self.t_end = rtol, atol, span, t_end
        self.nonaut, self.adaptive, self.max_steps = not autonomous, adaptive, max_steps
        self.getrf, self.getrs = (zgetrf, zgetrs) if cplx else (dgetrf, dgetrs)
        self.ac = np.stack([tab.a, tab.c])  # row 1 is rescaled by 1/h for every attempt
        self.ac_rows = [self.ac[:, i, :i] for i in range(s)]
        # stiffly accurate (RODAS): y_n+1 is the last stage argument plus k_s, err = k_s
        self.stiffly = (tab.new_f[-1] and np.array_equal(tab.m[:-1], tab.a[-1, :-1])
                        and tab.m[-1] == 1.0 and np.array_equal(tab.e, np.eye(s)[-1]))
        self.inv_q = 1.0 / tab.q
        self.eye = np.eye(n, dtype=dtype)
        self.eye_r = np.eye(n)
        self.K = np.empty((s, n), dtype)
        self.rows = [self.K[i] for i in range(s)]
        self.k_heads = [self.K[:i] for i in range(s)]
        if attempt is not None:
            if not adaptive:
                raise ValueError("attempt needs adaptive=True")
            self.rt_v = np.ascontiguousarray(np.broadcast_to(rtol, (n,)), dtype=float)
            self.at_v = np.ascontiguousarray(np.broadcast_to(atol, (n,)), dtype=float)
            self.yn_buf = np.empty(n, dtype)
            self.fn_buf = np.empty(n, dtype)
        self.h_acc = self.err_acc = None
        self.reject = False
        self.inplace = None
        self.y_new = self.f_new = None
        self.dcoef = None
        self.J0 = J0
        self.nfev = self.njev = self.nlu = self.nacc = self.nrej = 0

    def derivatives(self, t, y, f0):
        """Jacobian and f_t at (t, y) (f_t None for an autonomous problem), once per step."""
        if self.J0 is not None:
            J, self.J0 = self.J0, None
        else:
            J = self.jac(t, y)
        self.njev += 1
        ft = None
        if self.nonaut:
            if self.dfdt is not None:
                ft = np.asarray(self.dfdt(t, y))
            else:
                dlt = math.sqrt(_EPS) * max(abs(t), self.span)
                if t + dlt > self.t_end:  # never evaluate f beyond t_end
                    dlt = -dlt
                ft = (np.asarray(self.fun(t + dlt, y)) - f0) / dlt
                self.nfev += 1
        return J, ft

    def dense_coef(self):
        """The (2, n) dense-output coefficients of the step accepted last (computed once)."""
        if self.dcoef is None:
            self.dcoef = _dot(self.tab.dense, self.K)
        return self.dcoef

    def step(self, t, h, y, f0, J, ft):
        """Attempt steps from (t, y) with ``h`` first until one is accepted.

        Returns
        -------
        h, h_next : float
            The accepted step and the proposed next one (before ``max_step``).
        last : bool
            The step ends at ``t_end``.
        y_new, f_new : (n,) arrays
            The state and f at the step's end.
        """
        self.dcoef = None
        compiled = self.attempt is not None
        ayr = None if compiled else np.abs(y.real)
        t_end, adaptive, max_steps = self.t_end, self.adaptive, self.max_steps
        while True:  # until accepted
            if self.nacc + self.nrej >= max_steps:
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
            if compiled:
                ok, err = self._attempt_compiled(t, h, y, f0, J, ft)
            else:
                ok, err = self._attempt(t, h, y, f0, J, ft, ayr)
            if not ok:  # singular matrix or non-finite values: cut the step hard
                self.nrej += 1
                self.reject = True
                if not adaptive:
                    raise ConvergenceError(
                        f"stiff solver: non-finite solution or singular matrix at t={t:.6g} "
                        f"(fixed step h={h:.3g})")
                h *= 0.25
                continue
            if not adaptive:
                self.nacc += 1
                return h, h, last, self.y_new, self.f_new
            accepted, h_new = self._control(h, err)
            if accepted:
                self.nacc += 1
                return h, h_new, last, self.y_new, self.f_new
            h = h_new

    def _control(self, h, err):
        """Step-size control after an attempt with error norm ``err``: (accepted, new step).

        h_new = h / fac, fac in [1/6, 5] (rodas.f: FAC1 = 0.2, FAC2 = 6, SAFE = 0.9), with
        Gustafsson's predictive controller after an accepted step and no increase right after a
        rejection; the first step is cut by 10 when rejected.
        """
        inv_q = self.inv_q
        fac = (err if err > 1e-10 else 1e-10) ** inv_q / 0.9
        fac = 5.0 if fac > 5.0 else (_SIXTH if fac < _SIXTH else fac)
        if err <= 1.0:
            if self.h_acc is not None:  # Gustafsson's predictive controller
                fgus = (self.h_acc / h) * (err * err / self.err_acc) ** inv_q / 0.9
                fgus = 5.0 if fgus > 5.0 else (_SIXTH if fgus < _SIXTH else fgus)
                if fgus > fac:
                    fac = fgus
            self.h_acc = h
            self.err_acc = err if err > 1e-2 else 1e-2
            h_next = h / fac
            if self.reject and h_next > h:
                h_next = h
            self.reject = False
            return True, h_next
        self.nrej += 1
        self.reject = True
        return False, (h * 0.1 if self.nacc == 0 else h / fac)

    def _attempt_compiled(self, t, h, y, f0, J, ft):
        """One attempt by the caller's compiled ``attempt``: (ok, err); sets y_new, f_new."""
        err = self.attempt(t, h, y, f0, J, ft, self.tab, self.rt_v, self.at_v, self.K,
                           self.yn_buf, self.fn_buf)
        self.nlu += 1
        self.nfev += self.s - 1
        ok = math.isfinite(err)  # (attempt checks y_new and f_new itself)
        if ok and err <= 1.0:
            self.y_new, self.f_new = self.yn_buf.copy(), self.fn_buf.copy()
            self.nfev += 1
        return ok, err

    def _attempt(self, t, h, y, f0, J, ft, ayr):
        """One attempt in numpy/LAPACK: (ok, err); sets y_new and, if accepted, f_new.

        ``ayr`` is ``|Re y|`` (for the error scale).
        """
        # G^T = I/(h gamma) - J^T in C order, i.e. G in Fortran order (no copy in getrf). A
        # real Jacobian in a complex run (the caller evaluates it at the real state): factor G
        # in real arithmetic and solve the real and imaginary parts with the same real LU, so
        # the real part follows the real run's arithmetic exactly (a complex LU rounds
        # differently, which in very stiff problems changes the step sequence).
        split = self.cplx and np.isrealobj(J)
        Gt = (self.eye_r if split else self.eye) * (1.0 / (h * self.tab.gamma))
        Gt -= J.T
        lu, piv, info = (dgetrf if split else self.getrf)(Gt.T, overwrite_a=True)
        self.nlu += 1
        ok = info == 0
        err = None
        if ok:
            y_new, ev_ = self._stages(t, h, y, f0, ft, lu, piv, split)
            self.y_new = y_new
            if self.adaptive:
                sc = np.maximum(ayr, np.abs(y_new.real))
                sc *= self.rtol
                sc += self.atol
                v = ev_.real / sc
                err = _sqrt(float(_dot(v, v)) / self.n)
                ok = math.isfinite(err)
            else:
                err = 0.0
        if ok and err <= 1.0:
            f_new = np.asarray(self.fun(t + h, self.y_new), dtype=self.dtype)
            self.f_new = f_new
            self.nfev += 1
            ok = bool(_isfinite(_add_reduce(f_new) + _add_reduce(self.y_new)))
        return ok, err

    def _stages(self, t, h, y, f0, ft, lu, piv, split):
        """The stages k_i into ``K`` with the LU of G: returns (y_new, error vector)."""
        tab, rows, K = self.tab, self.rows, self.K
        alpha, gam_i, new_f = tab.alpha, tab.gamma_i, tab.new_f
        getrs, fun, ac_rows, k_heads = self.getrs, self.fun, self.ac_rows, self.k_heads
        inplace, nfev = self.inplace, 0
        self.ac[1] = tab.c * (1.0 / h)
        for i in range(self.s):
            ki = rows[i]
            if i == 0:
                fi = f0
                ki[:] = f0
            else:
                r2 = _dot(ac_rows[i], k_heads[i])  # [a_i. k, c_i. k / h]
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
                inplace = self.inplace = np.shares_memory(x, K)
            if not inplace:
                ki[:] = x
        self.nfev += nfev
        if self.stiffly:
            return arg + rows[-1], rows[-1]
        return y + _dot(tab.m, K), _dot(tab.e, K)
