"""Shared fixtures."""

from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def sem_base():
    """SEMParams of the baseline case ``cases/sem_aero.toml`` (one source for every test)."""
    from astpe_mdao.case import load_case
    from astpe_mdao.studies.sem_aero import sem_params

    return sem_params(load_case(ROOT / "cases" / "sem_aero.toml").data["vehicle"])


#: Double-precision unit roundoff.
EPS = float(np.finfo(float).eps)


def _fd_step(step, step_calc, minimum_step, x):
    """The smallest step OpenMDAO's finite difference takes on the input value ``x``."""
    if step_calc == "abs":
        return step
    ax = np.abs(np.ravel(x))
    if step_calc in ("rel", "rel_avg"):
        return max(step * float(np.mean(ax)), minimum_step)
    if step_calc == "rel_legacy":
        return max(step * float(np.linalg.norm(ax)), minimum_step)
    return float(np.min(np.maximum(step * ax, minimum_step)))  # rel_element


def check_partials_against_fd(prob, *, rtol, noise=64 * EPS, atol=0.0, includes=None,
                              excludes=None, step=1e-6, step_calc="abs", minimum_step=1e-12):
    """Assert every declared partial of ``prob`` against central finite differences.

    ``prob`` must be set up with ``force_alloc_complex=True`` (the partials under test are
    mostly complex step) and run. Runs ``prob.check_partials(method="fd", form="central")``
    (OpenMDAO's default step 1e-6, absolute, unless given) and asserts, for every component,
    output ``of`` and input ``wrt`` with a declared partial,

        max |J - J_fd|  <=  atol + rtol max |J_fd| + noise max |f| / h,

    naming the component, the pair, the error and the bound when it fails. The bound is the
    error of the central difference itself (the complex-step or analytic ``J`` is exact to
    roundoff):

    * truncation, ``h^2 |f'''| / 6``: with ``f'''`` ~ ``f' / X^2`` for an input that changes
      ``f`` on the scale ``X``, the relative error is ``(h / X)^2 / 6``; ``rtol`` must be above
      it (the default step 1e-6 on inputs of scale X >= 1e-3 in SI units gives <= 2e-7);
    * roundoff, ``noise |f| / h``: the two evaluations each carry a relative error ``noise``
      of ``f``, divided by the ``2 h`` of the difference. The default ``noise`` is 64 units of
      roundoff, the accumulated rounding of a few tens of operations (pure algebra); a solve
      converged to a relative tolerance ``tol`` has ``noise = tol``. ``h`` is the step actually
      taken (``step`` times the input's mean magnitude for ``rel_avg``, at least
      ``minimum_step``).

    So the tolerances follow from the step, the inputs' scales and the outputs' noise, not from
    one machine's measured errors; ``atol`` covers what neither term does (default 0).

    Returns
    -------
    float
        The largest error over its bound (below 1 when the assertion passes).
    """
    data = prob.check_partials(method="fd", form="central", step=step, step_calc=step_calc,
                               minimum_step=minimum_step, compact_print=True, out_stream=None,
                               includes=includes, excludes=excludes)
    worst, checked = 0.0, 0
    for comp, pairs in data.items():
        for (of, wrt), d in pairs.items():
            if "J_fwd" not in d:  # not declared (dependent=False)
                continue
            J, fd = np.asarray(d["J_fwd"]), np.asarray(d["J_fd"])
            f = np.max(np.abs(prob.get_val(f"{comp}.{of}")))
            h = _fd_step(step, step_calc, minimum_step, prob.get_val(f"{comp}.{wrt}"))
            err = float(np.max(np.abs(J - fd)))
            scale = float(np.max(np.abs(fd)))
            bound = atol + rtol * scale + noise * f / h
            rel = err / scale if scale > 0.0 else np.inf
            assert err <= bound, (f"{comp}: d{of}/d{wrt}: abs error {err:.3e}, rel error "
                                  f"{rel:.3e} (|J_fd| {scale:.3e}), bound {bound:.3e}")
            worst = max(worst, err / bound if bound > 0.0 else 0.0)
            checked += 1
    assert checked, "no declared partials checked"
    return worst


@pytest.fixture(scope="session")
def assert_partials():
    """:func:`check_partials_against_fd` (tests/conftest.py): complex-step or analytic
    partials against central differences, with tolerances from the differences' conditioning."""
    return check_partials_against_fd
