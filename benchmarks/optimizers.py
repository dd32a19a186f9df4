"""Success-rate benchmark of the hybrid DE + SQP optimiser against its components and other DEs.

Run with ``OPENBLAS_NUM_THREADS=1 python benchmarks/optimizers.py`` (all problems, all methods,
20 seeds; see ``--help`` for ``--seeds N``, ``--problems a,b``, ``--methods a,b`` and ``--quick``,
a 3-seed smoke run).

Problems (known optima): CEC 2006 g06, g07, g09, g10 (Liang et al. 2006); Rastrigin, Ackley
and Rosenbrock in 10-D (:mod:`astpe_mdao.optimize.problems`); and ``inlet``: the three-ramp
Mach 7 inlet of :mod:`astpe_mdao.propulsion.inlet`, maximise the cowl-plane total-pressure recovery
over the three ramp angles (design variables in degrees, each 2 to 12) subject to the cowl-plane
static temperature ``T_cowl >= T_min``, at flight Mach 7.0 = design Mach 7.0 (shock-on-lip by
construction), altitude 27 km (US Standard Atmosphere 1976), capture height 0.25 m, alpha = 0.
``T_min = 600 K``, the requirement of the demonstration case ``cases/inlet_umdopt.toml``, so the
constraint is active (the recovery falls as the compression grows); the constraint is written
``1 - T_cowl / T_min <= 0``
and the objective is ``-p0_recovery``. The inlet model's physical failures (the package's
``AstpeAnalysisError``: shock detachment, unstart, shock interaction, ...) are failed evaluations
(``failure_exceptions`` of the hybrid; an infeasible point of infinite objective for scipy's and
pymoo's DE; the end of that start for SLSQP). Its "known optimum" ``f*`` is the best end point
of a tight multistart SLSQP (``INLET_STARTS`` uniform random starts, ``ftol=1e-14``) computed at
the start of the run and printed with its ``x``.

Success of a run (the same test for every method, recomputed from the returned point)::

    feasible: max(g(x)) <= 1e-6   and   |f(x) - f*| <= 1e-6 * max(|f*|, 1)

A run counts as a success only if it also stayed within the budget (``evaluations <= BUDGET``;
scipy polishes after the callback's budget stop and can overrun it). Every method stops as soon
as it has succeeded, so "evaluations to success" is the cost of
finding the optimum to that accuracy, reported as the median over the successful seeds.

Counting: one *evaluation* is one analysis of a distinct point ``x`` (objective and constraints
of the same point count once, the way one run of an engineering model gives both). Every method
sees the problem through the same counting wrapper (:class:`Analysis`, an LRU cache of the last
``CACHE`` points): a call of the objective or of the constraints at a point not in the cache
counts one; repeated calls at a cached point are free. Finite-difference gradients are counted
point by point.

Methods (``METHODS``), all with the same per-problem budget of model evaluations (``BUDGET``),
seed ``s`` = 0 .. N-1:

- ``hybrid-gen``/``hybrid-cv``: :func:`hybrid_minimize` with ``switch="generations"`` /
  ``switch="cv"``, ``target = f* + 1e-6 max(|f*|, 1)`` (stops when its best member is feasible,
  total violation <= 1e-8, at or below the target) and ``max_evaluations = BUDGET``; the
  settings are ``HYBRID`` (benchmark default, the same for every problem);
- ``DE``: the same engine with ``switch=None`` (plain DE, same settings and stop);
- ``SLSQP-ms``: :func:`scipy.optimize.minimize` (SLSQP, ``maxiter=200``, ``ftol=1e-10``,
  finite differences) from uniform random starts, one after another, until a start ends at a
  successful point; its count is all evaluations of all starts up to and including that one;
- ``scipy-DE``: :func:`scipy.optimize.differential_evolution` (``popsize=10``, i.e. ``10 d``
  members, Latin hypercube, ``tol=0`` so it runs on, ``polish=False``, constraints as a
  :class:`scipy.optimize.NonlinearConstraint` ``g <= 0``) with a callback that stops it after
  the generation in which its best point succeeds or the budget is spent;
- ``scipy-DE+polish``: the same with scipy's default convergence test (``tol=0.01``) and
  ``polish=True`` (L-BFGS-B, or trust-constr with constraints; scipy polishes also after a
  callback stop) -- the polish evaluations are counted;
- ``pymoo-DE``: pymoo 0.6's :class:`pymoo.algorithms.soo.nonconvex.de.DE`, ``DE/rand/1/bin``,
  ``F = 0.7``, ``CR = 0.9``, the population of ours (``max(10 d, 20)``), pymoo's defaults
  otherwise (random sampling, its polynomial mutation); stopped after the generation in which
  its best point succeeds or the budget is spent. Left out when pymoo is not importable.

The DE-type methods check the stop once per generation, so their counts include the rest of
that generation. The table gives, per problem and method, the success rate, the median (and
the range) of the evaluations to success over the successful seeds, the median evaluations of
all runs, and the wall time. The target line after the table: the hybrid succeeds in >= 95 % of
the seeds on every problem with at most one fifth of the median evaluations of our DE alone
(when DE never succeeds, its median is at least the budget and the budget is used, marked ">").
"""

