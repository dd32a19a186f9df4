"""Dense output of RODAS (Hairer and Wanner 1996, section VI.4, ``rodas.f``), order 3."""

import numpy as np


def dense_output(t, tn, h, y0, y1, d):
    """Dense output on [tn, tn + h] at ``t`` (scalar or (k,) array, may be complex).

    ``y(tn + th h) = (1 - th) y0 + th (y1 + (1 - th) (d[0] + th d[1]))`` with ``th = (t - tn) /
    h``, ``y0``, ``y1`` the states at the step ends and ``d`` the (2, n) array of dense
    coefficients (the tableau's ``dense`` rows times the stages). Returns (n,) for scalar ``t``,
    else (k, n).
    """
    th = (np.asarray(t) - tn) / h
    if th.ndim:
        th = th[:, None]
    th1 = 1.0 - th
    return y0 * th1 + th * (y1 + th1 * (d[0] + th * d[1]))
