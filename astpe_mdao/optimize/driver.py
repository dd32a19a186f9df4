"""``DESSQPDriver``: the hybrid DE + SQP optimiser of UMDOPT as an OpenMDAO driver.

The driver runs :func:`astpe_mdao.optimize.de.hybrid_minimize` (AIAA 2010-1122 sec. II.C:
differential evolution with SQP local searches switched in every ``switch_every`` generations or
by the coefficient-of-variation rule, SQP called twice with constraint scaling) on the driver's
design variables, objective and constraints, with the gradients of the local search from
OpenMDAO's total derivatives (:meth:`openmdao.core.driver.Driver._compute_totals`).

Conventions
-----------
* Design variables are handled unscaled (model units, :meth:`get_design_var_values` with
  ``driver_scaling=False``); their bounds are the design-variable metadata bounds converted back
  from driver scaling. The objective and the constraints are in driver scaling, so
  ``add_objective(..., scaler=-1)`` maximises.
* Constraints ``lower <= c``, ``c <= upper`` and ``c == equals`` become ``g <= 0`` as
  ``lower - c``, ``c - upper`` and the pair ``c - equals``, ``equals - c``.
* Each analysis of a population member or of an SQP iterate is recorded
  (:meth:`record_iteration` through ``RecordingDebugging``); its iteration coordinate carries
  the phase, generation and rank: ``rank0:DE|gen<k>|r<rank>|<iter>``, ``SQP1``/``SQP2`` for the
  two passes of a local search, ``final`` for the closing analysis. Its ``msg`` is a JSON
  record of the evaluation (:func:`astpe_mdao.optimize.runfile.evaluation_message`) and its
  ``success`` flag is 0 for a failed analysis. A point the SQP gradient needs again after
  another analysis is re-analysed and recorded again; a DE trial equal to the point analysed
  last is not re-run.
* An analysis raising :class:`openmdao.api.AnalysisError` or giving a NaN objective or
  constraint is a failed member (infeasible, infinite fitness) and is counted in
  :attr:`n_failures`; a failure inside a local search ends that search.
* Coupled states: before every analysis the model's output vector (the states of its
  nonlinear solvers, their initial guess) is reset to its value after the last successful
  analysis (before the first one: after setup), so a member that fails or diverges never
  leaves its state for the next one.
* Per-generation statistics and the optimiser's checkpoint go to companion tables of the
  rank-0 recorder file (:mod:`astpe_mdao.optimize.runfile`), so a run killed at any point
  resumes (:attr:`resume`) from its last complete generation without repeating analyses.
* MPI (option ``comm``): every rank runs its own serial problem and the same driver; the
  members of each generation are spread over the ranks (member ``i`` on rank
  ``i mod size``), their outcomes gathered so every rank holds the same population, and each
  local search runs on rank 0 with its record broadcast. Every rank records its own analyses.
* At the end the model is set to the best point and run once more (recorded as ``final``).
  :meth:`run` returns the OpenMDAO failure flag (``True`` when the best point is infeasible);
  the driver's ``result`` (:class:`openmdao.core.driver.DriverResult`) holds ``success`` and
  ``exit_status``, and :attr:`hybrid_result` the :class:`~astpe_mdao.optimize.de.HybridResult`.
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np
import openmdao.api as om
from openmdao.core.driver import Driver, RecordingDebugging

from astpe_mdao.optimize import runfile
from astpe_mdao.optimize.backends import BACKENDS, resolve
from astpe_mdao.optimize.de import (
    CV_DEFINITIONS,
    CV_REFERENCES,
    STRATEGIES,
    SWITCH_RULES,
    hybrid_minimize,
)

#: Options whose values define the run; a resumed run must have the same ones.
RUN_SETTINGS = (
    "seed", "pop_size", "strategy", "F", "CR", "switch", "switch_every", "cv_threshold", "cv",
    "cv_reference",
    "sqp", "sqp_maxiter", "sqp_ftol", "feasibility_tol",
)


def _vector(value, size: int, default: float) -> np.ndarray:
    """Broadcast a metadata scaler/adder/bound (``None`` -> ``default``) to shape (size,)."""
    if value is None:
        return np.full(size, default)
    return np.broadcast_to(np.asarray(value, dtype=float).ravel(), (size,)).copy()


class Resume:
    """What a resumed run continues from (:func:`astpe_mdao.optimize.runfile.read_resume`).

    Parameters
    ----------
    state : dict
        Checkpointed optimiser state.
    cache : dict
        Analyses recorded after the checkpoint, ``x.tobytes() -> outcome``.
    settings : dict
        Settings of the interrupted run.
    next_iteration : int
        First driver iteration number of the resumed run.
    gradients : dict
        Total derivatives computed after the checkpoint, ``x.tobytes() -> jacobian``.
    """

    def __init__(self, state, cache, settings, next_iteration, gradients=None) -> None:
        self.state, self.cache = state, cache
        self.settings, self.next_iteration = settings, next_iteration
        self.gradients = {} if gradients is None else gradients
        self.reused = 0


def resume_problem(prob, path, comm=None) -> Resume:
    """Make a set-up problem continue the interrupted DESSQP run recorded in ``path``.

    Call after ``prob.setup()`` and before ``final_setup``/``run_driver`` (OpenMDAO creates the
    recorder file in ``final_setup``). Every rank reads the checkpoint and the analyses recorded
    after it, moves its own file aside, lets the new recorder create the file and copies the old
    cases back into it (:mod:`astpe_mdao.optimize.runfile`); ``prob.run_driver()`` then goes on
    from the last complete generation.

    Parameters
    ----------
    prob : om.Problem
        Set up, with a :class:`DESSQPDriver` and an ``om.SqliteRecorder`` at
        ``runfile.rank_file(path, rank)``, and the case of the interrupted run.
    path : path-like
        Rank-0 run file of the interrupted run.
    comm : mpi4py communicator, optional
        The driver's communicator under MPI.

    Returns
    -------
    Resume
        Also set as ``prob.driver.resume``.

    Raises
    ------
    ValueError
        ``path`` does not exist or holds no checkpoint.
    """
    rank = 0 if comm is None else comm.rank
    resume = Resume(*runfile.read_resume(path))
    if comm is not None:
        comm.barrier()  # every rank has read every file before any file moves
    mine = runfile.rank_file(path, rank)
    runfile.move_aside(mine)
    if comm is not None:
        comm.barrier()
    prob.final_setup()
    runfile.restore_rows(mine)
    for rec in prob.driver._rec_mgr._recorders:
        if isinstance(rec, om.SqliteRecorder):
            runfile.continue_counter(rec)
    prob.driver.resume = resume
    return resume


class DESSQPDriver(Driver):
    """Hybrid differential evolution + SQP driver (UMDOPT, AIAA 2010-1122 sec. II.C).

    Parameters
    ----------
    **kwargs : dict
        Driver options (see :meth:`_declare_options`).

    Attributes
    ----------
    hybrid_result : HybridResult or None
        Result of the last run.
    n_evaluations, n_failures : int
        Analyses of the last run and failed ones.
    resume : Resume or None
        Set before ``run_driver`` to continue an interrupted run (``astpe optimize --resume``).
    """

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.supports["optimization"] = True
        self.supports["inequality_constraints"] = True
        self.supports["equality_constraints"] = True
        self.supports["two_sided_constraints"] = True
        self.supports["gradients"] = True
        self.supports["integer_design_vars"] = False
        self.supports["multiple_objectives"] = False
        self.supports["linear_constraints"] = False
        self.supports["simultaneous_derivatives"] = False
        self.supports["total_jac_sparsity"] = False
        self.supports._read_only = True
        self.hybrid_result = None
        self.n_evaluations = 0
        self.n_failures = 0
        self.fail = False
        self.resume = None
        self._case_meta = None

    def _declare_options(self) -> None:
        """Declare the options of the hybrid optimiser."""
        opt = self.options
        opt.declare("seed", default=0, types=int, lower=0, desc="Seed of the run.")
        opt.declare("pop_size", default=None, types=int, lower=4, allow_none=True,
                    desc="DE population size (default max(10 d, 20)).")
        opt.declare("max_generations", default=50, types=int, lower=0,
                    desc="Maximum number of DE generations.")
        opt.declare("max_evaluations", default=None, types=int, lower=1, allow_none=True,
                    desc="Stop after the generation or local search reaching this many analyses.")
        opt.declare("strategy", default="rand/1/bin", values=STRATEGIES, desc="DE mutation.")
        opt.declare("F", default=0.7, types=float, lower=0.0, upper=2.0,
                    desc="Differential weight.")
        opt.declare("CR", default=0.9, types=float, lower=0.0, upper=1.0,
                    desc="Crossover probability.")
        opt.declare("switch", default="generations", values=SWITCH_RULES,
                    desc="Local-search switch rule.")
        opt.declare("switch_every", default=10, types=int, lower=1,
                    desc="Generations between local searches (switch = 'generations').")
        opt.declare("cv_threshold", default=1.2, types=float, lower=0.0,
                    desc="CV-ratio threshold (switch = 'cv').")
        opt.declare("cv_reference", default="previous", values=CV_REFERENCES,
                    desc="CV compared with: the previous generation's (paper) or the last "
                    "local search's.")
        opt.declare("cv", default="paper", values=CV_DEFINITIONS,
                    desc="Coefficient-of-variation definition.")
        opt.declare("sqp", default="slsqp", values=BACKENDS,
                    desc="Local optimiser ('auto': the best installed; a named backend that is "
                    "not installed is a ValueError).")
        opt.declare("sqp_maxiter", default=100, types=int, lower=1,
                    desc="Iterations of each SQP pass.")
        opt.declare("sqp_ftol", default=1.0e-10, types=float, lower=0.0,
                    desc="SQP convergence tolerance.")
        opt.declare("feasibility_tol", default=1.0e-8, types=float, lower=0.0,
                    desc="Total violation up to which a point is feasible.")
        opt.declare("stall_generations", default=None, types=int, lower=1, allow_none=True,
                    desc="Stop when the best has not improved for this many generations.")
        opt.declare("target", default=None, types=float, allow_none=True,
                    desc="Stop when a feasible best has a driver-scaled objective <= target.")
        opt.declare("progress", default=True, types=bool,
                    desc="Progress bar on standard error (only when it is a terminal).")
        opt.declare("checkpoint_file", default=None, types=(str, Path), allow_none=True,
                    desc="Run file for the generation table and checkpoints (default: the "
                    "driver's first SqliteRecorder file; none: no checkpoints).")
        opt.declare("comm", default=None, allow_none=True,
                    desc="mpi4py communicator spreading the population over its ranks (each "
                    "with its own serial Problem); None: serial.")

    def _get_name(self) -> str:
        """Name of the driver used in recorded iteration coordinates."""
        return "DESSQP"

    # -- the problem as vectors ----------------------------------------------------------------
    def _layout(self) -> None:
        """Collect design-variable slices, scaling and bounds, and constraint layout."""
        self._dv_meta = []
        lo, hi, i = [], [], 0
        for name, meta in self._designvars.items():
            n = int(meta["size"])
            scaler = _vector(meta.get("total_scaler", meta.get("scaler")), n, 1.0)
            adder = _vector(meta.get("total_adder", meta.get("adder")), n, 0.0)
            lo.append(_vector(meta["lower"], n, -np.inf) / scaler - adder)
            hi.append(_vector(meta["upper"], n, np.inf) / scaler - adder)
            self._dv_meta.append((name, slice(i, i + n), scaler, adder))
            i += n
        self._bounds = np.column_stack([np.concatenate(lo), np.concatenate(hi)])
        if not np.all(np.isfinite(self._bounds)):
            raise ValueError(f"{self.msginfo}: every design variable needs finite lower and upper")
        self._objs_list = list(self._objs)
        if len(self._objs_list) != 1:
            raise ValueError(f"{self.msginfo}: needs exactly one objective")
        self._con_list = [n for n, m in self._cons.items() if not m.get("linear", False)]
        self._con_rows = None

    def _x0(self) -> np.ndarray:
        """Current unscaled design-variable vector."""
        vals = self.get_design_var_values(driver_scaling=False)
        return np.concatenate([np.asarray(vals[n], dtype=float).ravel() for n, *_ in self._dv_meta])

    def _set_x(self, x: np.ndarray) -> None:
        """Set the design variables from the unscaled vector ``x``."""
        for name, sl, scaler, adder in self._dv_meta:
            self._set_design_var(name, (x[sl] + adder) * scaler)

    def _constraint_rows(self) -> list:
        """The ``g <= 0`` blocks of the constraints: ``(name, sign, bound, active)`` each.

        ``g = sign (c - bound)`` where ``active``, ``-1`` elsewhere (an unbounded side of a
        vector constraint): ``c == equals`` gives ``(+1, equals)`` and ``(-1, equals)``,
        ``lower <= c`` gives ``(-1, lower)`` and ``c <= upper`` gives ``(+1, upper)``; a side
        unbounded for every entry gives no block.
        """
        if self._con_rows is not None:
            return self._con_rows
        rows = []
        for name in self._con_list:
            meta = self._cons[name]
            n = int(meta["size"])
            if meta.get("equals") is not None:
                eq = _vector(meta["equals"], n, 0.0)
                rows += [(name, 1.0, eq, np.ones(n, bool)), (name, -1.0, eq, np.ones(n, bool))]
                continue
            for side, sign, default in (("lower", -1.0, -np.inf), ("upper", 1.0, np.inf)):
                bound = _vector(meta.get(side), n, default)
                active = np.abs(bound) < 1e29
                if np.any(active):
                    rows.append((name, sign, np.where(active, bound, 0.0), active))
        self._con_rows = rows
        return rows

    def _response_values(self) -> tuple[float, np.ndarray]:
        """Objective and constraints ``g <= 0`` of the current model state.

        Returns
        -------
        f : float
            Driver-scaled objective.
        g : ndarray
            Constraint values, ``g <= 0`` feasible (unbounded sides omitted).
        """
        f = float(np.asarray(self.get_objective_values()[self._objs_list[0]]).ravel()[0])
        cons = self.get_constraint_values(lintype="nonlinear")
        g = [
            np.where(active, sign * (np.asarray(cons[name], dtype=float).ravel() - bound), -1.0)
            for name, sign, bound, active in self._constraint_rows()
        ]
        return f, (np.concatenate(g) if g else np.empty(0))

    def _jacobian_map(self) -> np.ndarray:
        """Matrix ``M`` with ``dg/dc = M`` (rows of ``g``, columns of the stacked constraints)."""
        sizes = {name: int(self._cons[name]["size"]) for name in self._con_list}
        offsets = dict(zip(sizes, np.cumsum([0, *sizes.values()])[:-1], strict=True))
        ncol = sum(sizes.values())
        blocks = []
        for name, sign, _, active in self._constraint_rows():
            n, col = sizes[name], offsets[name]
            block = np.zeros((n, ncol))
            block[:, col:col + n] = sign * np.diag(active.astype(float))
            blocks.append(block)
        return np.vstack(blocks) if blocks else np.zeros((0, ncol))

    # -- recording --------------------------------------------------------------------------
    def _get_recorder_metadata(self, case_name):
        """Recorder metadata with this analysis' success flag and JSON evaluation record."""
        meta = super()._get_recorder_metadata(case_name)
        own = getattr(self, "_case_meta", None)
        if own is not None:
            meta["success"], meta["msg"] = own
        return meta

    def _run_file(self):
        """The rank-0 run file for checkpoints, or None."""
        if self.options["checkpoint_file"] is not None:
            return Path(self.options["checkpoint_file"])
        for rec in self._rec_mgr._recorders:
            if isinstance(rec, om.SqliteRecorder) and rec.connection is not None:
                return Path(rec._filepath)
        return None

    # -- run ----------------------------------------------------------------------------------
    def run(self) -> bool:
        """Run the hybrid optimiser; return the failure flag (True: best point infeasible).

        Returns
        -------
        bool
            Failure flag, as :meth:`openmdao.core.driver.Driver.run`.
        """
        opt = self.options
        sqp = resolve(opt["sqp"])
        self.result.reset()
        self._layout()
        model = self._problem().model
        comm = opt["comm"]
        rank, size = (0, 1) if comm is None else (comm.rank, comm.size)
        root = rank == 0
        resume = self.resume
        settings = self._settings(sqp, size, resume)
        run_file = self._run_file() if root else None
        if run_file is not None:
            runfile.write_settings(run_file, settings)
        ev = _Evaluator(self, model, comm, resume, run_file)
        ev.bar = self._progress_bar(resume) if root else None
        has_cons = bool(self._con_list)
        try:
            res = hybrid_minimize(
                ev.objective,
                self._bounds,
                constraints=ev.constraints if has_cons else None,
                x0=np.clip(self._x0(), ev.lo, ev.hi),
                seed=opt["seed"],
                pop_size=opt["pop_size"],
                max_generations=opt["max_generations"],
                max_evaluations=opt["max_evaluations"],
                stall_generations=opt["stall_generations"],
                target=opt["target"],
                switch=opt["switch"],
                switch_every=opt["switch_every"],
                cv_threshold=opt["cv_threshold"],
                cv_reference=opt["cv_reference"],
                sqp=sqp,
                sqp_maxiter=opt["sqp_maxiter"],
                sqp_ftol=opt["sqp_ftol"],
                jac=ev.objective_jac,
                constraints_jac=ev.constraints_jac if has_cons else None,
                strategy=opt["strategy"],
                F=opt["F"],
                CR=opt["CR"],
                feasibility_tol=opt["feasibility_tol"],
                failure_exceptions=(om.AnalysisError,),
                cv=opt["cv"],
                phase_callback=ev.phase,
                batch_evaluate=ev.batch,
                collective=ev.collective,
                checkpoint=ev.checkpoint,
                resume=None if resume is None else resume.state,
                generation_callback=ev.progress,
            )
        finally:
            if ev.bar is not None:
                ev.bar.close()
        self.hybrid_result = res
        self.n_evaluations, self.n_failures = res.n_evaluations, res.n_failures
        ev.phase("final", res.n_generations)
        ev.x = None
        try:
            ev.analyse(res.x, need_model=True)
        except om.AnalysisError:
            pass  # the best point failed only if every member failed; reported below
        self.fail = not res.feasible
        self.result.exit_status = "SUCCESS" if res.feasible else "FAIL"
        if resume is not None and comm is not None:
            resume.reused = comm.allreduce(resume.reused)  # every rank served its own members
        reused = "" if resume is None else f", {resume.reused} taken from the interrupted run"
        self.result.message = (
            f"{res.message}; {res.n_evaluations} analyses{reused}, {res.n_failures} failed, "
            f"best {'feasible' if res.feasible else 'infeasible'} (violation {res.violation:g})"
        )
        return self.fail

    def _settings(self, sqp, size, resume) -> dict:
        """The settings defining the run; a resumed run must have its interrupted run's ones
        (ValueError otherwise) and continues its iteration count."""
        opt = self.options
        settings = {k: opt[k] for k in RUN_SETTINGS} | {
            "sqp": sqp,
            "mpi_size": size,
            "bounds": self._bounds.tolist(),
            "design_vars": [name for name, *_ in self._dv_meta],
        }
        if resume is not None:
            changed = [
                k for k in settings if k != "mpi_size" and resume.settings.get(k) != settings[k]
            ]
            if changed:
                raise ValueError(
                    f"{self.msginfo}: cannot resume: "
                    + "; ".join(
                        f"{k} was {resume.settings.get(k)!r}, now {settings[k]!r}" for k in changed
                    )
                    + " (resume with the case of the interrupted run)"
                )
            self.iter_count = resume.next_iteration
        return settings

    def _progress_bar(self, resume):
        """A tqdm bar over the generations when asked for and standard error is a terminal."""
        if not (self.options["progress"] and sys.stderr.isatty()):
            return None
        from tqdm import tqdm

        return tqdm(
            total=self.options["max_generations"] + 1,
            initial=0 if resume is None else int(resume.state["engine"]["generation"]) + 1,
            unit="gen",
            desc="DE+SQP",
            file=sys.stderr,
            dynamic_ncols=True,
        )