from __future__ import annotations

import argparse
import math
import sys
import time
import warnings
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np
from scipy.optimize import NonlinearConstraint, differential_evolution, minimize

from astpe_mdao.optimize.de import hybrid_minimize
from astpe_mdao.optimize.problems import PROBLEMS

#: Success tolerances (see the module docstring).
FEAS_TOL = 1.0e-6
REL_TOL = 1.0e-6

#: Evaluation budget per run (every method), by problem. Chosen by the wall-time limit of the
#: default run: our DE engine costs about 0.1 ms of Python per evaluation (the inlet model
#: 2.5 ms), and the baselines that do not succeed spend the whole budget; rastrigin10 and
#: ackley10 get 20000 because the hybrid needs 5000 to 16000 there.
BUDGET = {
    "g06": 10_000,
    "g07": 10_000,
    "g09": 10_000,
    "g10": 10_000,
    "rastrigin10": 20_000,
    "ackley10": 20_000,
    "rosenbrock10": 10_000,
    "inlet": 3_000,
}

#: Hybrid settings of the benchmark (the same for every problem; user-settable in a case file).
#: best/1/bin with a low crossover rate: with the defaults (rand/1/bin, F = 0.7, CR = 0.9) the
#: hybrid fails on rastrigin10 (0/5 seeds within 20000) and ackley10 (2/5); CR = 0.2 alone
#: fixes ackley10, best/1/bin + F = 0.5 + CR = 0.2 fixes both and keeps the rest (20 seeds:
#: rastrigin10 18/20 with switch_every = 10, 10/10 with 5). The CV switch at the paper's 1.2
#: never fires on most g10 runs (the generation-to-generation CV ratio stays below 1.18 for 120
#: generations: 1/20 successes, g07 13/20); 1.05 fires and succeeds on 5/5 of every problem.
HYBRID = {
    "pop_size": None,
    "strategy": "best/1/bin",
    "F": 0.5,
    "CR": 0.2,
    "switch_every": 5,
    "cv_threshold": 1.05,
    "sqp_maxiter": 100,
}

SLSQP_OPTIONS = {"maxiter": 200, "ftol": 1.0e-10}
CACHE = 4096

# -- inlet problem ------------------------------------------------------------------------------
INLET_MACH = 7.0
INLET_ALTITUDE = 27_000.0
INLET_CAPTURE = 0.25
INLET_T_MIN = 600.0  # K, as in cases/inlet_umdopt.toml
INLET_START_RAMPS = (5.5, 5.5, 5.5)  # the case's initial design, for reference
INLET_STARTS = 50


@dataclass
class Bench:
    """A benchmark problem: minimise ``fun`` s.t. ``constraints <= 0`` over ``bounds``."""

    name: str
    fun: object
    constraints: object
    bounds: np.ndarray
    f_star: float
    failures: tuple = ()

    @property
    def dim(self) -> int:
        return int(self.bounds.shape[0])

    @property
    def tol(self) -> float:
        return REL_TOL * max(abs(self.f_star), 1.0)

    def max_g(self, x) -> float:
        if self.constraints is None:
            return 0.0
        return float(np.max(self.constraints(np.asarray(x, dtype=float))))

    def success(self, x) -> bool:
        """The benchmark's success test at ``x`` (not counted as an evaluation)."""
        try:
            return self.max_g(x) <= FEAS_TOL and abs(self.fun(x) - self.f_star) <= self.tol
        except self.failures:
            return False


