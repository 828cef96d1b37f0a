"""A picture of one footprint's GIS analysis (the `plan` command): original and removed
vertices, fitted ellipse or arcs, inside and outside contours, and the pieces by name."""

import numpy as np

from .contours import contours


def _rings(geom):
    for poly in getattr(geom, "geoms", [geom]):
        if poly is None or poly.is_empty:
            continue
        yield np.asarray(poly.exterior.coords)
        for r in poly.interiors:
            yield np.asarray(r.coords)


def plot_analysis(source_geom, analysis, path, title="", wall=0.3):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon as MplPolygon

    fig, ax = plt.subplots(figsize=(8, 8), dpi=120)
    cont = contours(analysis.geometry, wall)
    colours = plt.cm.tab20(np.linspace(0, 1, max(len(analysis.pieces), 1)))
    for colour, p in zip(colours, analysis.pieces):
        ax.add_patch(
            MplPolygon(p.corners, closed=True, facecolor=colour, alpha=0.45, edgecolor="k", lw=0.8)
        )
        if p.full_corners:
            ax.add_patch(
                MplPolygon(
                    p.full_corners, closed=True, fill=False, ls=":", edgecolor=colour, lw=1.5
                )
            )
        ax.text(
            *p.centre,
            f"{p.name}\n{p.length:.1f} x {p.width:.1f}",
            ha="center",
            va="center",
            fontsize=8,
        )
    for geom, style, label in (
        (cont.outside, dict(color="tab:red", lw=1), "outside contour"),
        (cont.inside, dict(color="tab:blue", lw=1), "inside contour"),
        (analysis.geometry, dict(color="k", lw=1.6), "cleaned footprint"),
    ):
        first = True
        for ring in _rings(geom) if geom is not None else []:
            ax.plot(ring[:, 0], ring[:, 1], label=label if first else None, **style)
            first = False
    src = np.vstack(list(_rings(source_geom)))
    ax.plot(src[:, 0], src[:, 1], "o", ms=3, color="0.4", label="original vertices")
    if analysis.removed_vertices:
        rv = np.asarray(analysis.removed_vertices)
        ax.plot(
            rv[:, 0], rv[:, 1], "x", ms=9, mew=2, color="tab:orange", label="removed flat vertices"
        )
    if analysis.ellipse is not None:
        e = analysis.ellipse
        pts = e.points(240)
        ax.plot(
            np.r_[pts[:, 0], pts[0, 0]],
            np.r_[pts[:, 1], pts[0, 1]],
            "--",
            color="tab:green",
            label=f"fitted ellipse a={e.a:.2f} b={e.b:.2f} rms={e.residual:.3f} m",
        )
    for arc in analysis.arcs:
        t = np.linspace(0, 2 * np.pi, 180)
        ax.plot(
            arc.cx + arc.r * np.cos(t), arc.cy + arc.r * np.sin(t), ":", color="tab:green", lw=0.8
        )
    info = [f"class: {analysis.footprint_class}"]
    if analysis.turn_string:
        info.append(f"turns: {analysis.turn_string}")
    info.append(f"pieces: {len(analysis.pieces)}   max snap: {analysis.max_snap_m:.3f} m")
    ax.set_title((title + "\n" if title else "") + "   ".join(info), fontsize=9)
    ax.set_aspect("equal")
    ax.legend(loc="upper left", fontsize=7, framealpha=0.8)
    ax.grid(True, lw=0.3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path
