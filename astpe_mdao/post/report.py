"""Read an astpe recorder database back: sources, cases, variables, final values, histories.

Uses ``om.CaseReader`` only; no model is rebuilt, so a database can be read on a machine without
the case file.
"""

import sqlite3
from pathlib import Path

import numpy as np
import openmdao.api as om

#: The first 16 bytes of every SQLite 3 database file (https://www.sqlite.org/fileformat.html).
_SQLITE_HEADER = b"SQLite format 3\x00"

#: Tables that every OpenMDAO ``SqliteRecorder`` file holds (openmdao/recorders/sqlite_recorder.py).
_RECORDER_TABLES = ("global_iterations", "driver_iterations", "problem_cases")


class DatabaseError(ValueError):
    """A file given as a recorder database is not one; ``str(err)`` is one line naming it."""


def check_database(db):
    """Raise :class:`DatabaseError` unless ``db`` is an OpenMDAO recorder database.

    Checks, in order: the file exists and is a file, it starts with the SQLite header, and it
    holds the tables of an OpenMDAO ``SqliteRecorder`` (read-only; the file is not modified).
    """
    db = Path(db)
    if not db.exists():
        raise DatabaseError(f"{db}: no such file")
    if not db.is_file():
        raise DatabaseError(f"{db}: a folder, not a recorder database file")
    try:
        with open(db, "rb") as f:
            head = f.read(len(_SQLITE_HEADER))
    except OSError as exc:
        raise DatabaseError(f"{db}: cannot read the file ({exc.strerror or exc})") from None
    if not head:
        raise DatabaseError(f"{db}: an empty file, not a recorder database")
    if head != _SQLITE_HEADER:
        raise DatabaseError(f"{db}: not an SQLite database (an astpe run writes DIR/cases.sql)")
    try:
        con = sqlite3.connect(f"{db.resolve().as_uri()}?mode=ro", uri=True)
        try:
            rows = con.execute("SELECT name FROM sqlite_master WHERE type = 'table'").fetchall()
        finally:
            con.close()
    except sqlite3.Error as exc:
        raise DatabaseError(f"{db}: cannot read the SQLite database ({exc})") from None
    missing = [t for t in _RECORDER_TABLES if t not in {r[0] for r in rows}]
    if missing:
        raise DatabaseError(f"{db}: an SQLite database but not an OpenMDAO recorder file (no "
                            f"table {', '.join(missing)})")


def _fmt_value(v):
    a = np.asarray(v, dtype=float).reshape(-1)
    if a.size == 1:
        return f"{a[0]:.6g}"
    if a.size <= 6:
        return "[" + ", ".join(f"{x:.6g}" for x in a) + "]"
    return f"[{a[0]:.6g}, {a[1]:.6g}, ... {a[-1]:.6g}] ({a.size})"


def variable_table(case):
    """``{promoted name: units}`` of every output recorded in a case."""
    out = {}
    for _, m in case.list_outputs(units=True, prom_name=True, out_stream=None):
        out.setdefault(m["prom_name"], m.get("units"))
    return dict(sorted(out.items()))


def driver_cases(reader):
    """Driver cases (oldest first) and a boolean array of which ones succeeded."""
    if "driver" not in reader.list_sources(out_stream=None):
        return [], np.zeros(0, dtype=bool)
    ids = reader.list_cases("driver", recurse=False, out_stream=None)
    cases = [reader.get_case(i) for i in ids]
    ok = np.array([bool(c.success) for c in cases], dtype=bool)
    return cases, ok


ROUND_OFF = 1e-9
"""A DOE response whose range over the cases is at most ``ROUND_OFF`` times the largest magnitude
of the responses in its unit varies at round-off level only (e.g. a force increment against a
reference that the factors do not change) and is not plotted."""

_UNIT_TEXT = {None: "-", "": "-", "unitless": "-", "degK": "K", "degC": "C"}


def _display(values, unit):
    """Values and unit as plotted: angles in degrees, OpenMDAO unit names as written in text
    (``unitless`` as ``-``, ``degK`` as ``K``, ``N*m`` as ``N m``)."""
    values = np.asarray(values, dtype=float)
    if unit == "rad":
        return np.degrees(values), "deg"
    return values, _UNIT_TEXT.get(unit, str(unit).replace("*", " "))


MAX_PANELS = 15
"""Most responses drawn in the DOE figure (the further ones are named in its title)."""


def _level_text(name, value, unit):
    v, u = _display(value, unit)
    return f"{name} = {float(v):.4g}" + ("" if u == "-" else f" {u}")