class Analysis:
    """Counting wrapper: ``objective(x)`` and ``constraints(x)`` share one analysis per point.

    ``n`` is the number of distinct points analysed (LRU cache of ``CACHE`` points). A failure
    of the model (one of ``failures``) is counted and re-raised, or, with ``soft=True``, turned
    into an infinite objective and infinite constraints (for the scipy and pymoo DEs).
    """

    def __init__(self, p: Bench, soft: bool = False) -> None:
        self.p, self.soft, self.n = p, soft, 0
        self.cache: OrderedDict[bytes, tuple] = OrderedDict()

    def _analyse(self, x):
        x = np.asarray(x, dtype=float)
        key = x.tobytes()
        hit = self.cache.get(key)
        if hit is not None:
            self.cache.move_to_end(key)
        else:
            self.n += 1
            try:
                f = float(self.p.fun(x))
                g = None if self.p.constraints is None else np.asarray(self.p.constraints(x), float)
                hit = (f, g, None)
            except self.p.failures as exc:
                hit = (math.inf, None, exc)
            self.cache[key] = hit
            if len(self.cache) > CACHE:
                self.cache.popitem(last=False)
        if hit[2] is not None and not self.soft:
            raise hit[2]
        return hit

    def objective(self, x) -> float:
        return self._analyse(x)[0]

    def constraints(self, x) -> np.ndarray:
        f, g, exc = self._analyse(x)
        if exc is not None:
            return np.full(self.p.n_con, math.inf)
        return g


def _inlet_physics():
    """Freestream at 27 km and the plain-numpy inlet model (no OpenMDAO)."""
    from astpe_mdao.atmosphere import us76
    from astpe_mdao.errors import AstpeAnalysisError
    from astpe_mdao.propulsion.inlet import inlet_flow, inlet_geometry

    state = us76(INLET_ALTITUDE)
    p_inf, T_inf = float(np.real(state.p)), float(np.real(state.T))

    def cowl(deg):
        """Cowl-plane ``(p0_recovery, T_cowl)`` for ramp angles ``deg`` (degrees)."""
        a = np.radians(np.asarray(deg, dtype=float))
        g = inlet_geometry(INLET_MACH, a, INLET_CAPTURE)  # shock-on-lip at design Mach
        f = inlet_flow(INLET_MACH, 0.0, p_inf, T_inf, a, g)  # as InletFlowComp calls it
        return float(np.real(f.p0_recovery)), float(np.real(f.T))

    return cowl, AstpeAnalysisError, p_inf, T_inf


def make_inlet(log=print) -> Bench:
    """The inlet problem with ``f*`` from a tight multistart SLSQP (printed with its ``x``)."""
    cowl, err, p_inf, T_inf = _inlet_physics()
    t_min = INLET_T_MIN
    last = {}

    def both(x):
        key = np.asarray(x, dtype=float).tobytes()
        if key not in last:
            last.clear()
            last[key] = cowl(x)
        return last[key]

    def fun(x):
        return -both(x)[0]

    def cons(x):
        return np.array([1.0 - both(x)[1] / t_min])

    bounds = np.array([[2.0, 12.0]] * 3)
    p = Bench("inlet", fun, cons, bounds, math.nan, failures=(err,))
    p.n_con = 1
    t0 = time.perf_counter()
    rng = np.random.default_rng(12345)
    best = None
    for _ in range(INLET_STARTS):
        x0 = bounds[:, 0] + rng.random(3) * (bounds[:, 1] - bounds[:, 0])
        try:
            r = minimize(
                fun,
                x0,
                method="SLSQP",
                bounds=bounds,
                constraints=[{"type": "ineq", "fun": lambda x: -cons(x)}],
                options={"maxiter": 500, "ftol": 1.0e-14},
            )
            x = np.clip(r.x, bounds[:, 0], bounds[:, 1])
            f, g = fun(x), cons(x)[0]
        except err:
            continue
        if g <= FEAS_TOL and (best is None or f < best[0]):
            best = (f, x, g)
    p.f_star = float(best[0])
    log(
        f"inlet: M = {INLET_MACH} (design M = {INLET_MACH}), h = {INLET_ALTITUDE / 1e3:g} km "
        f"(p = {p_inf:.2f} Pa, T = {T_inf:.3f} K), h_c = {INLET_CAPTURE} m; "
        f"T_min = {t_min:.1f} K\n"
        f"inlet known optimum ({INLET_STARTS}-start SLSQP, ftol 1e-14, "
        f"{time.perf_counter() - t0:.1f} s): x* = [{', '.join(f'{v:.8f}' for v in best[1])}] deg, "
        f"p0 recovery = {-best[0]:.12f}, g = {best[2]:.2e} (T_cowl = "
        f"{cowl(best[1])[1]:.6f} K); at (5.5, 5.5, 5.5) p0 recovery = "
        f"{cowl(INLET_START_RAMPS)[0]:.12f} (T_cowl = {cowl(INLET_START_RAMPS)[1]:.3f} K)"
    )
    return p


