"""Complex-step-safe elementary functions (DESIGN.md section 4).

Complex-step differentiation (Squire and Trapp, SIAM Review 40(1), 1998; Martins, Sturdza and
Alonso, ACM TOMS 29(3), 2003) evaluates ``f(x + ih)`` with ``h ~ 1e-30`` and reads the derivative
from the imaginary part. Every function here decides branches on the real part and computes on the
complex value, so the imaginary part carries the exact first derivative. They accept and return
numpy arrays (or scalars) of real or complex dtype.
"""

import numpy as np


def real(x):
    """Real part of ``x`` as a float array (for branch decisions only, never for values)."""
    return np.real(x)


def is_complex(*args):
    """True when any argument has a complex dtype."""
    return any(np.iscomplexobj(a) for a in args)


def result_dtype(*args):
    """``complex`` if any argument is complex, else ``float``."""
    return complex if is_complex(*args) else float


def cs_abs(x):
    """Absolute value whose derivative is ``sign(Re x)``; ``np.abs`` would return the modulus."""
    x = np.asarray(x)
    return np.where(np.real(x) < 0.0, -x, x)


def cs_where(cond, a, b):
    """``np.where`` that keeps the dtype of complex operands (``cond`` is decided on reals)."""
    return np.where(cond, a, b)


def cs_max(a, b):
    """Elementwise maximum decided on real parts, returning the complex value that wins."""
    a, b = np.asarray(a), np.asarray(b)
    return np.where(np.real(a) >= np.real(b), a, b)


def cs_min(a, b):
    """Elementwise minimum decided on real parts, returning the complex value that wins."""
    a, b = np.asarray(a), np.asarray(b)
    return np.where(np.real(a) <= np.real(b), a, b)


def cs_arctan2(y, x):
    """Four-quadrant arctangent, complex-step safe.

    ``np.arctan2`` has no complex form. The real part is ``arctan2(Re y, Re x)``; the imaginary
    part is the first-order term ``(Re x Im y - Re y Im x) / (Re x^2 + Re y^2)``, which is exact for
    complex-step perturbations (the second-order remainder is O(h^2) ~ 1e-60).
    """
    y, x = np.asarray(y), np.asarray(x)
    ang = np.arctan2(np.real(y), np.real(x))
    if not is_complex(x, y):
        return ang
    xr, yr = np.real(x), np.real(y)
    return ang + 1j * (xr * np.imag(y) - yr * np.imag(x)) / (xr**2 + yr**2)


def cs_interp(x, xp, fp):
    """Piecewise-linear interpolation, complex-safe in ``x`` and ``fp``; ``xp`` is real, ascending.

    Outside ``[xp[0], xp[-1]]`` the end segments are extended linearly (unlike ``np.interp``, which
    clamps and so has zero derivative there); callers that must not extrapolate check the range.
    """
    x = np.asarray(x)
    xp = np.asarray(xp, dtype=float)
    fp = np.asarray(fp)
    i = np.clip(np.searchsorted(xp, np.real(x), side="right") - 1, 0, len(xp) - 2)
    t = (x - xp[i]) / (xp[i + 1] - xp[i])
    return fp[i] + t * (fp[i + 1] - fp[i])


def complex_step(f, x, h=1e-30):
    """Complex-step derivative of a scalar-to-array function ``f`` at real ``x``: Im f(x+ih)/h."""
    return np.imag(f(np.asarray(x, dtype=float) + 1j * h)) / h


def scalar_root(f, x0, x1, tol=1e-14, maxiter=60):
    """Root of a scalar function by the secant method, complex-step safe.

    The secant method on the real parts (``Re f`` at real iterates) converges the real root;
    then two Newton steps in complex arithmetic with the real slope at the root (a central
    difference of ``Re f``) carry the imaginary part: each step reduces its error by the
    slope's relative error (~1e-8), so two give round-off (Martins, Sturdza and Alonso 2003,
    sec. 4: an iterative solver's complex step converges with the real iteration). A secant in
    complex arithmetic would divide the imaginary parts by the vanishing real difference of
    the last iterates instead.

    Parameters
    ----------
    f : callable
        ``f(x)`` for scalar x, complex-safe (its parameters may carry a perturbation).
    x0, x1 : float
        Two distinct real starting points.
    tol : float
        Convergence tolerance on the real secant step (relative to 1 + |x|).

    Returns
    -------
    scalar
        The root, complex if ``f`` returns complex values.

    Raises
    ------
    ArithmeticError
        If the secant iteration does not converge in ``maxiter`` steps.
    """
    x0, x1 = float(np.real(x0)), float(np.real(x1))
    f0, f1 = float(np.real(f(x0))), float(np.real(f(x1)))
    for _ in range(maxiter):
        if f1 == f0:
            if f1 == 0.0:
                break
            raise ArithmeticError("scalar_root: the secant slope vanished away from a root")
        step = f1 * (x1 - x0) / (f1 - f0)
        x0, f0 = x1, f1
        x1 = x1 - step
        if abs(step) <= tol * (1.0 + abs(x1)):
            break
        f1 = float(np.real(f(x1)))
    else:
        raise ArithmeticError("scalar_root: the secant iteration did not converge")
    v = f(x1)
    if not np.iscomplexobj(v) and not isinstance(v, complex):
        return x1
    d = 1e-6 * (1.0 + abs(x1))
    slope = float(np.real(f(x1 + d)) - np.real(f(x1 - d))) / (2.0 * d)
    x = complex(x1)
    for _ in range(2):
        x = x - v / slope
        v = f(x)
    return x