def is_round_off(y, scale=0.0, rel=ROUND_OFF):
    """Whether the variation of ``y`` is at round-off level: its range at most ``rel`` times
    the larger of its own largest magnitude and ``scale`` (the largest magnitude of the other
    responses in the same unit, so that noise about zero is recognised too)."""
    y = np.asarray(y, dtype=float)
    ref = max(float(np.max(np.abs(y))), float(scale), np.finfo(float).tiny)
    return bool(np.ptp(y) <= rel * ref)


def _classify_responses(data, units):
    """Split the DOE responses ``{name: values}`` into those that vary, those that vary at
    round-off level only (against the largest magnitude of any response in the same unit: the
    noise of a zero response has no scale of its own) and those that do not vary at all."""
    scale = {}
    for n, y in data.items():
        u = units.get(n)
        scale[u] = max(scale.get(u, 0.0), float(np.max(np.abs(y))))
    names, noise, fixed = [], [], []
    for n, y in data.items():
        if np.ptp(y) == 0.0:
            fixed.append(n)
        elif is_round_off(y, scale[units.get(n)]):
            noise.append(n)
        else:
            names.append(n)
    return names, noise, fixed


def doe_figure(reader):
    """DOE responses against the first factor, one series per level of the second.

    Every scalar output that varies is plotted (at most :data:`MAX_PANELS`); further factors
    are held at their middle level; outputs whose variation is at round-off level
    (:func:`is_round_off`) are named in the title instead of plotted, outputs that do not vary at
    all are counted.

    Returns
    -------
    (Figure, list of str)
        The figure and the names of the responses left out as varying at round-off level only;
        ``(None, [])`` when the database holds no driver cases.
    """
    import textwrap

    from astpe_mdao.post.style import plt as _plt

    plt = _plt()
    cases, ok = driver_cases(reader)
    if not cases:
        return None, []
    first = cases[0]
    units = variable_table(first)
    dvs = list(first.get_design_vars(scaled=False))
    prom = reader.problem_metadata["abs2prom"]["output"]

    def pname(n):
        return prom.get(n, n)

    meta = reader.problem_metadata.get("variables", {})

    def unit(n):  # outputs by promoted name; a design variable also from the driver's metadata
        return units.get(pname(n), units.get(n)) or meta.get(n, {}).get("units")

    factor = dvs[0]
    other = dvs[1] if len(dvs) > 1 else None

    def col(name):
        return np.array([np.asarray(c.get_val(name)).reshape(-1)[0] for c in cases])

    held, notes = np.ones(len(cases), dtype=bool), []
    for extra in dvs[2:]:
        z = col(extra)
        levels = np.unique(z)
        lev = levels[len(levels) // 2]
        held &= z == lev
        notes.append(f"{_level_text(pname(extra), lev, unit(extra))} (of {len(levels)} levels)")

    x, xunit = _display(col(factor), unit(factor))
    data = {}
    for n in units:
        if n in dvs or n in (pname(v) for v in dvs) or np.size(first.get_val(n)) != 1:
            continue
        y = col(n)[ok & held]  # as plotted: further factors at their middle level
        if y.size:
            data[n] = y
    names, noise, fixed = _classify_responses(data, units)
    nplot = min(len(names), MAX_PANELS)
    ncol = 3
    nrow = max(1, int(np.ceil(nplot / ncol)))
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.2 * ncol, 3.0 * nrow + 1.0), squeeze=False,
                             layout="constrained")
    groups = [(None, ok & held)]
    if other is not None:
        z = col(other)
        groups = [(lev, ok & held & (z == lev)) for lev in np.unique(z)]
    for ax, name in zip(axes.flat, names[:nplot], strict=False):
        y, yunit = _display(col(name), units.get(name))
        for lev, mask in groups:
            order = np.argsort(x[mask])
            label = None if lev is None else _level_text(pname(other), lev, unit(other))
            ax.plot(x[mask][order], y[mask][order], "o-", ms=3, lw=1, label=label)
        ax.set_xlabel(f"{pname(factor)} [{xunit}]")
        ax.set_ylabel(f"{name} [{yunit}]")
        ax.grid(True, alpha=0.3)
    for ax in list(axes.flat)[nplot:]:
        ax.set_visible(False)
    foot = []
    if other is not None and nplot:
        handles = axes.flat[0].get_lines()
        fig.legend(handles, [h.get_label() for h in handles], loc="outside lower center",
                   ncol=min(len(handles), 6), fontsize=8, frameon=False)
    if len(names) > nplot:
        foot.append(f"{len(names) - nplot} further responses not shown: "
                    + ", ".join(names[nplot:]))
    if noise:
        foot.append(", ".join(noise) + " vary at round-off level only (range <= "
                    f"{ROUND_OFF:g} x the largest |value| in their unit): not plotted")
    if fixed:
        foot.append(f"{len(fixed)} further outputs are the same in every case shown")
    held_txt = ("; shown at " + ", ".join(notes)) if notes else ""
    title = f"DOE: {ok.sum()} of {len(cases)} cases succeeded{held_txt}"
    if foot:
        title += "\n" + "\n".join(textwrap.fill(t, 150) for t in foot)
    fig.suptitle(title, fontsize=9)
    return fig, noise


