"""Complex-step against finite-difference sensitivities of the UCDA (AIAA 2010-1122 II.F).

The paper's Figures 24-26 compare the derivatives of the whole vehicle's forces and moment with
respect to the flight condition computed by complex step, by forward finite differences over a
range of step sizes, and by its hybrid scheme (finite differences through the combustor, complex
step elsewhere). This module does the same for a case of study ``sem``:

* :func:`complex_step_totals`: ``compute_totals`` of ``F_x``, ``F_z``, ``M_y`` with respect to
  ``alpha``, ``altitude``, ``mach``, ``delta`` (complex step inside every component);
* :func:`finite_differences`: one ``run_model`` per step from the base point (forward, or
  central with two), the input reset afterwards;
* :func:`sensitivities`: both, plus the hybrid derivatives of a second problem built with
  ``hybrid=True``;
* :func:`write`: ``sensitivities.json`` and the 3 x 4 grid ``sensitivities.png``.

Steps: ``h = r * max(|x|, floor)`` for the relative steps ``r`` in :data:`REL_STEPS`, where the
floor is 1 rad for ``alpha`` and ``delta`` (their base value is usually 0, so their steps are
absolute) and 0 for ``altitude`` and ``mach`` (relative to the value). A step at which the
analysis fails (an ``om.AnalysisError``, e.g. a choked combustor at a large Mach step) is kept
as ``None`` with its reason.
"""

import json
import math
import time
from pathlib import Path

import numpy as np
import openmdao.api as om

#: Outputs (rows of the figure) and inputs (columns).
OF = ("F_x", "F_z", "M_y")
WRT = ("alpha", "altitude", "mach", "delta")

#: Relative finite-difference steps of the figure, 1e-1 ... 1e-12.
REL_STEPS = tuple(10.0**-k for k in range(1, 13))

#: Reference scale floors of the steps, in the input's own (SI) units.
FLOORS = {"alpha": 1.0, "delta": 1.0, "altitude": 0.0, "mach": 0.0}

#: Axis labels of the outputs and inputs.
LABELS = {
    "F_x": "F_x (forward)",
    "F_z": "F_z (down)",
    "M_y": "M_y (nose up)",
    "alpha": "alpha",
    "altitude": "altitude",
    "mach": "Mach",
    "delta": "delta",
}


def _value(prob, name):
    return float(np.real(np.asarray(prob.get_val(name))).ravel()[0])


def _units(prob, names):
    """``{name: units}`` of promoted variables (``None`` for unitless)."""
    by_prom = {}
    for _, meta in prob.model.list_outputs(prom_name=True, units=True, out_stream=None):
        by_prom.setdefault(meta["prom_name"], meta["units"])
    return {n: None if by_prom.get(n) in (None, "unitless") else by_prom[n] for n in names}


def derivative_units(of_units, wrt_units):
    """Units of d(of)/d(wrt) as a string (``"N/rad"``; ``"N"`` for a unitless input)."""
    num = of_units or "1"
    return num if wrt_units is None else f"{num}/{wrt_units}"


def reference_scale(name, x):
    """The scale that the relative steps of input ``name`` at value ``x`` multiply."""
    return max(abs(float(x)), FLOORS.get(name, 0.0))


def complex_step_totals(prob, of=OF, wrt=WRT):
    """Total derivatives by ``compute_totals`` (the model's complex-step partials).

    Parameters
    ----------
    prob : om.Problem
        A set-up problem at its base point (it is run here first).
    of, wrt : sequence of str
        Promoted output and input names.

    Returns
    -------
    dict
        ``{of: {wrt: float}}``.
    """
    prob.run_model()
    J = prob.compute_totals(of=list(of), wrt=list(wrt))
    return {o: {w: float(np.real(J[o, w]).ravel()[0]) for w in wrt} for o in of}


