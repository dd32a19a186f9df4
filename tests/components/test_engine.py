"""Power-on UCDA components (astpe_mdao.components.engine) and the whole ucda group: partials
against central differences, the force bookkeeping, and unstart as a named AnalysisError."""

import numpy as np
import openmdao.api as om
import pytest

from astpe_mdao.case import load_case
from astpe_mdao.problem import build_problem, set_case_inputs


@pytest.fixture(scope="module")
def _prob():
    case = load_case("cases/sem_baseline.toml")
    return build_problem(case), case


@pytest.fixture()
def prob(_prob):
    """The baseline problem at the case's own point (a failed test may leave it elsewhere)."""
    p, case = _prob
    set_case_inputs(p, case)
    p.run_model()
    return p


def _check(prob, comp, rtol=1e-4):
    data = prob.check_partials(includes=[comp], method="fd", form="central", step=1e-6,
                               step_calc="rel_avg", minimum_step=1e-7, out_stream=None)
    worst = 0.0
    for _, sub in data.items():
        for (of, wrt), d in sub.items():
            J = np.asarray(d["J_fwd"])
            fd = np.asarray(d["J_fd"])
            scale = np.max(np.abs(J)) + 1e-12
            err = np.max(np.abs(J - fd)) / scale
            if scale > 1e-10:
                worst = max(worst, err)
                assert err < rtol, f"{comp}: d{of}/d{wrt}: {err:.3g}"
    return worst


@pytest.mark.parametrize("comp", ["ucda.combustor_entry", "ucda.engine_loads", "ucda.forces"])
def test_partials(prob, comp):
    _check(prob, comp)


def test_inlet_partials(prob):
    """The case flies above its shock-on-lip Mach number (6.8): on design the mass capture has
    a kink (full capture above, spillage below), where central differences straddle two
    slopes."""
    _check(prob, "ucda.inlet")


def test_nozzle_partials(prob):
    _check(prob, "ucda.nozzle")


def test_bookkeeping(prob):
    """Totals are the sums of the parts; thrust - drag is the net force along the path; the
    line load integrates to the total normal force."""
    v = {n: float(prob.get_val(n)[0]) for n in (
        "F_x", "F_x_aero", "F_x_inlet", "F_x_engine", "F_x_nozzle", "F_z", "F_z_aero",
        "F_z_inlet", "F_z_nozzle", "M_y", "M_y_aero", "M_y_inlet", "M_y_engine", "M_y_nozzle",
        "thrust", "drag", "net_axial_force", "lift", "alpha")}
    assert v["F_x"] == pytest.approx(v["F_x_aero"] + v["F_x_inlet"] + v["F_x_engine"]
                                     + v["F_x_nozzle"], rel=1e-12)
    assert v["F_z"] == pytest.approx(v["F_z_aero"] + v["F_z_inlet"] + v["F_z_nozzle"], rel=1e-12)
    assert v["M_y"] == pytest.approx(v["M_y_aero"] + v["M_y_inlet"] + v["M_y_engine"]
                                     + v["M_y_nozzle"], rel=1e-12)
    assert v["thrust"] - v["drag"] == pytest.approx(v["net_axial_force"], rel=1e-12)
    a = v["alpha"]
    along = np.cos(a) * v["F_x"] + np.sin(a) * v["F_z"]
    assert v["net_axial_force"] == pytest.approx(along, rel=1e-12)
    ll = prob.get_val("line_load")
    x = prob.get_val("x_nodes")
    trib = np.concatenate([[0.5 * (x[1] - x[0])], 0.5 * (x[2:] - x[:-2]),
                           [0.5 * (x[-1] - x[-2])]])
    assert np.sum(ll * trib) == pytest.approx(-v["F_z"], rel=1e-9)
    # the engine produces thrust and burns: the design point of the case
    assert v["thrust"] > 0.0
    assert v["F_x_nozzle"] > 0.0 and v["F_x_engine"] > 0.0 and v["F_x_inlet"] < 0.0
    assert prob.get_val("combustion_efficiency")[0] > 0.5


