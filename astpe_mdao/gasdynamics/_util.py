"""Input handling shared by the gas-dynamics modules (complex-step aware, DESIGN.md section 4)."""

import numpy as np

from astpe_mdao.numerics.csmath import result_dtype


def prep(*args):
    """Broadcast the arguments to a common shape and a common dtype (``complex`` if any is).

    Returns 1-D-or-more float/complex arrays (copies, writable) and the broadcast shape.
    """
    dtype = result_dtype(*args)
    arrs = np.broadcast_arrays(*[np.asarray(a, dtype=dtype) for a in args])
    return [np.array(a) for a in arrs]


def out(x):
    """Return a 0-d result as a numpy scalar, leave arrays alone."""
    x = np.asarray(x)
    return x[()] if x.ndim == 0 else x


def first_index(mask):
    """Flat index of the first True in ``mask``."""
    return int(np.flatnonzero(np.ravel(mask))[0])
