"""Shared checks of the figures of astpe_mdao.post: labelled axes with units, honest legends.

The convention (astpe_mdao.post.style): every shown axis has a label ending in its unit in
brackets, ``[-]`` for dimensionless quantities; every labelled artist appears in a legend of its
figure; no two entries of a legend with different labels share one style; no legend placed inside
an axes covers a data point of that axes.
"""

import re

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.colors import to_rgba  # noqa: E402

UNIT = re.compile(r"\[[^\[\]]+\]$")


def _shown(axis):
    """An axis is shown when it is visible and draws tick labels."""
    if not axis.get_visible():
        return False
    return any(t.get_visible() and t.get_text() for t in axis.get_ticklabels())


def _numeric(text):
    """A number as matplotlib writes tick labels: '1.5', '\u22122', '$\\mathdefault{10^{4}}$'."""
    for token in ("$", "\\mathdefault", "{", "}", "^", "\u2212"):
        text = text.replace(token, "" if token != "\u2212" else "-")
    return re.fullmatch(r"\s*[-+]?[0-9.]+([eE][-+]?[0-9]+)?\s*", text) is not None


def _categorical(axis):
    """Tick labels that are names (a bar chart per patch) need no unit."""
    texts = [t.get_text() for t in axis.get_ticklabels() if t.get_text()]
    return bool(texts) and not all(_numeric(s) for s in texts)


def _has_data(ax):
    return bool(ax.lines or ax.collections or ax.patches or ax.images)


def _style(h):
    """What tells a legend entry apart: colour, line style, width, marker (or face/hatch)."""
    if hasattr(h, "get_linestyle") and hasattr(h, "get_marker"):
        return ("line", to_rgba(h.get_color()), h.get_linestyle(), round(h.get_linewidth(), 2),
                h.get_marker(), to_rgba(h.get_markerfacecolor()))
    if hasattr(h, "get_facecolor") and hasattr(h, "get_hatch"):
        fc = np.atleast_2d(h.get_facecolor())
        ec = np.atleast_2d(h.get_edgecolor())
        return ("patch", tuple(np.round(fc[0], 3)) if len(fc) else None,
                tuple(np.round(ec[0], 3)) if len(ec) else None, h.get_hatch())
    return ("other", id(h))


def _labelled(ax):
    """Labelled artists of an axes (matplotlib's own legend rule: not starting with '_')."""
    handles, labels = ax.get_legend_handles_labels()
    return dict(zip(labels, handles, strict=True))


def _legends(fig):
    out = [lg for lg in fig.legends]
    for ax in fig.axes:
        if ax.get_legend() is not None:
            out.append(ax.get_legend())
    return out


def check_figure(fig):
    """Assert the figure conventions on ``fig`` (drawn first, so legend positions are final)."""
    fig.canvas.draw()
    axes = [ax for ax in fig.axes if ax.get_visible()]
    assert axes, "the figure has no visible axes"
    for ax in axes:
        if not _has_data(ax) and ax.get_label() != "<colorbar>":
            continue
        for name, axis in (("x", ax.xaxis), ("y", ax.yaxis)):
            if not _shown(axis) or _categorical(axis):
                continue
            label = axis.get_label_text()
            where = f"{ax.get_title() or ax.get_label() or 'axes'}: {name} axis"
            assert label, f"{where} has no label"
            assert UNIT.search(label), f"{where} label {label!r} has no [unit]"
    legends = _legends(fig)
    entries = {}
    for lg in legends:
        texts = [t.get_text() for t in lg.get_texts()]
        handles = lg.legend_handles
        styles = {}
        for text, h in zip(texts, handles, strict=True):
            s = _style(h)
            assert s not in styles or styles[s] == text, (
                f"legend entries {styles.get(s)!r} and {text!r} share one style")
            styles[s] = text
        entries.update(dict.fromkeys(texts))
    for ax in axes:
        for label in _labelled(ax):
            assert label in entries, f"labelled artist {label!r} is in no legend"
    renderer = fig.canvas.get_renderer()
    for ax in axes:
        lg = ax.get_legend()
        if lg is None:
            continue
        box = lg.get_window_extent(renderer)
        if not ax.get_window_extent(renderer).overlaps(box):
            continue  # placed outside its axes
        for other in axes:  # twin axes share the area
            if not other.get_window_extent(renderer).overlaps(box):
                continue
            for line in other.lines:
                if line.get_transform() is not other.transData:
                    continue  # a reference line across the axes (axhline, axvline)
                xy = np.asarray(line.get_xydata(), dtype=float)
                xy = xy[np.all(np.isfinite(xy), axis=1)]
                if not len(xy):
                    continue
                d = line.get_transform().transform(xy)
                inside = ((d[:, 0] > box.x0) & (d[:, 0] < box.x1)
                          & (d[:, 1] > box.y0) & (d[:, 1] < box.y1))
                assert not inside.any(), (
                    f"the legend of {ax.get_title() or 'an axes'!r} covers data of "
                    f"{line.get_label()!r}")


@pytest.fixture
def figure_check():
    """``check(fig)``: the figure conventions; closes the figure afterwards."""
    made = []

    def check(fig):
        made.append(fig)
        check_figure(fig)
        return fig

    yield check
    for fig in made:
        plt.close(fig)


@pytest.fixture(scope="session")
def case_run(tmp_path_factory):
    """``run(name)``: ``astpe run cases/<name>.toml`` once per session; returns (case, summary,
    output folder). The summary holds the values and the study analyses the plots are drawn from.
    """
    import json
    from pathlib import Path

    from astpe_mdao.case import load_case
    from astpe_mdao.cli import main

    root = Path(__file__).resolve().parents[2]
    done = {}

    def run(name):
        if name not in done:
            out = tmp_path_factory.mktemp(name) / "run"
            main(["run", str(root / "cases" / f"{name}.toml"), "--out", str(out)])
            summary = json.loads((out / "summary.json").read_text())
            done[name] = (load_case(root / "cases" / f"{name}.toml"), summary, out)
        return done[name]

    return run