def finite_differences(prob, of=OF, wrt=WRT, rel_steps=REL_STEPS, form="forward"):
    """Finite-difference derivatives of the whole model, one ``run_model`` per evaluation.

    Each input is perturbed in turn from the base point (the problem's current inputs) and put
    back afterwards; the model is run again at the base point at the end.

    Parameters
    ----------
    prob : om.Problem
        A set-up problem.
    of, wrt : sequence of str
        Promoted output and input names.
    rel_steps : sequence of float
        Relative steps ``r``; the step of input ``w`` at value ``x`` is
        ``r * reference_scale(w, x)``.
    form : {"forward", "central"}
        Forward ``(f(x + h) - f(x)) / h`` or central ``(f(x + h) - f(x - h)) / (2 h)``.

    Returns
    -------
    dict
        ``steps``: ``{wrt: [h, ...]}`` (absolute, the input's units); ``derivatives``:
        ``{of: {wrt: [value or None, ...]}}``; ``failures``: ``{wrt: [reason or None, ...]}``;
        ``base``: ``{name: value}`` of the base point; ``runs``: model evaluations.
    """
    if form not in ("forward", "central"):
        raise ValueError(f"form must be 'forward' or 'central', not {form!r}")
    prob.run_model()
    base = {n: _value(prob, n) for n in (*of, *wrt)}
    runs = 1

    def evaluate(name, x):
        nonlocal runs
        prob.set_val(name, x)
        runs += 1
        try:
            prob.run_model()
        except om.AnalysisError as exc:
            return None, f"{type(exc).__name__}: {getattr(exc, 'reason', None) or exc}"
        return {o: _value(prob, o) for o in of}, None

    steps, failures = {}, {}
    derivs = {o: {w: [] for w in wrt} for o in of}
    for w in wrt:
        x0 = base[w]
        hs = [r * reference_scale(w, x0) for r in rel_steps]
        steps[w], failures[w] = hs, []
        for h in hs:
            plus, why = evaluate(w, x0 + h)
            if form == "central" and plus is not None:
                minus, why = evaluate(w, x0 - h)
            else:
                minus = {o: base[o] for o in of} if plus is not None else None
            failures[w].append(why)
            for o in of:
                if plus is None or minus is None:
                    derivs[o][w].append(None)
                else:
                    # the actual step, as represented in floating point
                    dx = (x0 + h) - (x0 - h if form == "central" else x0)
                    derivs[o][w].append((plus[o] - minus[o]) / dx)
        prob.set_val(w, x0)
    prob.run_model()
    runs += 1
    return {"form": form, "rel_steps": list(rel_steps), "steps": steps, "derivatives": derivs,
            "failures": failures, "base": base, "runs": runs}


def best_difference(fd, reference):
    """For every derivative, the finite difference closest to ``reference`` and its step.

    Parameters
    ----------
    fd : dict
        A result of :func:`finite_differences`.
    reference : dict
        ``{of: {wrt: float}}`` (e.g. :func:`complex_step_totals`).

    Returns
    -------
    dict
        ``{of: {wrt: {"value", "step", "rel_error"}}}``; ``rel_error`` is
        ``|fd - ref| / |ref|`` (absolute when ``ref`` is 0).
    """
    out = {}
    for o, row in fd["derivatives"].items():
        out[o] = {}
        for w, vals in row.items():
            ref = reference[o][w]
            best = None
            for h, v in zip(fd["steps"][w], vals, strict=True):
                if v is None:
                    continue
                err = abs(v - ref) / (abs(ref) if ref != 0.0 else 1.0)
                if best is None or err < best["rel_error"]:
                    best = {"value": v, "step": h, "rel_error": err}
            out[o][w] = best
    return out


