"""Case -> ``om.Problem``: model, driver and recorders (DESIGN.md sections 2 and 6).

:func:`build_problem` turns a validated :class:`~astpe_mdao.case.Case` into a set-up problem whose
recorder writes to a path the caller chooses (never a bare file name, which OpenMDAO would put
under ``<problem>_out/``). :func:`run_case` runs it and returns the summary of DESIGN.md section 6.
"""

import itertools
import math
from pathlib import Path

import numpy as np
import openmdao.api as om

from astpe_mdao.case import INPUTS, unavailable_inputs
from astpe_mdao.constants import G0
from astpe_mdao.model import build_model


class DOEDriver(om.DOEDriver):
    """``om.DOEDriver`` that records whether each point succeeded.

    OpenMDAO 3.45's DOEDriver catches an ``AnalysisError`` and notes it in ``self._metadata``
    but records every case with ``success = 1`` (it does not override
    ``_get_recorder_metadata``), so failed points would look valid in the database. This passes
    the point's own success flag and message to the recorder.
    """

    def _get_recorder_metadata(self, case_name):
        meta = super()._get_recorder_metadata(case_name)
        own = getattr(self, "_metadata", None)
        if own:
            meta["success"] = own["success"]
            meta["msg"] = own["msg"]
        return meta


def _input_values(case):
    """Initial values of the study inputs, SI, from the case (those its model has)."""
    missing = unavailable_inputs(case.data)
    out = {}
    for name, (key, _) in INPUTS[case.study].items():
        if name in missing:
            continue
        node = case.data
        for part in key.split("."):
            node = node[part]
        out[name] = node
    return out


def build_problem(case, recorder_path=None, name=None, hybrid=False, comm=None):
    """Build and set up the problem for ``case``.

    Parameters
    ----------
    case : Case
        A validated case.
    recorder_path : str or Path, optional
        SQLite recorder file; the problem and (if any) driver cases are recorded there.
    name : str, optional
        Problem name (default: the case name).
    hybrid : bool, optional
        Study sem: the paper's hybrid FD/cs combustor partials instead of complex step.
    comm : mpi4py communicator, optional
        Driver type dessqp under MPI: each rank builds its own serial problem
        (``comm=MPI.COMM_SELF``) recording to its own file
        (:func:`astpe_mdao.optimize.runfile.rank_file`), and the driver spreads the population
        over ``comm``.

    Returns
    -------
    om.Problem
        Set up (``force_alloc_complex=True``), initial values set from the case.
    """
    kw = {}
    if comm is not None:
        from mpi4py import MPI

        kw["comm"] = MPI.COMM_SELF
    prob = om.Problem(model=build_model(case, hybrid=hybrid), name=name or case.name,
                      reports=False, **kw)
    drv = case.driver
    if drv.type == "doe":
        names = list(drv.factors)
        levels = [drv.factors[n] for n in names]
        cases = [list(zip(names, combo, strict=True)) for combo in itertools.product(*levels)]
        prob.driver = DOEDriver(om.ListGenerator(cases))
        for n in names:
            prob.model.add_design_var(n)
    elif drv.type in ("optimize", "dessqp"):
        if drv.type == "optimize":
            prob.driver = om.ScipyOptimizeDriver(
                optimizer=drv.optimizer, maxiter=drv.maxiter, tol=drv.tol, disp=False
            )
        else:
            from astpe_mdao.optimize.driver import DESSQPDriver

            prob.driver = DESSQPDriver(
                seed=drv.seed,
                pop_size=drv.pop_size,
                max_generations=drv.max_generations,
                max_evaluations=drv.max_evaluations or None,
                strategy=drv.strategy,
                F=float(drv.F),
                CR=float(drv.CR),
                switch=drv.switch,
                switch_every=drv.switch_every,
                cv_threshold=float(drv.cv_threshold),
                cv_reference=drv.cv_reference,
                cv=drv.cv,
                sqp=drv.sqp,
                sqp_maxiter=drv.sqp_maxiter,
                sqp_ftol=float(drv.sqp_ftol),
                stall_generations=drv.stall_generations or None,
                target=None
                if drv.target is None
                else (-float(drv.target) if drv.maximize else float(drv.target)),
                progress=drv.progress,
                comm=comm,
            )
        for dv in drv.design_vars:
            prob.model.add_design_var(dv["name"], lower=dv["lower"], upper=dv["upper"])
        prob.model.add_objective(drv.objective, scaler=-1.0 if drv.maximize else 1.0)
        for con in drv.constraints:
            prob.model.add_constraint(
                con["name"],
                lower=con.get("lower"),
                upper=con.get("upper"),
                equals=con.get("equals"),
            )
    if recorder_path is not None:
        if comm is not None:
            from astpe_mdao.optimize.runfile import rank_file

            recorder_path = rank_file(recorder_path, comm.rank)
        rec = om.SqliteRecorder(str(Path(recorder_path)))
        prob.add_recorder(rec)
        prob.recording_options["includes"] = ["*"]
        prob.recording_options["record_inputs"] = True
        if drv.type != "none":
            prob.driver.add_recorder(rec)
            # dessqp with record = 'responses': design variables, objective and constraints
            # only (the cost per analysis is measured in docs/optimization.md).
            lean = drv.type == "dessqp" and drv.record == "responses"
            prob.driver.recording_options["includes"] = [] if lean else ["*"]
            prob.driver.recording_options["record_desvars"] = True
            prob.driver.recording_options["record_objectives"] = True
            prob.driver.recording_options["record_constraints"] = True
    prob.setup(force_alloc_complex=True)
    set_case_inputs(prob, case)
    return prob