def make_problem(name: str, log=print) -> Bench:
    if name == "inlet":
        return make_inlet(log)
    q = PROBLEMS[name]
    p = Bench(q.name, q.fun, q.constraints, q.bounds, q.f_star)
    p.n_con = 0 if q.constraints is None else len(q.constraints(q.bounds.mean(axis=1)))
    return p


# -- methods: each returns (x, evaluations) ----------------------------------------------------
def run_hybrid(p: Bench, seed: int, switch, settings=None):
    a = Analysis(p)
    s = dict(HYBRID if settings is None else settings)
    r = hybrid_minimize(
        a.objective,
        p.bounds,
        constraints=None if p.constraints is None else a.constraints,
        seed=seed,
        max_generations=10**9,
        max_evaluations=BUDGET[p.name],
        target=p.f_star + p.tol,
        switch=switch,
        failure_exceptions=p.failures,
        **s,
    )
    return r.x, a.n


def run_slsqp(p: Bench, seed: int):
    a = Analysis(p)
    rng = np.random.default_rng(seed)
    lo, hi = p.bounds[:, 0], p.bounds[:, 1]
    cons = [] if p.constraints is None else [{"type": "ineq", "fun": lambda x: -a.constraints(x)}]
    x = lo + rng.random(p.dim) * (hi - lo)
    while a.n < BUDGET[p.name]:
        x0 = lo + rng.random(p.dim) * (hi - lo)
        try:
            r = minimize(
                a.objective,
                x0,
                method="SLSQP",
                bounds=p.bounds,
                constraints=cons,
                options=SLSQP_OPTIONS,
            )
        except p.failures:
            continue
        x = np.clip(r.x, lo, hi)
        if p.success(x):
            break
    return x, a.n


def _scipy_de(p: Bench, seed: int, polish: bool):
    a = Analysis(p, soft=True)
    budget = BUDGET[p.name]
    cons = () if p.constraints is None else (NonlinearConstraint(a.constraints, -np.inf, 0.0),)

    def stop(intermediate_result):  # scipy passes an OptimizeResult to this parameter name
        return a.n >= budget or p.success(intermediate_result.x)

    r = differential_evolution(
        a.objective,
        p.bounds,
        constraints=cons,
        seed=seed,
        maxiter=budget,
        popsize=10,
        tol=0.01 if polish else 0.0,
        polish=polish,
        init="latinhypercube",
        callback=stop,
    )
    return r.x, a.n


def _pymoo_de(p: Bench, seed: int):
    from pymoo.algorithms.soo.nonconvex.de import DE as PymooDE
    from pymoo.core.problem import ElementwiseProblem

    a = Analysis(p, soft=True)
    budget = BUDGET[p.name]
    n_con = p.n_con

    class Wrapped(ElementwiseProblem):
        def __init__(self):
            super().__init__(
                n_var=p.dim, n_obj=1, n_ieq_constr=n_con, xl=p.bounds[:, 0], xu=p.bounds[:, 1]
            )

        def _evaluate(self, x, out, *args, **kwargs):
            out["F"] = a.objective(x)
            if n_con:
                out["G"] = a.constraints(x)

    alg = PymooDE(
        pop_size=max(10 * p.dim, 20), variant="DE/rand/1/bin", F=0.7, CR=0.9
    )
    alg.setup(Wrapped(), termination=("n_eval", 10**12), seed=seed, verbose=False)
    x = None
    while a.n < budget:
        alg.next()
        x = alg.opt[0].X
        if p.success(x):
            break
    return x, a.n


def _pymoo_available() -> bool:
    try:
        import pymoo.algorithms.soo.nonconvex.de  # noqa: F401
    except ImportError:
        return False
    return True


METHODS = {
    "hybrid-gen": lambda p, s: run_hybrid(p, s, "generations"),
    "hybrid-cv": lambda p, s: run_hybrid(p, s, "cv"),
    "DE": lambda p, s: run_hybrid(p, s, None),
    "SLSQP-ms": run_slsqp,
    "scipy-DE": lambda p, s: _scipy_de(p, s, False),
    "scipy-DE+polish": lambda p, s: _scipy_de(p, s, True),
    "pymoo-DE": _pymoo_de,
}
ALL_PROBLEMS = [*PROBLEMS, "inlet"]


