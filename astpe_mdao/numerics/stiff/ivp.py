"""The driver of :func:`solve_stiff`: checks, the loop over accepted steps, the output.

The method, the step and its control, events and dense output: the package docstring and the
sibling modules :mod:`.rosenbrock`, :mod:`.events`, :mod:`.dense`.
"""

import numpy as np

from astpe_mdao.errors import ConvergenceError
from astpe_mdao.numerics.stiff.common import select_initial_step
from astpe_mdao.numerics.stiff.dense import dense_output
from astpe_mdao.numerics.stiff.events import EventLocator
from astpe_mdao.numerics.stiff.rosenbrock import RosenbrockStepper
from astpe_mdao.numerics.stiff.tableau import TABLEAUX


def solve_stiff(fun, jac, t_span, y0, *, rtol=1e-6, atol=1e-12, first_step=None,
                max_step=np.inf, t_eval=None, events=None, max_steps=100000, method="rodas4",
                dfdt=None, autonomous=False, adaptive=True, attempt=None):
    """Integrate ``y' = fun(t, y)`` over ``t_span`` with a Rosenbrock method (see the package doc).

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
        function does (``astpe_mdao.propulsion.combustor_kernels.rosenbrock_attempt`` does, for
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
    tab, t0, t_end, t_end_c, y, rtol, atol = _check_arguments(
        method, t_span, y0, rtol, atol, max_step, adaptive, first_step)
    n = y.size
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
    locator = EventLocator(events, cplx)
    output = _Output(t_eval, t0, t_end, t_end_c, y, cplx)

    nfev = 1  # fun(t0, y0) above
    t = t0
    with np.errstate(all="ignore"):
        if not np.all(np.isfinite(f0)):
            raise ConvergenceError(f"stiff solver: f(t={t:.6g}, y0) is not finite")
        locator.start(t, y)
        span = t_end - t0
        if first_step is not None:
            h = float(first_step)
        else:
            h, k = select_initial_step(fun, t, y, f0, rtol, atol, span, max_step, tab.order)
            nfev += k
        h = min(h, max_step, span)
        stepper = RosenbrockStepper(tab, fun, jac, dfdt, attempt, n, cplx, rtol, atol, span,
                                    t_end, autonomous=autonomous, adaptive=adaptive,
                                    max_steps=max_steps, J0=J0)
        dense_coef = stepper.dense_coef
        status, message = 0, "reached the end of t_span"
        while True:
            J, ft = stepper.derivatives(t, y, f0)
            h, h_next, last, y_new, f_new = stepper.step(t, h, y, f0, J, ft)
            t_new = t_end if last else t + h
            t_stop = None
            if locator.events:
                t_stop = locator.step(t, h, t_new, y, y_new, dense_coef)
            output.add_step(t, h, t_new, y, y_new, f_new, last, t_stop, dense_coef)
            if t_stop is not None:
                status, message = 1, "a terminal event occurred"
                break
            t, y, f0 = t_new, y_new, f_new
            if last:
                break
            h = h_next if h_next < max_step else max_step

    t_events, y_events = locator.results(dtype, n)
    return StiffResult(
        t=np.array(output.t, dtype=dtype), y=np.array(output.y, dtype=dtype).reshape(-1, n).T,
        t_events=t_events, y_events=y_events, status=status, message=message,
        n_fev=nfev + stepper.nfev, n_jev=stepper.njev, n_lu=stepper.nlu, n_steps=stepper.nacc,
        n_rejected=stepper.nrej, method=tab.name)


def _check_arguments(method, t_span, y0, rtol, atol, max_step, adaptive, first_step):
    """Validated (tableau, t0, Re t_end, t_end, y0 array, rtol, atol) or ValueError."""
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
    rtol = np.asarray(rtol, float)
    atol = np.asarray(atol, float)
    if np.any(rtol <= 0) or np.any(atol < 0):
        raise ValueError(f"need rtol > 0 and atol >= 0, got rtol={rtol}, atol={atol}")
    if not max_step > 0:
        raise ValueError(f"max_step must be positive, got {max_step}")
    if not adaptive and not (first_step is not None and first_step > 0):
        raise ValueError("adaptive=False needs a positive first_step")
    return tab, t0, t_end, t_end_c, y, rtol, atol


class _Output:
    """The solution's output: the accepted step points, or the ``t_eval`` points on the dense
    output (attributes ``t``, ``y``: lists)."""

    def __init__(self, t_eval, t0, t_end, t_end_c, y, cplx):
        self.t_end, self.t_end_c, self.cplx = t_end, t_end_c, cplx
        self.t_eval = self.te_r = None
        if t_eval is None:
            self.t, self.y = [t0], [y.copy()]
            return
        t_eval = np.asarray(t_eval)
        te_r = np.real(t_eval).astype(float)
        if t_eval.ndim != 1 or np.any(np.diff(te_r) < 0):
            raise ValueError("t_eval must be a one-dimensional array ascending in real part")
        if te_r.size and (te_r[0] < t0 or te_r[-1] > t_end):
            raise ValueError(f"t_eval must lie within t_span ({t0}, {t_end})")
        self.t_eval, self.te_r = t_eval, te_r
        self.i_eval = 0
        self.t, self.y = [], []
        while self.i_eval < te_r.size and te_r[self.i_eval] == t0:
            self.t.append(t_eval[self.i_eval])
            self.y.append(y.copy())
            self.i_eval += 1

    def add_step(self, t, h, t_new, y, y_new, f_new, last, t_stop, dense_coef):
        """Output of the accepted step [t, t_new], up to the terminal event ``t_stop`` if any."""
        t_end, t_end_c = self.t_end, self.t_end_c
        if self.t_eval is None:
            if t_stop is not None:
                self.t.append(t_stop[0])
                self.y.append(t_stop[1])
            else:
                self.t.append(t_end_c if last else t_new)
                self.y.append(y_new + (t_end_c - t_end) * f_new if last and self.cplx else y_new)
            return
        t_hi = np.real(t_stop[0]) if t_stop is not None else t_new
        te_r, j0 = self.te_r, self.i_eval
        while self.i_eval < te_r.size and te_r[self.i_eval] <= t_hi:
            self.i_eval += 1
        if self.i_eval > j0:
            tt = self.t_eval[j0:self.i_eval]
            yy = dense_output(tt, t, h, y, y_new, dense_coef())
            if last and t_stop is None:  # exact end point (+ f dt for a complex t_end)
                at_end = te_r[j0:self.i_eval] == t_end
                yy[at_end] = y_new + (tt[at_end, None] - t_end) * f_new
            self.t.extend(tt)
            self.y.extend(yy)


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
