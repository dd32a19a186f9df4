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


def history_plots(reader, plots_dir):
    """Plot driver iteration histories (optimisation) or responses against factors (DOE).

    Returns the list of files written (empty when the database holds no driver cases).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cases, ok = driver_cases(reader)
    if not cases:
        return []
    plots_dir = Path(plots_dir)
    plots_dir.mkdir(parents=True, exist_ok=True)
    first = cases[0]
    units = variable_table(first)
    dvs = list(first.get_design_vars(scaled=False))
    responses = list(first.get_objectives(scaled=False)) + list(first.get_constraints(scaled=False))
    written = []
    prom = reader.problem_metadata["abs2prom"]["output"]
    is_doe = len(responses) == 0
    if is_doe:
        # DOE: every scalar output that varies, against the first factor, one series per level
        # of the second factor (if any); further factors are held at their middle level.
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
            notes.append(f"{prom.get(extra, extra)} = {lev:.4g} (of {len(levels)} levels)")

        x = col(factor)
        names = []
        for n in units:
            if n in dvs or np.size(first.get_val(n)) != 1:
                continue
            y = col(n)[ok]
            if y.size and np.ptp(y) > 1e-12 * max(1.0, np.max(np.abs(y))):
                names.append(n)
        nplot = min(len(names), 12)
        ncol = 3
        nrow = max(1, int(np.ceil(nplot / ncol)))
        fig, axes = plt.subplots(nrow, ncol, figsize=(4 * ncol, 2.8 * nrow), squeeze=False)
        groups = [(None, ok & held)]
        if other is not None:
            z = col(other)
            groups = [(lev, ok & held & (z == lev)) for lev in np.unique(z)]
        for ax, name in zip(axes.flat, names[:nplot], strict=False):
            y = col(name)
            for lev, mask in groups:
                order = np.argsort(x[mask])
                label = None if lev is None else f"{prom.get(other, other)} = {lev:.4g}"
                ax.plot(x[mask][order], y[mask][order], "o-", ms=3, lw=1, label=label)
            ax.set_xlabel(f"{prom.get(factor, factor)} [{units.get(factor) or '-'}]")
            ax.set_ylabel(f"{name} [{units.get(name) or '-'}]")
            ax.grid(True, alpha=0.3)
        if other is not None and nplot:
            axes.flat[0].legend(fontsize=7)
        for ax in list(axes.flat)[nplot:]:
            ax.set_visible(False)
        held_txt = ("; shown at " + ", ".join(notes)) if notes else ""
        fig.suptitle(f"DOE: {ok.sum()} of {len(cases)} cases succeeded{held_txt}", fontsize=10)
        fig.tight_layout()
        path = plots_dir / "doe_responses.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        return [path]
    for group, names in (("design_variables", dvs), ("responses", responses)):
        fig, ax = plt.subplots(figsize=(7, 4))
        for name in names:
            y = np.array([np.asarray(c.get_val(name)).reshape(-1) for c in cases])
            for j in range(y.shape[1]):
                label = prom.get(name, name) + (f"[{j}]" if y.shape[1] > 1 else "")
                ax.plot(np.arange(len(cases)), y[:, j], "o-", ms=3, label=label)
        ax.set_xlabel("driver iteration")
        ax.set_ylabel("value (SI)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        ax.set_title(group.replace("_", " "))
        fig.tight_layout()
        path = plots_dir / f"history_{group}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)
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
