"""Shared conventions of the figures that ``astpe run`` writes (matplotlib, Agg backend).

Conventions, applied by every plot function of :mod:`astpe_mdao.post`:

* every axis label ends with its unit in brackets, ``"x [m]"``, ``"p / p_inf [-]"`` (``[-]`` for
  dimensionless quantities), angles in ``[deg]``;
* a plot function ``fun_figure(...)`` builds and returns the :class:`~matplotlib.figure.Figure`
  (tests inspect it), and the writer ``fun(case, values, path)`` saves it with :func:`save`;
* legends sit where they cover no data: outside the axes (:func:`legend_below`,
  :func:`legend_right`) when the data fill the axes;
* one resolution (:data:`DPI`), and the bounding box fitted to the artists on saving, so no text
  is clipped.
"""

from pathlib import Path

DPI = 110
"""Resolution of the written PNG files (dots per inch)."""


def plt():
    """``matplotlib.pyplot`` on the non-interactive Agg backend."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as pyplot

    return pyplot


def save(fig, path, dpi=DPI):
    """Write ``fig`` to ``path`` (format from the suffix), close it and return ``path``."""
    path = Path(path)
    fig.savefig(path, dpi=dpi, bbox_inches="tight", pad_inches=0.08)
    plt().close(fig)
    return path


def legend_below(ax, handles=None, ncol=3, fontsize=8, **kw):
    """Legend centred under ``ax``, below its tick labels and x label, covering none of its data.

    The offset is in points (tick labels, then the x label's lines), so it does not depend on
    the axes' height; call it after ``ax.set_xlabel``.
    """
    from matplotlib.transforms import ScaledTranslation

    args = () if handles is None else (handles, [h.get_label() for h in handles])
    label = ax.xaxis.get_label()
    lines = label.get_text().count("\n") + 1 if label.get_text() else 0
    size = label.get_fontsize()
    tick = ax.xaxis.get_ticklabels()[0].get_fontsize() if ax.xaxis.get_ticklabels() else size
    drop = 8.0 + 1.3 * tick + 1.25 * size * lines  # points
    shift = ScaledTranslation(0.0, -drop / 72.0, ax.figure.dpi_scale_trans)
    kw.setdefault("bbox_to_anchor", (0.5, 0.0))
    kw.setdefault("bbox_transform", ax.transAxes + shift)
    return ax.legend(*args, loc="upper center", ncol=ncol, fontsize=fontsize, frameon=False,
                     **kw)


def legend_right(ax, handles=None, fontsize=8, gap=8.0, **kw):
    """Legend to the right of ``ax``, top-aligned, covering none of its data.

    ``gap`` is the distance from the axes' right edge in points: about 60 clears the tick labels
    and label of a twin y axis on the right.
    """
    from matplotlib.transforms import ScaledTranslation

    args = () if handles is None else (handles, [h.get_label() for h in handles])
    shift = ScaledTranslation(gap / 72.0, 0.0, ax.figure.dpi_scale_trans)
    kw.setdefault("bbox_to_anchor", (1.0, 1.0))
    kw.setdefault("bbox_transform", ax.transAxes + shift)
    return ax.legend(*args, loc="upper left", fontsize=fontsize, frameon=False,
                     borderaxespad=0.0, **kw)