def set_case_inputs(prob, case):
    """Set every study input of ``prob`` to its value in ``case`` (SI)."""
    for k, v in _input_values(case).items():
        prob.set_val(k, np.asarray(v, dtype=float))


def summary_values(prob):
    """``{name: {"value": v, "units": u}}`` for every promoted output (study inputs included)."""
    values = {}
    for _, meta in prob.model.list_outputs(prom_name=True, units=True, out_stream=None):
        prom = meta["prom_name"]
        if prom not in values:
            values[prom] = {"value": _jsonable(prob.get_val(prom)), "units": meta["units"]}
    return dict(sorted(values.items()))


def _jsonable(v):
    a = np.asarray(v, dtype=float)
    if a.size == 1:
        x = float(a.reshape(-1)[0])
        return x if math.isfinite(x) else None
    return [float(x) if math.isfinite(x) else None for x in a.reshape(-1)]



def control_sweep(prob, deltas):
    """Control-surface effectiveness (AIAA 2010-1122 Figure 13): the model at each deflection.

    Every point is run from the case's own state (the deflection is the only change); the
    increments are against delta = 0. A point whose analysis fails is kept with its reason.

    Returns
    -------
    dict
        ``delta`` [rad] and, per point, ``F_x``, ``F_z``, ``M_y``, ``C_M``, ``hinge_moment``,
        ``dF_x``, ``dF_z``, ``dM_y`` (SI; None where it failed), ``flap_fallback`` and
        ``status``.
    """
    keys = ("F_x", "F_z", "M_y", "C_M", "hinge_moment")
    d0 = float(prob.get_val("delta")[0])
    rows = []
    for d in [0.0, *deltas]:
        prob.set_val("delta", d)
        try:
            prob.run_model()
            row = {k: float(prob.get_val(k)[0]) for k in keys}
            row["flap_fallback"] = bool(prob.get_val("nozzle_flap_fallback")[0] > 0.5)
            row["status"] = "ok"
        except om.AnalysisError as exc:
            row = dict.fromkeys(keys)
            row["flap_fallback"] = None
            row["status"] = f"{type(exc).__name__}: {getattr(exc, 'reason', None) or exc}"
        rows.append(row)
    prob.set_val("delta", d0)
    prob.run_model()
    ref, rows = rows[0], rows[1:]
    out = {"delta": [float(d) for d in deltas]}
    for k in keys:
        out[k] = [r[k] for r in rows]
    for k in ("F_x", "F_z", "M_y"):
        out["d" + k] = [None if r[k] is None or ref[k] is None else r[k] - ref[k] for r in rows]
    out["flap_fallback"] = [r["flap_fallback"] for r in rows]
    out["status"] = [r["status"] for r in rows]
    return out


