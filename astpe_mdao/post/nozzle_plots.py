"""Figure 12-style plot of the scramjet nozzle (SERN) flow: p/p0 contours on the MOC net."""

import numpy as np

from astpe_mdao.post.style import legend_below, save
from astpe_mdao.post.style import plt as _plt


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
    return save(nozzle_pressure_figure(result, levels, length_label), path)


def _flow_region_triangulation(result):
    """Triangulation of the SERN flow region: the net's points and the ramp, cowl and free
    boundary points, by Delaunay, cut to the region between the ramp and the cowl or free
    boundary (the net's own cells leave notches at the ramp)."""
    import matplotlib.tri as mtri

    m = result.mesh
    xw, yw, pw = (np.real(np.asarray(v, dtype=complex)) for v in
                  (result.x_wall, result.y_wall, result.p_wall))
    xc, pc = np.real(np.asarray(result.x_cowl)), np.real(np.asarray(result.p_cowl))
    xf, yf, pf = (np.real(np.asarray(v, dtype=complex)) for v in
                  (result.x_free, result.y_free, np.broadcast_to(result.p_free,
                                                                 np.shape(result.x_free))))
    x = np.concatenate([np.real(m.x), xw, xc, xf])
    y = np.concatenate([np.real(m.y), yw, 0.0 * xc, yf])
    p = np.concatenate([np.real(m.p_p0), pw, pc, pf])
    scale = max(np.ptp(x), np.ptp(y), 1e-300)
    _, keep = np.unique(np.round(np.c_[x, y] / scale, 9), axis=0, return_index=True)
    keep = np.sort(keep)
    x, y, p = x[keep], y[keep], p[keep]
    tri = mtri.Triangulation(x, y)
    cx, cy = x[tri.triangles].mean(axis=1), y[tri.triangles].mean(axis=1)
    tol = 1e-9 * scale
    upper = np.interp(cx, xw, yw)
    x_lip = xc[-1]
    lower = np.where(cx <= x_lip, 0.0, np.interp(cx, xf, yf) if len(xf) else 0.0)
    # beyond the ramp's end: triangles wholly past it (the axes are clipped at x_end)
    past = np.min(x[tri.triangles], axis=1) > xw[-1] + tol
    outside = (cy > upper + tol) | (cy < lower - tol) | past | (cx < xw[0] - tol)
    tri.set_mask(outside)
    return tri, p


def nozzle_pressure_figure(result, levels=24, length_label="h"):
    """The figure of :func:`nozzle_pressure_contours` (arguments as there)."""
    import matplotlib.tri as mtri

    if not hasattr(result, "x_cowl"):
        return _symmetric_nozzle_figure(result, levels)
    plt = _plt()
    m = result.mesh
    x_end = np.real(result.x_wall[-1])
    xw, yw = np.real(result.x_wall), np.real(result.y_wall)
    xf, yf = np.real(result.x_free), np.real(result.y_free)
    y_min = min(0.0, float(np.min(yf))) if len(xf) else 0.0
    y_max = float(np.max(yw))
    height = y_max - y_min
    width = x_end - float(xw[0])
    fig_w = 9.0
    fig, ax = plt.subplots(figsize=(fig_w, max(2.6, 0.8 + 0.75 * fig_w * height / width)))
    tri, p = _flow_region_triangulation(result)
    cs = ax.tricontourf(tri, p, levels=levels, cmap="viridis")
    fig.colorbar(cs, ax=ax, label="p / p0 [-]", fraction=0.04, pad=0.02)
    x, y = np.real(m.x), np.real(m.y)
    net = mtri.Triangulation(x, y, m.triangles[np.min(x[m.triangles], axis=1) <= x_end])
    ax.triplot(net, color="0.85", lw=0.25, alpha=0.5)
    ax.plot([], [], color="0.7", lw=0.8, label="characteristic net")
    ax.plot(xw, yw, "k-", lw=2.5, label="ramp")
    ax.plot(np.real(result.x_cowl[[0, -1]]), [0.0, 0.0], "-", color="0.45", lw=4, label="cowl")
    if len(xf):
        ax.fill_between(np.r_[xf, x_end], np.r_[yf, np.interp(x_end, xf, yf)], y_min,
                        color="0.93", lw=0, label="outside the exhaust (ambient)")
        ax.plot(xf, yf, "r--", lw=1.5, label="free boundary")
    if length_label == "h":
        ax.set_xlabel("x / h [-]")
        ax.set_ylabel("y / h [-]")
    else:
        ax.set_xlabel(f"x from the combustor exit [{length_label}]")
        ax.set_ylabel(f"y from the cowl [{length_label}]")
    ax.set_xlim(float(xw[0]), x_end)
    ax.set_ylim(y_min, y_max)
    ax.set_aspect("equal")
    ax.set_title(f"SERN exhaust: entry Mach number {np.real(result.mach_entry):.3g}, "
                 f"boundary pressure at the lip p/p0 = {np.real(result.p_ext):.3g}", fontsize=10)
    legend_below(ax, ncol=5)
    return fig


def _symmetric_nozzle_figure(result, levels):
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
    fig.colorbar(cs, ax=ax, label="p / p0 [-]", fraction=0.04, pad=0.02)
    ax.plot(xw, yw, "k-", lw=2.5, label="wall")
    ax.axhline(0.0, color="0.5", lw=1, ls="-.", label="plane of symmetry")
    ax.set_xlabel("x / h* [-]")
    ax.set_ylabel("y / h* [-]")
    ax.set_xlim(float(np.min(x)), float(np.max(xw)))
    ax.set_ylim(0.0, 1.02 * float(np.max(yw)))
    ax.set_aspect("equal")
    ax.set_title(f"nozzle with a plane of symmetry: p/p0 on the characteristic net, "
                 f"gamma = {g:g}", fontsize=10)
    legend_below(ax, ncol=2)
    return fig