def history_figure(reader, group):
    """Driver iteration history, one panel per variable: ``group`` is ``"design_variables"`` or
    ``"responses"`` (objectives, then constraints with their bounds drawn).

    Angles are shown in degrees; every panel has its own y axis in the variable's unit.
    """
    from astpe_mdao.post.style import legend_below
    from astpe_mdao.post.style import plt as _plt

    plt = _plt()
    cases, _ = driver_cases(reader)
    if not cases:
        return None
    first = cases[0]
    units = variable_table(first)
    prom = reader.problem_metadata["abs2prom"]["output"]
    meta = reader.problem_metadata.get("variables", {})
    objectives = list(first.get_objectives(scaled=False))
    constraints = list(first.get_constraints(scaled=False))
    if group == "design_variables":
        names = [(n, "design variable") for n in first.get_design_vars(scaled=False)]
    else:
        names = [(n, "objective") for n in objectives] + [(n, "constraint") for n in constraints]
    if not names:
        return None
    ncol = min(3, len(names))
    nrow = int(np.ceil(len(names) / ncol))
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.3 * ncol, 3.3 * nrow), squeeze=False)
    it = np.arange(len(cases))
    # a population driver records hundreds of cases: dots, not a zig-zag line
    style = {"marker": "o", "ms": 3, "ls": "-"} if len(cases) <= 60 else {
        "marker": ".", "ms": 3, "ls": "none"}
    for ax, (name, kind) in zip(axes.flat, names, strict=False):
        pn = prom.get(name, name)
        unit = units.get(pn, units.get(name)) or meta.get(name, {}).get("units")
        y = np.array([np.asarray(c.get_val(name)).reshape(-1) for c in cases])
        y, shown_unit = _display(y, unit)
        for j in range(y.shape[1]):
            label = f"{pn}[{j}]" if y.shape[1] > 1 else None
            ax.plot(it, y[:, j], color=f"C{j % 10}", label=label, **style)
        m = meta.get(name, meta.get(pn, {}))
        bounds = []
        if kind == "constraint":
            for key, ls in (("lower", "--"), ("upper", "-."), ("equals", ":")):
                b = m.get(key)
                if b is None or np.all(np.abs(np.asarray(b, dtype=float)) >= 1e29):
                    continue  # OpenMDAO's +-1e30: no bound
                bv, _ = _display(np.ravel(b)[0], unit)
                ax.axhline(float(bv), color="r", lw=1, ls=ls, label=f"{key} bound")
                bounds.append(f"{key} {float(bv):.4g}")
        ax.set_title(f"{kind}: {pn}" + (f" ({', '.join(bounds)})" if bounds else ""),
                     fontsize=9)
        ax.set_xlabel("driver case, in recorded order [-]")
        ax.set_ylabel(f"{pn} [{shown_unit}]")
        ax.grid(True, alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            legend_below(ax, ncol=3)
    for ax in list(axes.flat)[len(names):]:
        ax.set_visible(False)
    fig.suptitle(f"driver history: {group.replace('_', ' ')} ({len(cases)} driver cases)",
                 fontsize=10)
    fig.tight_layout()
    return fig


def history_plots(reader, plots_dir):
    """Plot driver iteration histories (optimisation) or responses against factors (DOE).

    Returns the list of files written (empty when the database holds no driver cases).
    """
    from astpe_mdao.post.style import save

    cases, _ = driver_cases(reader)
    if not cases:
        return []
    plots_dir = Path(plots_dir)
    plots_dir.mkdir(parents=True, exist_ok=True)
    first = cases[0]
    responses = list(first.get_objectives(scaled=False)) + list(first.get_constraints(scaled=False))
    if not responses:  # a DOE
        fig, _ = doe_figure(reader)
        return [save(fig, plots_dir / "doe_responses.png")]
    written = []
    for group, file in (("design_variables", "history_design_variables.png"),
                        ("responses", "history_responses.png")):
        fig = history_figure(reader, group)
        if fig is not None:
            written.append(save(fig, plots_dir / file))
    return written


def _objective_unscaling(reader):
    """The objective's name and the map from the driver's (scaled, minimised) objective value
    back to the objective's own value: the DE + SQP tables hold ``(f + adder) * scaler``, so a
    maximised objective (``scaler = -1``) would read with the wrong sign."""
    for meta in reader.problem_metadata.get("responses", {}).values():
        if meta.get("type") == "obj":
            s = float(np.ravel(meta.get("scaler") or 1.0)[0])
            a = float(np.ravel(meta.get("adder") or 0.0)[0])
            return meta.get("name"), lambda f, s=s, a=a: f / s - a
    return "?", lambda f: f


def report(db, plots_dir=None):
    """Text report of a recorder database; writes history plots when there are driver cases.

    Parameters
    ----------
    db : str or Path
        SQLite recorder file written by ``astpe run``.
    plots_dir : str or Path, optional
        Where the history plots go (default ``<db folder>/report``).

    Returns
    -------
    str

    Raises
    ------
    DatabaseError
        ``db`` is missing, or not an OpenMDAO recorder database (see :func:`check_database`).
    """
    from astpe_mdao.optimize import runfile

    db = Path(db)
    check_database(db)
    lines = [f"recorder database: {db}"]
    ranks = runfile.rank_files(db)
    if len(ranks) > 1:
        # An MPI run of driver dessqp: one file per rank; read them merged.
        db = runfile.merge_files(db)
        lines.append(f"  {len(ranks)} rank files ({', '.join(p.name for p in ranks)}) merged "
                     f"into {db}")
    try:
        reader = om.CaseReader(str(db))
    except Exception as exc:  # e.g. a recorder file of a format this OpenMDAO cannot read
        why = (str(exc).strip().splitlines() or [type(exc).__name__])[-1]
        raise DatabaseError(f"{db}: OpenMDAO cannot read the recorder file ({why})") from None
    sources = reader.list_sources(out_stream=None)
    lines.append("sources: " + ", ".join(sources))
    for src in sources:
        ids = reader.list_cases(src, recurse=False, out_stream=None)
        failed = [c for c in (reader.get_case(i) for i in ids) if not c.success]
        lines.append(f"  {src}: {len(ids)} cases" + (f" ({len(failed)} failed)" if failed else ""))
        reasons = {}
        for c in failed:  # the last line of the recorded traceback is the reason
            rec = runfile.parse_message(c.msg)
            if rec is not None:  # a dessqp evaluation record
                reasons.setdefault(rec.get("reason", "no reason recorded"), c.name)
                continue
            text = (c.msg or "").strip().splitlines()
            reasons.setdefault(text[-1] if text else "no reason recorded", c.name)
        for reason, name in list(reasons.items())[:5]:
            lines.append(f"    failed, e.g. {name}: {reason}")
    final = None
    if "problem" in sources:
        ids = reader.list_cases("problem", recurse=False, out_stream=None)
        if ids:
            final = reader.get_case(ids[-1])
    if final is None:
        cases, ok = driver_cases(reader)
        final = cases[-1] if cases else None
    gens = runfile.generation_table(db)
    if gens:
        name, unscale = _objective_unscaling(reader)
        lines.append(f"\nDE + SQP generations ({len(gens)}; table {runfile.GENERATIONS_TABLE}; "
                     f"best and mean of the objective {name} in its own units and sign):")
        lines.append(f"  {'gen':>4} {'best':>14} {'violation':>10} {'mean':>12} {'CV':>10} "
                     f"{'feasible':>8} {'analyses':>8} {'failed':>6}")
        shown = gens if len(gens) <= 12 else [*gens[:5], None, *gens[-5:]]
        for g in shown:
            if g is None:
                lines.append("  ...")
                continue
            lines.append(
                f"  {g['generation']:>4d} {unscale(g['best']):>14.8g} "
                f"{g['best_violation']:>10.3g} {unscale(g['mean']):>12.5g} {g['cv']:>10.4g} "
                f"{g['feasible_fraction']:>8.0%} "
                f"{g['n_evaluations']:>8d} {g['n_failures']:>6d}"
            )
    units = variable_table(final) if final is not None else {}
    lines.append(f"variables: {len(units)} outputs")
    if final is not None:
        lines.append(f"\nfinal values (case '{final.name}'):")
        w = max(len(n) for n in units) if units else 10
        lines.append(f"  {'name':<{w}}  {'value':>14}  units")
        for name, u in units.items():
            try:
                v = final.get_val(name)
            except KeyError:
                continue
            lines.append(f"  {name:<{w}}  {_fmt_value(v):>14}  {u or '-'}")
    pdir = Path(plots_dir) if plots_dir else db.parent / "report"
    written = history_plots(reader, pdir)
    if written:
        lines.append("\nhistory plots: " + ", ".join(str(p) for p in written))
    return "\n".join(lines)
