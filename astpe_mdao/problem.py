"""Case -> ``om.Problem``: model, driver and recorders (DESIGN.md sections 2 and 6).

:func:`build_problem` turns a validated :class:`~astpe_mdao.case.Case` (its study's group,
``case.definition.build_group``) into a set-up problem whose
recorder writes to a path the caller chooses (never a bare file name, which OpenMDAO would put
under ``<problem>_out/``). :func:`run_case` runs it and returns the summary of DESIGN.md section 6.
"""

import itertools
import math
from pathlib import Path

import numpy as np
import openmdao.api as om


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
    missing = case.definition.unavailable_inputs(case.data)
    out = {}
    for name, (key, _) in case.definition.inputs.items():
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
    model = case.definition.build_group(case, hybrid=hybrid)
    prob = om.Problem(model=model, name=name or case.name, reports=False, **kw)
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