def sensitivities(case, of=OF, wrt=WRT, rel_steps=REL_STEPS, hybrid=True):
    """Complex-step, forward finite-difference and hybrid derivatives of a study-sem case.

    Parameters
    ----------
    case : Case
        A validated case of study ``sem``.
    of, wrt : sequence of str
        Promoted output and input names.
    rel_steps : sequence of float
        Relative forward-difference steps (see :func:`finite_differences`).
    hybrid : bool
        Also build the hybrid problem (``build_problem(case, hybrid=True)``) and its totals.

    Returns
    -------
    dict
        The content of ``sensitivities.json`` (JSON-serialisable; units SI).
    """
    from astpe_mdao.problem import build_problem

    if not case.definition.sensitivities:
        raise ValueError(f"sensitivities: study {case.study!r} has none")
    timing = {}
    prob = build_problem(case)
    t = time.perf_counter()
    cs = complex_step_totals(prob, of, wrt)
    timing["complex_step"] = time.perf_counter() - t
    units = _units(prob, (*of, *wrt))
    t = time.perf_counter()
    fd = finite_differences(prob, of, wrt, rel_steps, form="forward")
    timing["finite_difference"] = time.perf_counter() - t
    prob.cleanup()
    hy = None
    if hybrid:
        hprob = build_problem(case, name=f"{case.name}_hybrid", hybrid=True)
        t = time.perf_counter()
        hy = complex_step_totals(hprob, of, wrt)
        timing["hybrid"] = time.perf_counter() - t
        hprob.cleanup()

    def table(d):
        return {o: {w: {"value": d[o][w], "units": derivative_units(units[o], units[w])}
                    for w in wrt} for o in of}

    best = best_difference(fd, cs)
    return {
        "case": case.name,
        "case_file": str(case.path),
        "point": {w: {"value": fd["base"][w], "units": units[w]} for w in wrt},
        "outputs": {o: {"value": fd["base"][o], "units": units[o]} for o in of},
        "complex_step": table(cs),
        "hybrid": table(hy) if hy is not None else None,
        "finite_difference": {
            "form": "forward",
            "rel_steps": fd["rel_steps"],
            "step_floors": {w: FLOORS.get(w, 0.0) for w in wrt},
            "steps": {w: {"values": fd["steps"][w], "units": units[w]} for w in wrt},
            "derivatives": {
                o: {w: {"values": fd["derivatives"][o][w],
                        "units": derivative_units(units[o], units[w])} for w in wrt}
                for o in of
            },
            "failures": fd["failures"],
            "best": best,
            "runs": fd["runs"],
        },
        "timing_s": timing,
    }


def plot(result, path):
    """Draw the 3 x 4 grid of ``result`` (rows outputs, columns inputs) into ``path``.

    Each panel: the forward finite-difference derivative against its step (log axis), the
    complex-step derivative as a horizontal line, the hybrid one dashed.
    """
    from astpe_mdao.post.plots import _plt

    plt = _plt()
    fdr = result["finite_difference"]
    of = list(result["complex_step"])
    wrt = list(result["point"])
    fig, axes = plt.subplots(len(of), len(wrt), figsize=(4.0 * len(wrt), 3.0 * len(of)),
                             squeeze=False)
    for i, o in enumerate(of):
        for j, w in enumerate(wrt):
            ax = axes[i][j]
            hs = np.asarray(fdr["steps"][w]["values"], dtype=float)
            vals = fdr["derivatives"][o][w]["values"]
            ok = np.array([v is not None for v in vals])
            v = np.array([np.nan if x is None else x for x in vals], dtype=float)
            cs = result["complex_step"][o][w]["value"]
            ax.semilogx(hs[ok], v[ok], "o-", color="C0", ms=4, label="forward FD")
            ax.axhline(cs, color="k", lw=1.2, label="complex step")
            if result.get("hybrid"):
                ax.axhline(result["hybrid"][o][w]["value"], color="C3", ls="--", lw=1.2,
                           label="hybrid")
            # Keep the plateau readable: limit the y range to a band around cs unless FD
            # stays inside it anyway.
            finite = v[ok & np.isfinite(v)]
            span = max(abs(cs), 1e-12)
            lo, hi = cs - 0.5 * span, cs + 0.5 * span
            if finite.size and (finite.min() < lo or finite.max() > hi):
                ax.set_ylim(lo, hi)
            u = result["point"][w]["units"]
            if i == len(of) - 1:
                ax.set_xlabel(f"step in {LABELS.get(w, w)}" + (f" [{u}]" if u else " [-]"))
            du = result["complex_step"][o][w]["units"]
            ax.set_ylabel(f"d{o}/d{w} [{du}]", fontsize=8)
            if i == 0:
                ax.set_title(LABELS.get(w, w))
            ax.grid(True, which="both", alpha=0.3)
            ax.tick_params(labelsize=7)
            if i == 0 and j == 0:
                ax.legend(fontsize=7)
    fig.suptitle(f"{result['case']}: complex step vs forward finite differences "
                 "(AIAA 2010-1122 Figs. 24-26)", fontsize=11)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _clean(x):
    """JSON-safe copy: non-finite floats become None."""
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_clean(v) for v in x]
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


def write(result, out_dir):
    """Write ``sensitivities.json`` and ``sensitivities.png`` of ``result`` into ``out_dir``.

    Returns
    -------
    tuple of Path
        The JSON and PNG paths.
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    js = out_dir / "sensitivities.json"
    js.write_text(json.dumps(_clean(result), indent=2) + "\n")
    png = plot(result, out_dir / "sensitivities.png")
    return js, png
