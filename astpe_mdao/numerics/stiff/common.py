"""Machine constants and the starting step of :func:`~astpe_mdao.numerics.stiff.solve_stiff`."""

import math

import numpy as np

_EPS = np.finfo(float).eps


def select_initial_step(fun, t, y, f0, rtol, atol, span, max_step, order):
    """Starting step of Hairer, Norsett and Wanner, *Solving ODEs I*, section II.4 (real parts).

    Parameters
    ----------
    fun : callable
        Right-hand side ``fun(t, y)``.
    t : float
        Initial time.
    y, f0 : (n,) arrays
        Initial state and ``fun(t, y)`` (real or complex: only the real parts are used).
    rtol, atol : float or (n,) array
        Tolerances.
    span, max_step : float
        Length of the integration interval and the largest step.
    order : int
        Order of the method.

    Returns
    -------
    h : float
        The starting step (before the bound by ``max_step`` and ``span``).
    nfev : int
        Evaluations of ``fun`` made (one).
    """
    yr, fr = y.real, f0.real
    sc = atol + rtol * np.abs(yr)
    d0 = math.sqrt(float(np.mean((yr / sc) ** 2)))
    d1 = math.sqrt(float(np.mean((fr / sc) ** 2)))
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h0 = min(h0, span, max_step)
    f1 = np.asarray(fun(t + h0, yr + h0 * fr)).real
    d2 = math.sqrt(float(np.mean(((f1 - fr) / sc) ** 2))) / h0
    dm = max(d1, d2)
    if not math.isfinite(dm):
        h1 = h0
    elif dm <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / dm) ** (1.0 / (order + 1))
    return min(100 * h0, h1), 1