def test_total_derivatives_match_central_differences(prob):
    """Complex step through the whole group (combustor included) against central differences
    of the real model, for the trim inputs."""
    of, wrt = ["F_x", "F_z", "M_y"], ["alpha", "delta", "phi", "mach"]
    J = prob.compute_totals(of=of, wrt=wrt)
    steps = {"alpha": 1e-6, "delta": 1e-6, "phi": 1e-6, "mach": 1e-6}
    for w in wrt:
        x0 = prob.get_val(w).copy()
        vals = []
        for s in (1, -1):
            prob.set_val(w, x0 + s * steps[w])
            prob.run_model()
            vals.append({o: float(prob.get_val(o)[0]) for o in of})
        prob.set_val(w, x0)
        prob.run_model()
        for o in of:
            fd = (vals[0][o] - vals[1][o]) / (2 * steps[w])
            cs = float(J[o, w][0, 0])
            # 1e-3: the central difference of the adaptive (rtol 1e-6) combustor solve is
            # noisy at this step; the complex step is not (tests/post/test_sensitivities.py)
            assert cs == pytest.approx(fd, rel=1e-3), (o, w)


def test_thermal_choking_is_a_named_analysis_error(prob):
    from astpe_mdao.propulsion.combustor import ThermalChokeError

    phi = prob.get_val("phi").copy()
    prob.set_val("phi", 0.8)
    with pytest.raises(ThermalChokeError):
        prob.run_model()
    assert issubclass(ThermalChokeError, om.AnalysisError)
    prob.set_val("phi", phi)
    prob.run_model()


def test_generalised_forces_with_modes():
    """n_modes > 0: Q_eta of the whole vehicle is the aero part plus the mode shapes times the
    engine's nodal loads (line loads times tributary lengths)."""
    from astpe_mdao.case import scramjet_spec, sem_params
    from astpe_mdao.components.atmosphere import Atmosphere
    from astpe_mdao.components.ucda import UCDA
    from astpe_mdao.vehicle.geometry import BOUNDS, SEMParams

    case = load_case("cases/sem_baseline.toml")
    p = om.Problem(reports=False)
    ivc = p.model.add_subsystem("design", om.IndepVarComp(), promotes=["*"])
    params = sem_params(case.data["vehicle"])
    for n in SEMParams.names():
        ivc.add_output(n, getattr(params, n), units=BOUNDS[n][2])
    ivc.add_output("altitude", 26000.0, units="m")
    ivc.add_output("phi", 0.4)
    ivc.add_output("mach", 7.0)
    ivc.add_output("x_mrp", 2.5, units="m")
    shapes = np.vstack([np.linspace(-1, 1, 21) ** 2 - 0.3, np.linspace(-1, 1, 21)]) * 1e-2
    ivc.add_output("mode_shape", shapes, units="m")
    p.model.add_subsystem("atmosphere", Atmosphere(num_nodes=1), promotes=["*"])
    p.model.add_subsystem("ucda", UCDA(n_ramps=2, n_modes=2,
                                       combustor_spec=scramjet_spec(case.data["vehicle"])),
                          promotes=["*"])
    p.setup(force_alloc_complex=True)
    p.run_model()
    x = p.get_val("x_nodes")
    trib = np.concatenate([[0.5 * (x[1] - x[0])], 0.5 * (x[2:] - x[:-2]),
                           [0.5 * (x[-1] - x[-2])]])
    engine = (p.get_val("line_load_nozzle") + p.get_val("line_load_inlet")) * trib
    want = p.get_val("Q_eta_aero") + shapes @ engine
    np.testing.assert_allclose(p.get_val("Q_eta"), want, rtol=1e-12)
    assert np.all(np.abs(shapes @ engine) > 1.0)  # the engine's share is not negligible