def trim_check(prob, mass, load_factor=1.0, maxiter=20, tol=1e-6):
    """The alpha and delta that zero the pitching moment and make lift = n_z m g.

    Newton's method on the two equations with the model's own complex-step Jacobian
    (``compute_totals`` of lift and M_y with respect to alpha and delta), steps limited to
    2 deg. A step into a point where the analysis fails (thermal choking, unstart, ...) is
    halved, up to six times; if no feasible step remains, the check stops there and says why.
    Converged when both residuals are below ``tol`` of the weight (and of weight times the body
    length for the moment). The model is left at the case's alpha and delta.

    Besides the trim itself it reports, at the case's point, the control authority
    dM_y/d delta and the moment-reference station at which lift = weight would balance the
    pitching moment with the flap undeflected, x_balance = x_mrp + M_y / F_z(lift = W) (moving
    the reference by dx changes M_y by -dx F_z, F_z down): where the centre of gravity would
    have to be (cf. the ballast of the Hyper-X, AIAA 2010-1122 sec. I).

    Returns
    -------
    dict
        ``status`` ("trimmed" or the reason it did not), ``alpha``, ``delta`` [rad] (the trim,
        or the last feasible iterate), ``iterations``, ``weight``, ``lift``, ``M_y``, ``thrust``,
        ``drag``, ``F_x`` there (N, N*m), ``dM_y_ddelta`` [N*m/rad], ``x_balance`` [m].
    """
    a0, d0 = float(prob.get_val("alpha")[0]), float(prob.get_val("delta")[0])
    weight = load_factor * mass * G0
    length = float(prob.get_val("length")[0])
    prob.run_model()
    J0 = prob.compute_totals(of=["lift", "M_y"], wrt=["alpha", "delta"], return_format="array")
    m_case = float(prob.get_val("M_y")[0])
    x_mrp = float(prob.get_val("x_mrp")[0])
    diag = {"dM_y_ddelta": float(J0[1, 1]), "x_balance": x_mrp + m_case / (-weight),
            "M_y_case": m_case}

    def evaluate(x):
        prob.set_val("alpha", x[0])
        prob.set_val("delta", x[1])
        prob.run_model()
        return np.array([float(prob.get_val("lift")[0]) - weight,
                         float(prob.get_val("M_y")[0])])

    x = np.array([a0, d0])
    r = evaluate(x)
    status = f"not converged in {maxiter} Newton iterations"
    it = 0
    J = J0
    try:
        for it in range(1, maxiter + 1):  # noqa: B007 (reported after the loop)
            if abs(r[0]) <= tol * weight and abs(r[1]) <= tol * weight * length:
                status = "trimmed"
                break
            if it > 1:
                J = prob.compute_totals(of=["lift", "M_y"], wrt=["alpha", "delta"],
                                        return_format="array")
            step = -np.linalg.solve(J, r)
            target = x + step
            if abs(target[0]) > np.radians(15.0) or abs(target[1]) > np.radians(30.0):
                status = (f"no trim within |alpha| <= 15 deg and |delta| <= 30 deg: the "
                          f"linearised trim is at alpha = {np.degrees(target[0]):.2f} deg, "
                          f"delta = {np.degrees(target[1]):.2f} deg")
                break
            step *= min(1.0, np.radians(2.0) / max(np.max(np.abs(step)), 1e-300))
            why = None
            for _ in range(7):
                trial = x + step
                try:
                    r_new = evaluate(trial)
                except om.AnalysisError as exc:
                    why = f"{type(exc).__name__}: {getattr(exc, 'reason', None) or exc}"
                    failed = trial
                    step = 0.5 * step
                    continue
                x, r, why = trial, r_new, None
                break
            if why is not None:
                status = (f"no trim: {why} (at alpha = {np.degrees(failed[0]):.3f} deg, "
                          f"delta = {np.degrees(failed[1]):.3f} deg; the last feasible point "
                          f"lifts {r[0] + weight:.6g} N of the {weight:.6g} N weight)")
                evaluate(x)
                break
    except np.linalg.LinAlgError as exc:
        status = f"no trim: singular trim Jacobian ({exc})"
    out = {"status": status, "alpha": float(x[0]), "delta": float(x[1]), "iterations": it,
           "weight": weight}
    for k in ("lift", "M_y", "thrust", "drag", "F_x"):
        out[k] = float(prob.get_val(k)[0])
    out.update(diag)
    prob.set_val("alpha", a0)
    prob.set_val("delta", d0)
    prob.run_model()
    return out
