"""Figure 12-style plot of the scramjet nozzle (SERN) flow: p/p0 contours on the MOC net."""

import numpy as np

from astpe_mdao.post.plots import _plt


def nozzle_pressure_contours(result, path, levels=24, length_label="h"):
    """Filled contours of p/p0 over the characteristic net, with the ramp, cowl, free boundary.

    Parameters
    ----------
    result : SernFlow, NozzleFlow or WallNozzleFlow
        From :func:`~astpe_mdao.propulsion.nozzle.sern.sern_flow`, or the symmetric nozzles of
        :func:`~astpe_mdao.propulsion.nozzle.moc.minimum_length_nozzle` and
        :func:`~astpe_mdao.propulsion.nozzle.analysis.wall_nozzle_flow` (real-valued; their net
        points are triangulated by Delaunay, cut at the wall).
    path : str or Path
        Output image file (format from the suffix, e.g. ``.png``).
    levels : int, optional
        Number of contour levels.
    length_label : str, optional
        How the net's lengths are scaled for the axis labels: ``"h"`` (in units of the entry
        height, lengths divided by h) or a unit such as ``"m"`` (dimensional lengths).

    Returns
    -------
    path
    """
    import matplotlib.tri as mtri

    if not hasattr(result, "x_cowl"):
        return _symmetric_nozzle_contours(result, path, levels)
    plt = _plt()
    m = result.mesh
    x, y, p = (np.real(np.asarray(v)) for v in (m.x, m.y, m.p_p0))
    x_end = np.real(result.x_wall[-1])
    t = m.triangles[np.min(x[m.triangles], axis=1) <= x_end]  # drawn up to the ramp end
    tri = mtri.Triangulation(x, y, t)
    fig, ax = plt.subplots(figsize=(9, 4))
    cs = ax.tricontourf(tri, p, levels=levels, cmap="viridis")
    fig.colorbar(cs, ax=ax, label="p / p0")
    ax.triplot(tri, color="w", lw=0.2, alpha=0.4)
    ax.plot(np.real(result.x_wall), np.real(result.y_wall), "k-", lw=2.5, label="ramp")
    ax.plot(np.real(result.x_cowl[[0, -1]]), [0.0, 0.0], "k-", lw=4, label="cowl")
    if len(result.x_free):
        ax.plot(np.real(result.x_free), np.real(result.y_free), "r--", lw=1.5,
                label="free boundary")
    if length_label == "h":
        ax.set_xlabel("x / h")
        ax.set_ylabel("y / h")
    else:
        ax.set_xlabel(f"x from the combustor exit, {length_label}")
        ax.set_ylabel(f"y from the cowl, {length_label}")
    ax.set_xlim(0.0, x_end)
    ax.set_aspect("equal")
    ax.set_title(f"SERN exhaust: M_c = {np.real(result.mach_entry):.3g}, "
                 f"p_boundary/p0 at the lip = {np.real(result.p_ext):.3g}")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(0.0, -0.18), ncol=3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def _symmetric_nozzle_contours(result, path, levels):
    """p/p0 contours of a nozzle with a plane of symmetry (design or given-wall mode)."""
    import matplotlib.tri as mtri

    from astpe_mdao.gasdynamics import isentropic

    plt = _plt()
    m = result.mesh
    g = float(np.real(np.asarray(getattr(result, "gamma", 1.4))))
    xw, yw = (np.real(np.asarray(v)) for v in (result.x_wall, result.y_wall))
    x = np.concatenate([np.real(m.x), xw])
    y = np.concatenate([np.real(m.y), yw])
    mach = np.concatenate([np.real(m.mach), np.real(np.asarray(result.mach_wall))])
    p = 1.0 / np.real(isentropic(mach, g).p0_p)
    tri = mtri.Triangulation(x, y)
    # drop the triangles outside the wall (Delaunay fills the convex hull)
    cx, cy = x[tri.triangles].mean(axis=1), y[tri.triangles].mean(axis=1)
    tri.set_mask(cy > np.interp(cx, xw, yw) + 1e-9)
    fig, ax = plt.subplots(figsize=(9, 4))
    cs = ax.tricontourf(tri, p, levels=levels, cmap="viridis")
    fig.colorbar(cs, ax=ax, label="p / p0")
    ax.plot(xw, yw, "k-", lw=2.5, label="wall")
    ax.axhline(0.0, color="0.5", lw=1, ls="-.", label="plane of symmetry")
    ax.set_xlabel("x / h*")
    ax.set_ylabel("y / h*")
    ax.set_aspect("equal")
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