class _Evaluator:
    """The analyses of one :meth:`DESSQPDriver.run`: the callbacks of ``hybrid_minimize``.

    Holds what they share: the phase and generation labelling the analyses, the point analysed
    last and its outcome (``x``, ``out``: a repeat is not re-run), the model outputs after the
    last successful analysis (every analysis starts from them), the resumed run's cache, the
    run file and the communicator.

    Parameters
    ----------
    driver : DESSQPDriver
        The driver (its layout done).
    model : openmdao.api.Group
        The problem's model.
    comm : mpi4py communicator or None
    resume : Resume or None
    run_file : Path or None
        Rank 0's run file for gradients and checkpoints.
    """

    def __init__(self, driver, model, comm, resume, run_file) -> None:
        self.driver, self.model, self.comm = driver, model, comm
        self.rank, self.size = (0, 1) if comm is None else (comm.rank, comm.size)
        self.resume, self.run_file = resume, run_file
        self.phase_name, self.gen, self.x, self.out = "DE", 0, None, None
        self.lo, self.hi = driver._bounds[:, 0], driver._bounds[:, 1]
        self.good_outputs = model._outputs.asarray(copy=True)
        self.t_start = time.perf_counter()
        self.jmap = None
        self.bar = None

    def analyse(self, x: np.ndarray, need_model: bool = False):
        """Run the model at ``x`` (recorded); return ``(f, g)`` or raise AnalysisError.

        ``need_model``: the caller needs the model at ``x`` (totals), so a result served
        from a resumed run's file is not enough.
        """
        d, model, resume, rank = self.driver, self.model, self.resume, self.rank
        x = np.asarray(x, dtype=float)
        if self.x is not None and np.array_equal(x, self.x):
            if self.out is None:
                raise om.AnalysisError("analysis failed at this point")
            return self.out
        if resume is not None and not need_model:
            hit = resume.cache.get(x.tobytes())
            if hit is not None:
                resume.reused += 1
                if hit[0] == "failed":
                    raise om.AnalysisError(hit[1])
                return hit[1], hit[2]
        self.x, self.out = x.copy(), None
        # The design variables are outputs too (of the auto-IVC): reset first, then set.
        model._outputs.set_val(self.good_outputs)
        d._set_x(np.clip(x, self.lo, self.hi))
        failed, out = None, None
        coord = f"{self.phase_name}|gen{self.gen}|r{rank}"
        with RecordingDebugging(coord, d.iter_count, d):
            try:
                model.run_solve_nonlinear()
                out = d._response_values()
                if math.isnan(out[0]) or np.any(np.isnan(out[1])):
                    failed = om.AnalysisError("the objective or a constraint is NaN")
            except om.AnalysisError as exc:
                failed = exc
            except BaseException as exc:
                # Interrupted (Ctrl-C, ...): OpenMDAO still records the case on the way
                # out; mark it so that a resume analyses this point again.
                d._case_meta = (False, runfile.evaluation_message(
                    self.phase_name, self.gen, rank, x,
                    reason=f"interrupted: {type(exc).__name__}", interrupted=True,
                ))
                raise
            d._case_meta = (failed is None, self._message(x, out, failed))
        d._case_meta = None
        d.iter_count += 1
        if failed is not None:
            raise failed
        self.good_outputs = model._outputs.asarray(copy=True)
        self.out = out
        return out

    def _message(self, x, out, failed):
        """The JSON evaluation record of an analysis at ``x``."""
        if failed is None:
            return runfile.evaluation_message(
                self.phase_name, self.gen, self.rank, x, out[0], out[1]
            )
        reason = getattr(failed, "reason", None) or str(failed)
        return runfile.evaluation_message(self.phase_name, self.gen, self.rank, x, reason=reason)

    def objective(self, x):
        """Driver-scaled objective at ``x``."""
        return self.analyse(x)[0]

    def constraints(self, x):
        """Constraints ``g <= 0`` at ``x``."""
        return self.analyse(x)[1]

    def objective_jac(self, x):
        """Gradient of the objective w.r.t. the unscaled variables."""
        return self.totals(x)[0][0]

    def constraints_jac(self, x):
        """Jacobian of the constraints ``g`` w.r.t. the unscaled variables."""
        j, m = self.totals(x)
        return m @ j[1:]

    def outcome(self, x):
        """``(f, g)`` of ``x``, or None when its analysis fails."""
        try:
            f, g = self.analyse(x)
        except om.AnalysisError:
            return None
        return f, np.asarray(g, dtype=float)

    def batch(self, points: np.ndarray) -> list:
        """Evaluate a generation, its members spread over the ranks; every rank gets all."""
        comm, rank, size = self.comm, self.rank, self.size
        if comm is None:
            return [self.outcome(x) for x in points]
        mine, error = [], None
        for i, x in enumerate(points):
            if i % size == rank and error is None:
                try:
                    mine.append((i, self.outcome(x)))
                except Exception as exc:  # re-raised on every rank, so none waits forever
                    error = f"rank {rank}, member {i}: {type(exc).__name__}: {exc}"
                    raised = exc
        parts = comm.allgather((mine, error))
        errors = [e for _, e in parts if e is not None]
        if errors:
            if error is not None:
                raise raised
            raise RuntimeError("analysis error on another rank: " + "; ".join(errors))
        merged = [None] * len(points)
        for part, _ in parts:
            for i, o in part:
                merged[i] = o
        return merged

    def collective(self, fn):
        """Run a local search on rank 0 and give its record to every rank."""
        comm, root = self.comm, self.rank == 0
        if comm is None:
            return fn()
        result = None
        if root:
            try:
                result = ("ok", fn())
            except Exception as exc:  # noqa: BLE001 - re-raised on every rank below
                result = ("error", f"{type(exc).__name__}: {exc}")
                err = exc
        result = comm.bcast(result, root=0)
        if result[0] == "error":
            if root:
                raise err
            raise RuntimeError(f"local search failed on rank 0: {result[1]}")
        return result[1]

    def totals(self, x: np.ndarray) -> np.ndarray:
        """Total derivatives of (objective, constraints) w.r.t. the unscaled variables."""
        d, resume = self.driver, self.resume
        x = np.asarray(x, dtype=float)
        if self.jmap is None:
            self.jmap = d._jacobian_map()
        hit = None if resume is None else resume.gradients.get(x.tobytes())
        if hit is not None and (self.x is None or not np.array_equal(x, self.x)):
            resume.reused += 1
            return hit, self.jmap
        self.analyse(x, need_model=True)
        of = d._objs_list + d._con_list
        wrt = [name for name, *_ in d._dv_meta]
        jac = np.atleast_2d(d._compute_totals(of=of, wrt=wrt, return_format="array"))
        scale = np.concatenate([s for *_, s, _ in d._dv_meta])
        jac = jac * scale[None, :]
        if self.run_file is not None:
            runfile.write_gradient(self.run_file, self.gen, x, jac)
        return jac, self.jmap

    def phase(self, name: str, generation: int) -> None:
        """Label the following analyses with the phase and generation."""
        self.phase_name, self.gen = name, generation

    def checkpoint(self, st: dict) -> None:
        """Record the complete generation (rank 0's file)."""
        if self.run_file is not None:
            runfile.write_checkpoint(
                self.run_file, st, st["engine"]["history"][-1],
                time.perf_counter() - self.t_start,
            )

    def progress(self, stats: dict) -> None:
        """Advance the progress bar by one generation."""
        if self.bar is not None:
            self.bar.update(1)
            self.bar.set_postfix(
                evals=stats["n_evaluations"],
                best=f"{stats['best']:.6g}",
                feasible=f"{stats['feasible_fraction']:.0%}",
                refresh=False,
            )
