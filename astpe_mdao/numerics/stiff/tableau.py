"""Rosenbrock tableaux in the C-form of Hairer and Wanner (HW II eq. (7.4')): RODAS4.

The coefficients are those of Hairer and Wanner, *Solving Ordinary Differential Equations II*,
2nd ed., Springer 1996, section VI.4, Fortran code ``rodas.f`` (METH=1), in the packed row-wise
order of KPP (Sandu et al., Atmos. Environ. 31(20), 1997).
"""

import numpy as np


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
