"""Timing of the planar MOC nozzle (issue 5): design, truncation, given-wall analysis and SERN.

Run with ``OPENBLAS_NUM_THREADS=1 python benchmarks/nozzle.py``. There is no installable peer
implementation of the planar method of characteristics to time against (the codes in the
literature are Fortran listings, e.g. Zucrow and Hoffman 1977), so this prints our wall times,
best of 5, real and complex step, with the accuracy reached (the exit area ratio against the
isentropic A/A*), so that changes can be compared run to run.
"""

import time

import numpy as np

from astpe_mdao.gasdynamics.isentropic_flow import area_ratio, isentropic
from astpe_mdao.propulsion.nozzle import (
    minimum_length_nozzle,
    sern_flow,
    straight_ramp,
    wall_nozzle_flow,
)


def best_of(f, k=5):
    t = np.inf
    for _ in range(k):
        t0 = time.perf_counter()
        f()
        t = min(t, time.perf_counter() - t0)
    return t


def main():
    print("minimum-length nozzle, M_e = 3, gamma = 1.4")
    print(f"  {'n':>4s} {'real ms':>9s} {'cs ms':>9s} {'A/A* error':>11s}")
    for n in (10, 25, 50, 100):
        tr = best_of(lambda n=n: minimum_length_nozzle(3.0, 1.4, n))
        tc = best_of(lambda n=n: minimum_length_nozzle(3.0 + 1e-30j, 1.4, n))
        err = minimum_length_nozzle(3.0, 1.4, n).area_ratio / area_ratio(3.0) - 1.0
        print(f"  {n:4d} {tr * 1e3:9.2f} {tc * 1e3:9.2f} {err:+11.2e}")
    print("given-wall analysis, straight 10 deg ramp, 8 throat heights")
    for n in (10, 20, 40):
        t = best_of(lambda n=n: wall_nozzle_flow(
            lambda x: (1.0 + np.tan(0.17) * x, np.tan(0.17) + 0.0 * x), 8.0, 1.4, n), 3)
        print(f"  n = {n:3d}: {t * 1e3:8.2f} ms")
    print("SERN, M_c = 2.5, 10 deg ramp, p_ext = 0.2 p_c, cowl 2 h, 6 h long")
    p_ext = 0.2 / isentropic(2.5).p0_p  # over p0
    for n in (10, 20, 40):
        t = best_of(lambda n=n: sern_flow(straight_ramp(0.17), 6.0, 2.5, p_ext, 2.0, n=n), 3)
        tc = best_of(lambda n=n: sern_flow(straight_ramp(0.17), 6.0, 2.5 + 1e-30j, p_ext, 2.0,
                                           n=n), 3)
        print(f"  n = {n:3d}: {t * 1e3:8.2f} ms, complex step {tc * 1e3:8.2f} ms")
    print("SERN, vehicle aftbody: 12 deg ramp with a 3 deg flap, M_c = 2.4, gamma = 1.3, n = 12")
    he, xh, chord, tr, dl = 0.0508, 0.755, 0.25, np.radians(12.0), np.radians(3.0)
    xs = np.array([0.0, xh, xh + chord * np.cos(tr - dl)])
    ys = np.array([he, he + xh * np.tan(tr), he + xh * np.tan(tr) + chord * np.sin(tr - dl)])
    t = best_of(lambda: sern_flow((xs, ys), xs[-1], 2.4, 6e-4, 0.2, 1.3, n=12, height=he))
    tc = best_of(lambda: sern_flow((xs, ys), xs[-1], 2.4 + 1e-30j, 6e-4, 0.2, 1.3, n=12,
                                   height=he))
    print(f"  {t * 1e3:8.2f} ms, complex step {tc * 1e3:8.2f} ms")


if __name__ == "__main__":
    main()