def run_cell(p: Bench, method: str, seeds: int):
    """All seeds of one (problem, method): list of (success, evaluations), wall time."""
    out = []
    t0 = time.perf_counter()
    for s in range(seeds):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            x, n = METHODS[method](p, s)
        # success within the budget: scipy polishes after the callback stop, which can overrun it
        out.append((x is not None and n <= BUDGET[p.name] and p.success(x), n))
    return out, time.perf_counter() - t0


def summarise(runs):
    ok = [n for s, n in runs if s]
    med = float(np.median(ok)) if ok else math.nan
    return {
        "rate": len(ok) / len(runs),
        "n_ok": len(ok),
        "median": med,
        "min": min(ok) if ok else math.nan,
        "max": max(ok) if ok else math.nan,
        "median_all": float(np.median([n for _, n in runs])),
    }


def _fmt(v):
    return "-" if isinstance(v, float) and math.isnan(v) else f"{v:.0f}"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, default=20, help="seeds per (problem, method)")
    ap.add_argument("--problems", default=",".join(ALL_PROBLEMS), help="comma-separated")
    ap.add_argument("--methods", default=",".join(METHODS), help="comma-separated")
    ap.add_argument("--quick", action="store_true", help="smoke run with 3 seeds")
    args = ap.parse_args(argv)
    seeds = 3 if args.quick else args.seeds
    problems = [s for s in args.problems.split(",") if s]
    methods = [s for s in args.methods.split(",") if s]
    if "pymoo-DE" in methods and not _pymoo_available():
        methods.remove("pymoo-DE")
        print("pymoo not importable: pymoo-DE left out")
    for name in problems:
        if name not in ALL_PROBLEMS:
            ap.error(f"unknown problem {name!r}; choose from {ALL_PROBLEMS}")
    for m in methods:
        if m not in METHODS:
            ap.error(f"unknown method {m!r}; choose from {list(METHODS)}")

    t_start = time.perf_counter()
    print(
        f"success = feasible (max(g) <= {FEAS_TOL:g}) and |f - f*| <= {REL_TOL:g} * max(|f*|, 1); "
        f"{seeds} seeds per cell; evaluations = distinct analysed points (f and g of one point "
        f"count once)\nhybrid settings: {HYBRID}\n"
    )
    results = {}
    header = (
        f"{'problem':13s} {'method':16s} {'success':>8s} {'med evals':>10s} "
        f"{'min':>8s} {'max':>8s} {'med all':>9s} {'budget':>8s} {'wall s':>7s}"
    )
    lines = []
    for name in problems:
        p = make_problem(name)
        for m in methods:
            runs, wall = run_cell(p, m, seeds)
            r = summarise(runs)
            results[name, m] = r
            line = (
                f"{name:13s} {m:16s} {r['n_ok']:>4d}/{seeds:<3d} {_fmt(r['median']):>10s} "
                f"{_fmt(r['min']):>8s} {_fmt(r['max']):>8s} {_fmt(r['median_all']):>9s} "
                f"{BUDGET[name]:>8d} {wall:7.1f}"
            )
            lines.append(line)
            print(line, flush=True)
    print("\n" + header)
    for line in lines:
        print(line)

    print(
        "\ntarget: hybrid success >= 95 % on every problem and median evaluations to success "
        "<= 1/5 of DE alone's"
    )
    for name in problems:
        if (name, "DE") not in results:
            continue
        de = results[name, "DE"]
        de_med = de["median"] if de["n_ok"] else BUDGET[name]
        mark = "" if de["n_ok"] else ">"
        for h in ("hybrid-gen", "hybrid-cv"):
            if (name, h) not in results:
                continue
            r = results[name, h]
            ratio = r["median"] / de_med if r["n_ok"] else math.nan
            ok = r["rate"] >= 0.95 and r["n_ok"] > 0 and ratio <= 0.2
            verdict = "PASS" if ok else "FAIL"
            print(
                f"  {name:13s} {h:11s} {verdict}: success {100 * r['rate']:5.1f} %, "
                f"median {_fmt(r['median'])} vs DE {mark}{_fmt(de_med)} "
                f"(ratio {'-' if math.isnan(ratio) else f'{ratio:.3f}'})"
            )
    print(f"\ntotal wall time {time.perf_counter() - t_start:.1f} s")
    return results


if __name__ == "__main__":
    sys.exit(0 if main() is not None else 1)
