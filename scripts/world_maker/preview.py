"""preview.png: a picture of a world for humans (routes, stations, obstacles, loads)."""
from __future__ import annotations

from pathlib import Path
from typing import List, Sequence, Tuple

import numpy as np

from .grid import box_corners, support
from .spec import RES, Obstacle, Point, Section, WorldSpec, mark_indices, unit


SECTION_COLOURS = ["#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#bcbd22"]
ONLY_SOME_COLOUR = "#1f4fd8"
LANE_OFFSET = 0.15           # preview only: routes drawn this far right of their centre line


def lane(poly: np.ndarray, offset: float) -> np.ndarray:
    """The polyline shifted `offset` to the right of travel (vertex normals averaged)."""
    d = np.array([unit(b - a) for a, b in zip(poly[:-1], poly[1:])])
    nrm = np.c_[d[:, 1], -d[:, 0]]
    vn = np.vstack([nrm[:1], nrm[:-1] + nrm[1:], nrm[-1:]])
    vn = np.array([unit(v) for v in vn])
    return poly + offset * vn


def arrow_points(poly: np.ndarray, every: float) -> List[Tuple[np.ndarray, np.ndarray]]:
    seg = np.linalg.norm(np.diff(poly, axis=0), axis=1)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    total = cum[-1]
    n = max(1, int(total // every))
    out = []
    for k in range(n):
        s = (k + 0.5) * total / n
        i = min(int(np.searchsorted(cum, s, side="right")) - 1, len(seg) - 1)
        t = unit(poly[i + 1] - poly[i])
        out.append((poly[i] + t * (s - cum[i]), t))
    return out


def obstacle_patch(o: Obstacle, colour: str):
    from matplotlib.patches import Circle, Polygon
    if o.shape == "cylinder":
        return Circle((o.x, o.y), o.radius, facecolor=colour, edgecolor="black", lw=0.6, zorder=5)
    return Polygon(box_corners(o.x, o.y, o.yaw, o.length, o.width), closed=True,
                   facecolor=colour, edgecolor="black", lw=0.6, zorder=5)


def draw_body(ax, p: Sequence[float], body: Point, colour: str, label: str) -> None:
    from matplotlib.patches import Polygon
    ax.add_patch(Polygon(box_corners(p[0], p[1], p[2], body[0], body[1]), closed=True,
                         facecolor=colour, edgecolor="black", lw=0.8, alpha=0.9, zorder=6,
                         label=label))


def draw_loop_preview(spec: WorldSpec, grid: np.ndarray, built: List[Section], path: Path,
                      body: Point) -> None:
    """A loop world: the one loop every section drives, the station, the marked waypoints."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    fig, ax = plt.subplots(figsize=(14.0, 8.0))
    ax.imshow(np.where(grid, 0.42, 1.0), cmap="gray", vmin=0.0, vmax=1.0, origin="lower",
              extent=(0, grid.shape[1] * RES, 0, grid.shape[0] * RES), interpolation="nearest")
    sec = built[0]
    colour = SECTION_COLOURS[0]
    poly = sec.polyline
    ax.plot(poly[:, 0], poly[:, 1], color=colour, lw=2.2, zorder=3, solid_capstyle="round")
    ax.plot(poly[1:-1, 0], poly[1:-1, 1], "o", color=colour, ms=2.5, zorder=3)
    for p, t in arrow_points(poly, 3.0):
        ax.annotate("", xy=p + 0.4 * t, xytext=p - 0.4 * t, zorder=4,
                    arrowprops=dict(arrowstyle="-|>", color=colour, lw=1.6, mutation_scale=13))
    names = f"{built[0].spec.name}-{built[-1].spec.name[-1]}" if len(built) > 1 else sec.spec.name
    handles = [Line2D([], [], color=colour, lw=2.2, marker=">", ms=6,
                      label=f"{names}: the same loop, {sec.spec.origin} \u2192 "
                            f"{sec.spec.to}, {sec.length:.1f} m, {len(sec.waypoints)} wp")]
    for label, i in mark_indices(spec, built):
        x, y = sec.waypoints[i]
        if label in spec.route_only:
            ax.scatter([x], [y], s=90, c="white", edgecolors="black", linewidths=0.8, zorder=7)
            ax.text(x, y + 0.35, label, ha="center", va="bottom", fontsize=7, zorder=8)
            continue
        ax.scatter([x], [y], s=260, c="#ffd700", edgecolors="black", linewidths=0.8, zorder=7)
        ax.text(x, y, label, ha="center", va="center", fontsize=8, fontweight="bold", zorder=8)
    paper_marks = [m[0] for m in spec.marks if m[0] not in spec.route_only]
    if paper_marks:
        handles.append(Line2D([], [], ls="", marker="o", ms=11, mfc="#ffd700", mec="black",
                              label="waypoints " + ", ".join(paper_marks)))
    if spec.route_only:
        handles.append(Line2D([], [], ls="", marker="o", ms=7, mfc="white", mec="black",
                              label="route points " + ", ".join(spec.route_only) + " (via goals for move_base)"))
    draw_body(ax, sec.prev, body, "#2ca02c", "station")
    handles.append(Patch(facecolor="#2ca02c", edgecolor="black",
                         label="station: start and end of every loop (SGV body)"))
    ax.annotate("station", (sec.prev[0], sec.prev[1] - body[1] / 2), xytext=(0, -4),
                textcoords="offset points", ha="center", va="top", fontsize=8, zorder=8)
    for o in spec.obstacles:
        ax.add_patch(obstacle_patch(o, "black"))
        leg = f" ({o.leg[0]} \u2192 {o.leg[1]})" if o.leg else ""
        ax.annotate(o.ident + leg, (o.x, o.y + support(o, np.array([0.0, 1.0]))),
                    xytext=(0, 4), textcoords="offset points", ha="center", va="bottom",
                    fontsize=8, zorder=8)
    if spec.obstacles:
        handles.append(Patch(facecolor="black", label="unexpected obstacle (all sections)"))
    handles.append(Patch(facecolor=str(0.42), label="static map (walls, benches, cabinets)"))
    ax.set_title(f"{spec.name} (paper {spec.paper}): {len(built)} sections, each the "
                 f"{sec.length:.1f} m loop", fontsize=11)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_xlim(0, spec.size[0])
    ax.set_ylim(0, spec.size[1])
    ax.set_aspect("equal")
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8,
              frameon=False)
    if spec.table_notes:
        ax.text(1.02, 0.55, "\n".join(["load sets (table5_container stacks, x, y from P):"]
                                      + spec.table_notes),
                transform=ax.transAxes, fontsize=7, va="top", family="monospace")
    fig.savefig(path, dpi=90, bbox_inches="tight", metadata={"Software": None})
    plt.close(fig)


def draw_preview(spec: WorldSpec, grid: np.ndarray, built: List[Section], path: Path,
                 body: Point) -> None:
    if spec.loop:
        draw_loop_preview(spec, grid, built, path, body)
        return
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    aspect = spec.size[0] / spec.size[1]
    wide = aspect > 2.0
    figsize = (11.0, 4.2) if wide else (7.5, 9.0) if aspect < 0.75 else (14.0, 8.0)
    fig, ax = plt.subplots(figsize=figsize)
    ax.imshow(np.where(grid, 0.42, 1.0), cmap="gray", vmin=0.0, vmax=1.0, origin="lower",
              extent=(0, grid.shape[1] * RES, 0, grid.shape[0] * RES), interpolation="nearest")
    handles = []
    for k, sec in enumerate(built):
        colour = SECTION_COLOURS[k % len(SECTION_COLOURS)]
        poly = lane(sec.polyline, LANE_OFFSET if len(built) > 1 else 0.0)
        ax.plot(poly[:, 0], poly[:, 1], color=colour, lw=2.2, zorder=3, solid_capstyle="round")
        ax.plot(poly[1:-1, 0], poly[1:-1, 1], "o", color=colour, ms=2.5, zorder=3)
        for p, t in arrow_points(poly, 3.5):
            ax.annotate("", xy=p + 0.45 * t, xytext=p - 0.45 * t, zorder=4,
                        arrowprops=dict(arrowstyle="-|>", color=colour, lw=1.6,
                                        mutation_scale=13))
        handles.append(Line2D([], [], color=colour, lw=2.2, marker=">", ms=6,
                              label=f"{sec.spec.name}: {sec.spec.origin} \u2192 {sec.spec.to}, "
                                    f"{sec.length:.1f} m, {len(sec.waypoints)} wp"))
    for k, sec in enumerate(built[:-1]):
        ax.scatter([sec.goal[0]], [sec.goal[1]], s=260, c="#ffd700", edgecolors="black",
                   linewidths=0.8, zorder=7)
        ax.text(sec.goal[0], sec.goal[1], str(k + 1), ha="center", va="center", fontsize=8,
                fontweight="bold", zorder=8)
    draw_body(ax, built[0].prev, body, "#2ca02c", "start")
    draw_body(ax, built[-1].goal, body, "#d62728", "end")
    handles += [Patch(facecolor="#2ca02c", edgecolor="black", label="start (SGV body)"),
                Patch(facecolor="#d62728", edgecolor="black", label="end (SGV body)")]
    if len(built) > 1:
        handles.append(Line2D([], [], ls="", marker="o", ms=11, mfc="#ffd700", mec="black",
                              label="stations 1-5"))
    some = False
    for o in spec.obstacles:
        colour = ONLY_SOME_COLOUR if o.sections else "black"
        some |= bool(o.sections)
        ax.add_patch(obstacle_patch(o, colour))
        ax.annotate(o.ident, (o.x, o.y), xytext=(6, 6), textcoords="offset points", fontsize=7,
                    zorder=8)
    if spec.obstacles:
        handles.append(Patch(facecolor="black", label="unexpected obstacle (all sections)"))
    if some:
        only = sorted({s for o in spec.obstacles if o.sections for s in o.sections})
        handles.append(Patch(facecolor=ONLY_SOME_COLOUR, edgecolor="black",
                             label=f"unexpected obstacle, only on section {', '.join(only)}"))
    handles.append(Patch(facecolor=str(0.42), label="static map (walls, racks)"))
    total = sum(s.length for s in built)
    ax.set_title(f"{spec.name} (paper {spec.paper}): {len(built)} section"
                 f"{'s' if len(built) > 1 else ''}, {total:.1f} m of route", fontsize=11)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_xlim(0, spec.size[0])
    ax.set_ylim(0, spec.size[1])
    ax.set_aspect("equal")
    if wide:
        ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.22), ncol=3,
                  fontsize=8, frameon=False)
    else:
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8,
                  frameon=False)
    if len(built) > 1:
        ax.text(0.0, -0.07 if not wide else -0.45, f"routes drawn {LANE_OFFSET} m right of their"
                " centre line so shared stretches stay visible", transform=ax.transAxes,
                fontsize=7, va="top")
    fig.savefig(path, dpi=90, bbox_inches="tight", metadata={"Software": None})
    plt.close(fig)


# ----------------------------------------------------------------------------------------------
