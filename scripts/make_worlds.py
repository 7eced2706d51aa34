#!/usr/bin/env python3
"""Generate the simulation worlds of worlds/: obstacle (paper Fig. 2), corridor (Fig. 3),
warehouse (Fig. 10, Table 2) and lab (§V-D, Figs 13, 20, 21, Table 3).

Each world gets map.yaml + map.png (map_server format, 0.05 m/pixel, white 254 free, black 0
occupied), scenario.yaml (the format of worlds/README.md) and preview.png (a picture for humans).
The output is deterministic: the same script gives the same bytes.

Before writing anything the script checks every world and stops (SystemExit, naming the world,
section and point) when a check fails:
  * start, every waypoint and every goal in free space, >= 0.75 m from static occupied cells;
  * consecutive waypoints (the previous stop first) <= 3.0 m apart;
  * the straight segments between them >= 0.6 m from static occupied cells;
  * the vehicle's body (config/sgv.yaml) fits with margin at every stop;
  * every unexpected obstacle in free space, on the route of a section where it is present, and
    leaving enough free width beside it on at least one side of that route;
  * section lengths close to their targets (Table 2's general-DWA distances for the warehouse);
  * every load on the deck, resting on it or on another load, no two overlapping;
  * the warehouse load set gives Table 2's real CoM_g;
  * the lab's six load sets (stacked table5_container) give Table 3's total mass and real CoM_g.
Clearances come from a Euclidean distance map of the static occupancy grid, computed here in numpy
(exact separable transform: column pass, then a brute-force row pass).

Run with /usr/bin/python3 (numpy, matplotlib, python3-yaml and the standard library only).
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np
import yaml
from PIL import Image

REPO = Path(__file__).resolve().parent.parent
RES = 0.05                   # m per pixel
FREE_VALUE, OCC_VALUE = 254, 0

# Check thresholds (m).
WAYPOINT_CLEARANCE = 0.75    # start, waypoints, goals to static occupied cells
SEGMENT_CLEARANCE = 0.60     # straight segments between consecutive waypoints
MAX_WAYPOINT_GAP = 3.0       # consecutive waypoints
OBSTACLE_SIDE_WIDTH = 1.3    # free width beside an unexpected obstacle, on at least one side
ON_ROUTE_TOL = 0.10          # an obstacle is "on" a route when its centre is this close to it
STOP_BODY_MARGIN = 0.10      # free margin around the vehicle body at every stop
OBSTACLE_STOP_GAP = 2.0      # obstacle footprint to the stops of sections where it is present
LENGTH_TOL = 0.15            # relative tolerance on section lengths
COM_TOL = 0.01               # m, warehouse CoM_g vs Table 2's real CoM_g
COM_TOL_TABLE3 = 0.005       # m, lab CoM_g vs Table 3's real CoM_g
MIN_WALL = 0.15              # outer wall thickness at least this

Point = Tuple[float, float]


# ----------------------------------------------------------------------------------------------
# World description
# ----------------------------------------------------------------------------------------------

@dataclass
class Rect:
    """Axis-aligned rectangle in metres."""
    x0: float
    y0: float
    x1: float
    y1: float


@dataclass
class Obstacle:
    """An unexpected obstacle (not in map.png)."""
    ident: str                       # for messages and the preview
    shape: str                       # "box" or "cylinder"
    x: float
    y: float
    height: float = 1.0
    yaw: float = 0.0                 # box only
    length: float = 0.0              # box only, along its yaw
    width: float = 0.0               # box only
    radius: float = 0.0              # cylinder only
    sections: Optional[List[str]] = None   # present on these sections; None: all
    on_routes: List[str] = field(default_factory=list)  # must also sit on these sections' routes
    leg: Optional[Tuple[str, str]] = None  # loop worlds: between these marks ("station": the
    #                                        section's start or end) on the route
    note: str = ""                   # YAML comment


@dataclass
class SectionSpec:
    """One section: the corners of its route (goal last) and its load set."""
    name: str
    origin: str                      # `from` label
    to: str                          # `to` label
    corners: List[Point]             # interior corners, then the goal; rounded with the radius
    loads: List[dict]
    load_notes: List[str] = field(default_factory=list)   # one YAML comment per load ("" none)
    target_length: Optional[float] = None
    target_note: str = ""


@dataclass
class WorldSpec:
    name: str
    paper: str                       # e.g. "Fig. 2"
    description: str
    header: List[str]                # scenario.yaml comment lines
    size: Point                      # map size, m
    free: List[Rect]                 # carved out of solid
    solid: List[Rect]                # then filled again (racks, blocks)
    vehicle: str
    start: Point
    turn_radius: float
    max_step: float                  # waypoint spacing on straights, m
    sections: List[SectionSpec]
    obstacles: List[Obstacle]
    side_width_both: Optional[float] = None   # if set, both sides of each obstacle need this
    need_turns: Tuple[bool, bool] = (False, False)  # (left, right) turns required somewhere
    loop: bool = False               # every section drives the same closed loop (stop to stop)
    marks: List[Tuple[str, Point]] = field(default_factory=list)  # named route points in route
    #                                  order (each snapped to the nearest waypoint after the
    #                                  previous mark): the preview and YAML show them
    route_only: Tuple[str, ...] = ()  # marks that are not the paper's waypoints: via points that
    #                                  keep a shortest-path global planner (move_base's navfn,
    #                                  which sees only the goals) on the route
    table_notes: List[str] = field(default_factory=list)  # preview only: lines under the legend


@dataclass
class Section:
    """A built section: its waypoints and poses, rounded as written."""
    spec: SectionSpec
    prev: Tuple[float, float, float]  # the stop it leaves (x, y, yaw)
    waypoints: np.ndarray            # (n, 2), goal last
    goal: Tuple[float, float, float]

    @property
    def polyline(self) -> np.ndarray:
        return np.vstack([[self.prev[0], self.prev[1]], self.waypoints])

    @property
    def length(self) -> float:
        return float(np.sum(np.linalg.norm(np.diff(self.polyline, axis=0), axis=1)))


class WorldError(SystemExit):
    pass


def fail(world: str, where: str, msg: str) -> None:
    raise WorldError(f"make_worlds: {world}: {where}: {msg}")


# ----------------------------------------------------------------------------------------------
# Routes
# ----------------------------------------------------------------------------------------------

def unit(v: np.ndarray) -> np.ndarray:
    n = float(np.linalg.norm(v))
    return v / n if n > 0 else v


def heading(a: Sequence[float], b: Sequence[float]) -> float:
    return math.atan2(b[1] - a[1], b[0] - a[0])


def wrap(angle: float) -> float:
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def subdivide(a: np.ndarray, b: np.ndarray, max_step: float) -> List[np.ndarray]:
    """Points after a up to and including b, evenly spaced, at most max_step apart."""
    n = max(1, math.ceil(float(np.linalg.norm(b - a)) / max_step - 1e-9))
    return [a + (b - a) * (k / n) for k in range(1, n + 1)]


def corner_arc(prev: np.ndarray, corner: np.ndarray, nxt: np.ndarray, radius: float,
               n_chords: int = 4) -> Tuple[np.ndarray, List[np.ndarray]]:
    """Round the corner with a circular arc: (entry tangent point, points after it to the exit)."""
    d_in, d_out = unit(corner - prev), unit(nxt - corner)
    turn = math.atan2(d_in[0] * d_out[1] - d_in[1] * d_out[0], float(np.dot(d_in, d_out)))
    cut = radius * math.tan(abs(turn) / 2.0)
    entry = corner - d_in * cut
    side = 1.0 if turn > 0 else -1.0                 # left turn: centre on the left
    normal = np.array([-d_in[1], d_in[0]]) * side
    centre = entry + normal * radius
    a0 = math.atan2(entry[1] - centre[1], entry[0] - centre[0])
    pts = [centre + radius * np.array([math.cos(a0 + turn * k / n_chords),
                                       math.sin(a0 + turn * k / n_chords)])
           for k in range(1, n_chords + 1)]
    return entry, pts


def build_route(world: str, sec: str, start: Point, corners: Sequence[Point], radius: float,
                max_step: float) -> np.ndarray:
    """Waypoints from start (excluded) through rounded corners to the goal (last)."""
    verts = [np.asarray(start, float)] + [np.asarray(c, float) for c in corners]
    out: List[np.ndarray] = []
    cursor = verts[0]
    for i in range(1, len(verts) - 1):
        entry, arc = corner_arc(verts[i - 1], verts[i], verts[i + 1], radius)
        if np.dot(entry - cursor, verts[i] - verts[i - 1]) < 0:
            fail(world, f"section {sec}", f"corner {tuple(verts[i])} too close to the previous "
                 f"one for a {radius} m turn radius")
        if np.linalg.norm(entry - cursor) > 1e-6:
            out += subdivide(cursor, entry, max_step)
        out += arc
        cursor = arc[-1]
    out += subdivide(cursor, verts[-1], max_step)
    return np.round(np.array(out), 3)


def build_sections(spec: WorldSpec) -> List[Section]:
    built: List[Section] = []
    first = spec.sections[0].corners[0]
    prev = (spec.start[0], spec.start[1], round(heading(spec.start, first), 6))
    for s in spec.sections:
        wps = build_route(spec.name, s.name, prev[:2], s.corners, spec.turn_radius, spec.max_step)
        src = wps[-2] if len(wps) > 1 else np.array(prev[:2])
        goal = (float(wps[-1][0]), float(wps[-1][1]), round(heading(src, wps[-1]), 6))
        built.append(Section(s, prev, wps, goal))
        prev = goal
    return built


def mark_indices(spec: WorldSpec, built: List[Section]) -> List[Tuple[str, int]]:
    """The marks as indices of the first section's waypoints: the nearest waypoint to each, after
    the previous mark's (a loop passes some places twice)."""
    wps = built[0].waypoints
    out, first = [], 0
    for label, p in spec.marks:
        i = first + int(np.argmin(np.linalg.norm(wps[first:] - np.asarray(p), axis=1)))
        out.append((label, i))
        first = i + 1
    return out


def turns_of(sec: Section) -> List[float]:
    """Signed heading changes (rad, left positive) at each polyline vertex."""
    p = sec.polyline
    hd = [heading(p[i], p[i + 1]) for i in range(len(p) - 1)]
    return [wrap(hd[i + 1] - hd[i]) for i in range(len(hd) - 1)]


# ----------------------------------------------------------------------------------------------
# Occupancy grid, distance map, PNG
# ----------------------------------------------------------------------------------------------

def cells(v: float) -> int:
    return int(round(v / RES))


def build_grid(spec: WorldSpec) -> np.ndarray:
    """Occupancy (True = occupied), row 0 = lowest y (map frame), column 0 = lowest x."""
    grid = np.ones((cells(spec.size[1]), cells(spec.size[0])), dtype=bool)
    for r in spec.free:
        grid[cells(r.y0):cells(r.y1), cells(r.x0):cells(r.x1)] = False
    for r in spec.solid:
        grid[cells(r.y0):cells(r.y1), cells(r.x0):cells(r.x1)] = True
    return grid


def distance_map(occ: np.ndarray, chunk: int = 8) -> np.ndarray:
    """Exact Euclidean distance (m) from each cell centre to the nearest occupied cell centre."""
    h, w = occ.shape
    rows = np.repeat(np.arange(h, dtype=float)[:, None], w, axis=1)
    before = np.maximum.accumulate(np.where(occ, rows, -np.inf), axis=0)
    after = np.minimum.accumulate(np.where(occ, rows, np.inf)[::-1], axis=0)[::-1]
    g2 = np.minimum(np.minimum(rows - before, after - rows), float(h + w)) ** 2
    xs = np.arange(w, dtype=float)
    dx2 = (xs[:, None] - xs[None, :]) ** 2
    d2 = np.empty((h, w))
    for r0 in range(0, h, chunk):
        d2[r0:r0 + chunk] = (g2[r0:r0 + chunk, None, :] + dx2[None, :, :]).min(axis=2)
    return np.sqrt(d2) * RES


def clearance_at(dist: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """Conservative distance (m) from points to occupied space: cell-centre distance minus a
    cell diagonal (the point may sit anywhere in its cell, the obstacle anywhere in its own)."""
    pts = np.atleast_2d(pts)
    j = np.clip(np.floor(pts[:, 0] / RES).astype(int), 0, dist.shape[1] - 1)
    i = np.clip(np.floor(pts[:, 1] / RES).astype(int), 0, dist.shape[0] - 1)
    return dist[i, j] - RES * math.sqrt(2.0)


def occupied_at(grid: np.ndarray, pts: np.ndarray) -> np.ndarray:
    pts = np.atleast_2d(pts)
    j = np.floor(pts[:, 0] / RES).astype(int)
    i = np.floor(pts[:, 1] / RES).astype(int)
    outside = (i < 0) | (j < 0) | (i >= grid.shape[0]) | (j >= grid.shape[1])
    res = np.ones(len(pts), dtype=bool)
    res[~outside] = grid[i[~outside], j[~outside]]
    return res


def write_gray_png(path: Path, img: np.ndarray) -> None:
    """8-bit grayscale PNG (Pillow), img rows top first."""
    Image.fromarray(img.astype(np.uint8), mode="L").save(path, optimize=True)


def read_gray_png(path: Path) -> np.ndarray:
    return np.asarray(Image.open(path).convert("L"))


def grid_image(grid: np.ndarray) -> np.ndarray:
    return np.flipud(np.where(grid, OCC_VALUE, FREE_VALUE).astype(np.uint8))


# ----------------------------------------------------------------------------------------------
# Footprints
# ----------------------------------------------------------------------------------------------

def box_corners(x: float, y: float, yaw: float, length: float, width: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    local = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]]) * [length / 2.0, width / 2.0]
    return local @ np.array([[c, s], [-s, c]]) + [x, y]


def footprint_mask(shape: Tuple[int, int], o: Obstacle, grow: float = 0.0) -> np.ndarray:
    """Cells whose centres lie in the obstacle's footprint grown by `grow` metres."""
    h, w = shape
    yy, xx = np.mgrid[0:h, 0:w]
    px, py = (xx + 0.5) * RES - o.x, (yy + 0.5) * RES - o.y
    if o.shape == "cylinder":
        return px ** 2 + py ** 2 <= (o.radius + grow) ** 2
    c, s = math.cos(o.yaw), math.sin(o.yaw)
    u, v = c * px + s * py, -s * px + c * py
    return (np.abs(u) <= o.length / 2 + grow) & (np.abs(v) <= o.width / 2 + grow)


def body_mask(shape: Tuple[int, int], pose: Tuple[float, float, float], length: float,
              width: float, grow: float) -> np.ndarray:
    o = Obstacle("body", "box", pose[0], pose[1], yaw=pose[2], length=length, width=width)
    return footprint_mask(shape, o, grow)


def support(o: Obstacle, direction: np.ndarray) -> float:
    """Half-extent of the obstacle's footprint along a unit direction."""
    if o.shape == "cylinder":
        return o.radius
    c, s = math.cos(o.yaw), math.sin(o.yaw)
    return (abs(direction[0] * c + direction[1] * s) * o.length / 2
            + abs(-direction[0] * s + direction[1] * c) * o.width / 2)


def present_on(o: Obstacle, section: str) -> bool:
    return o.sections is None or section in o.sections


# ----------------------------------------------------------------------------------------------
# Checks
# ----------------------------------------------------------------------------------------------

def closest_on_polyline(poly: np.ndarray, p: np.ndarray) -> Tuple[float, np.ndarray, np.ndarray]:
    """(distance, closest point, unit tangent there)."""
    best = (math.inf, poly[0], np.array([1.0, 0.0]))
    for a, b in zip(poly[:-1], poly[1:]):
        ab = b - a
        t = float(np.clip(np.dot(p - a, ab) / max(float(np.dot(ab, ab)), 1e-12), 0.0, 1.0))
        q = a + t * ab
        d = float(np.linalg.norm(p - q))
        if d < best[0]:
            best = (d, q, unit(ab))
    return best


def check_points(spec: WorldSpec, dist: np.ndarray, built: List[Section]) -> None:
    c = float(clearance_at(dist, np.array(spec.start))[0])
    if c < WAYPOINT_CLEARANCE:
        fail(spec.name, "start", f"{spec.start} is {c:.2f} m from static occupied space "
             f"(need >= {WAYPOINT_CLEARANCE})")
    for sec in built:
        poly = sec.polyline
        for k, p in enumerate(poly[1:], start=1):
            what = "goal" if k == len(poly) - 1 else f"waypoint {k}"
            c = float(clearance_at(dist, p)[0])
            if c < WAYPOINT_CLEARANCE:
                fail(spec.name, f"section {sec.spec.name} {what}", f"({p[0]}, {p[1]}) is "
                     f"{c:.2f} m from static occupied space (need >= {WAYPOINT_CLEARANCE})")
            gap = float(np.linalg.norm(p - poly[k - 1]))
            if gap > MAX_WAYPOINT_GAP:
                fail(spec.name, f"section {sec.spec.name} {what}", f"({p[0]}, {p[1]}) is {gap:.2f}"
                     f" m after the previous point (max {MAX_WAYPOINT_GAP})")
            n = max(2, int(math.ceil(gap / (RES / 2))) + 1)
            seg = poly[k - 1] + np.linspace(0, 1, n)[:, None] * (p - poly[k - 1])
            cs = clearance_at(dist, seg)
            if cs.min() < SEGMENT_CLEARANCE:
                q = seg[int(np.argmin(cs))]
                fail(spec.name, f"section {sec.spec.name} segment to {what}", f"passes "
                     f"({q[0]:.2f}, {q[1]:.2f}) at {cs.min():.2f} m from static occupied space "
                     f"(need >= {SEGMENT_CLEARANCE})")


def check_headings(spec: WorldSpec, built: List[Section]) -> None:
    """No section has to start by turning round, and the required turn directions occur."""
    lefts = rights = False
    for sec in built:
        dep = heading(sec.prev[:2], sec.waypoints[0])
        if abs(wrap(dep - sec.prev[2])) > math.radians(30):
            fail(spec.name, f"section {sec.spec.name}", f"leaves its stop at "
                 f"{math.degrees(dep):.0f} deg, arriving yaw {math.degrees(sec.prev[2]):.0f}")
        t = turns_of(sec)
        lefts |= sum(x for x in t if x > 0) > math.radians(60)
        rights |= sum(-x for x in t if x < 0) > math.radians(60)
        last = heading(sec.waypoints[-2] if len(sec.waypoints) > 1 else sec.prev[:2],
                       sec.waypoints[-1])
        if abs(wrap(last - sec.goal[2])) > 1e-4:
            fail(spec.name, f"section {sec.spec.name} goal", "yaw is not the arrival direction")
    if spec.need_turns[0] and not lefts:
        fail(spec.name, "routes", "no left turn")
    if spec.need_turns[1] and not rights:
        fail(spec.name, "routes", "no right turn")


def check_lengths(spec: WorldSpec, built: List[Section]) -> None:
    for sec in built:
        t = sec.spec.target_length
        if t is not None and abs(sec.length - t) > LENGTH_TOL * t:
            fail(spec.name, f"section {sec.spec.name}", f"route length {sec.length:.2f} m is not "
                 f"within {LENGTH_TOL:.0%} of {t} m")


def check_stops(spec: WorldSpec, grid: np.ndarray, built: List[Section], body: Point) -> None:
    """The vehicle's body, grown by a margin, is in free space (and clear of obstacles present)."""
    stops = [("start", built[0].prev, [built[0].spec.name])]
    for i, sec in enumerate(built):
        users = [sec.spec.name] + ([built[i + 1].spec.name] if i + 1 < len(built) else [])
        stops.append((f"section {sec.spec.name} goal", sec.goal, users))
    for label, pose, users in stops:
        m = body_mask(grid.shape, pose, body[0], body[1], STOP_BODY_MARGIN)
        if (m & grid).any():
            fail(spec.name, label, f"vehicle body at ({pose[0]}, {pose[1]}) is within "
                 f"{STOP_BODY_MARGIN} m of static occupied space")
        for o in spec.obstacles:
            if any(present_on(o, u) for u in users):
                near = footprint_mask(grid.shape, o, OBSTACLE_STOP_GAP)
                if (near & body_mask(grid.shape, pose, body[0], body[1], 0.0)).any():
                    fail(spec.name, label, f"obstacle {o.ident} is within {OBSTACLE_STOP_GAP} m "
                         "of the vehicle parked there")


def side_widths(grid: np.ndarray, o: Obstacle, tangent: np.ndarray,
                others: Sequence[Obstacle], reach: float) -> Tuple[float, float]:
    """Free width (m) from the obstacle's edge to the nearest blocked cell, left and right of the
    route: the least over the obstacle's extent along the route, widened by `reach` each way (so
    an aisle mouth beside the obstacle does not count as room). Blocked: static occupied cells
    and the other obstacles present on the same section."""
    blocked = grid.copy()
    for other in others:
        blocked |= footprint_mask(grid.shape, other)
    normal = np.array([-tangent[1], tangent[0]])
    half_n, half_t = support(o, normal), support(o, tangent)
    radii = np.arange(0.0, 12.0, RES / 2)
    out = []
    for side in (1.0, -1.0):
        widths = []
        span = half_t + reach
        for u in np.linspace(-span, span, 2 * int(math.ceil(span / RES)) + 1):
            ray = np.array([o.x, o.y]) + u * tangent + side * radii[:, None] * normal
            hit = np.flatnonzero(occupied_at(blocked, ray) & (radii > half_n))
            widths.append((radii[hit[0]] if len(hit) else radii[-1]) - half_n)
        out.append(float(min(widths)))
    return out[0], out[1]


def check_obstacles(spec: WorldSpec, grid: np.ndarray, built: List[Section],
                    body: Point) -> List[dict]:
    """Footprints free, on a route where present, enough room beside. Returns report rows."""
    rows = []
    by_name = {s.spec.name: s for s in built}
    for o in spec.obstacles:
        where = f"obstacle {o.ident} at ({o.x}, {o.y})"
        for s in (o.sections or []) + o.on_routes:
            if s not in by_name:
                fail(spec.name, where, f"names unknown section {s!r}")
        if (footprint_mask(grid.shape, o, RES) & grid).any():
            fail(spec.name, where, "footprint is not in free space (touches a wall or rack)")
        for other in spec.obstacles:
            if other is not o and (footprint_mask(grid.shape, o, 0.5)
                                   & footprint_mask(grid.shape, other)).any():
                fail(spec.name, where, f"within 0.5 m of obstacle {other.ident}")
        on = []
        for sec in built:
            d, q, t = closest_on_polyline(sec.polyline, np.array([o.x, o.y]))
            if d <= ON_ROUTE_TOL and (present_on(o, sec.spec.name)
                                      or sec.spec.name in o.on_routes):
                on.append((sec, q, t))
        names = [sec.spec.name for sec, _, _ in on]
        for s in o.on_routes:
            if s not in names:
                fail(spec.name, where, f"is not on section {s}'s route")
        passes = [(sec, q, t) for sec, q, t in on if present_on(o, sec.spec.name)]
        if not passes:
            fail(spec.name, where, "is not on the route of any section where it is present")
        for sec, _, t in passes:
            others = [x for x in spec.obstacles if x is not o and present_on(x, sec.spec.name)]
            left, right = side_widths(grid, o, t, others, body[0] / 2)
            label = f"{where}, section {sec.spec.name}"
            if max(left, right) < OBSTACLE_SIDE_WIDTH:
                fail(spec.name, label, f"free width left {left:.2f} m, right {right:.2f} m: "
                     f"need >= {OBSTACLE_SIDE_WIDTH} m on one side")
            if spec.side_width_both is not None and min(left, right) < spec.side_width_both:
                fail(spec.name, label, f"free width left {left:.2f} m, right {right:.2f} m: "
                     f"need >= {spec.side_width_both} m on both sides")
            rows.append({"obstacle": o.ident, "shape": o.shape, "x": o.x, "y": o.y,
                         "section": sec.spec.name, "left": left, "right": right,
                         "only": ",".join(o.sections) if o.sections else "all"})
    return rows


def check_walls(spec: WorldSpec, grid: np.ndarray) -> None:
    """A closed outer wall at least MIN_WALL thick: every border band is occupied."""
    k = int(math.ceil(MIN_WALL / RES))
    bands = [grid[:k, :], grid[-k:, :], grid[:, :k], grid[:, -k:]]
    if not all(b.all() for b in bands):
        fail(spec.name, "map", f"outer wall is not closed or thinner than {MIN_WALL} m")


def resolved_load(load: dict, sgv: dict) -> dict:
    """A load with its preset's size and mass filled in (explicit fields win)."""
    out = dict(sgv["load_presets"][load["preset"]]) if "preset" in load else {}
    out.update({k: v for k, v in load.items() if k != "preset"})
    return out


def check_loads(spec: WorldSpec, sgv: dict, body: Point) -> None:
    """Every load lies on the deck, stands on the deck or on another load, and no two overlap."""
    for s in spec.sections:
        boxes = []
        for i, raw in enumerate(s.loads):
            if "preset" in raw and raw["preset"] not in sgv["load_presets"]:
                fail(spec.name, f"section {s.name}", f"unknown load preset {raw['preset']}")
            b = resolved_load(raw, sgv)
            lo = np.array([b["x_m"] - b["length_m"] / 2, b["y_m"] - b["width_m"] / 2,
                           b["z_m"] - b["height_m"] / 2])
            hi = lo + [b["length_m"], b["width_m"], b["height_m"]]
            if (np.abs(lo[:2]) > np.array(body) / 2 + 1e-9).any() or \
                    (np.abs(hi[:2]) > np.array(body) / 2 + 1e-9).any():
                fail(spec.name, f"section {s.name} load {i}", "does not lie on the deck")
            rests = abs(lo[2]) < 1e-9 or any(abs(lo[2] - h[2]) < 1e-9 for _, h in boxes)
            if not rests:
                fail(spec.name, f"section {s.name} load {i}", "floats: not on the deck or a load")
            for j, (l2, h2) in enumerate(boxes):
                if (np.minimum(hi, h2) - np.maximum(lo, l2) > 1e-9).all():
                    fail(spec.name, f"section {s.name} load {i}", f"overlaps load {j}")
            boxes.append((lo, hi))


def check_table2_com(spec: WorldSpec, table2: Dict[str, dict], vehicle_mass: float) -> None:
    """Warehouse: loads + SGV (CoM at P) give Table 2's total mass and real CoM_g."""
    for s in spec.sections:
        row = table2[s.name]
        m = sum(l["mass_kg"] for l in s.loads)
        total = vehicle_mass + m
        rx = sum(l["mass_kg"] * l["x_m"] for l in s.loads) / total
        ry = sum(l["mass_kg"] * l["y_m"] for l in s.loads) / total
        if abs(total - row["total_mass_kg"]) > 1e-6:
            fail(spec.name, f"section {s.name}", f"total mass {total} != Table 2's "
                 f"{row['total_mass_kg']}")
        if abs(rx - row["rx_g_real"] / 100) > COM_TOL or abs(ry - row["ry_g_real"] / 100) > COM_TOL:
            fail(spec.name, f"section {s.name}", f"CoM_g ({rx:.3f}, {ry:.3f}) m is not Table 2's "
                 f"({row['rx_g_real'] / 100}, {row['ry_g_real'] / 100}) m")


def check_loop(spec: WorldSpec, built: List[Section]) -> None:
    """A loop world: every section drives the same waypoints and ends on the pose it left from
    (the start), so the sections can be driven one after another without turning round."""
    if not spec.loop:
        return
    for sec in built:
        if not np.array_equal(sec.waypoints, built[0].waypoints):
            fail(spec.name, f"section {sec.spec.name}", "waypoints differ from the first section's")
        if sec.goal != built[0].prev or sec.prev != built[0].prev:
            fail(spec.name, f"section {sec.spec.name}", f"does not run from the start pose "
                 f"{built[0].prev} back to it (goal {sec.goal})")


def check_legs(spec: WorldSpec, built: List[Section]) -> None:
    """Loop worlds: each obstacle with a leg stands on the route between those two marks."""
    marks = {label: i + 1 for label, i in mark_indices(spec, built)}   # polyline indices
    for sec in built:
        poly = sec.polyline
        for o in spec.obstacles:
            if o.leg is None:
                continue
            lo, hi = (0 if m == "station" and k == 0 else len(poly) - 1 if m == "station"
                      else marks[m] for k, m in enumerate(o.leg))
            seg = [float(np.linalg.norm(np.array([o.x, o.y]) - closest_on_polyline(
                poly[i:i + 2], np.array([o.x, o.y]))[1])) for i in range(len(poly) - 1)]
            i = int(np.argmin(seg))
            if not (lo <= i < hi and seg[i] <= ON_ROUTE_TOL):
                fail(spec.name, f"obstacle {o.ident}, section {sec.spec.name}", f"is not on the "
                     f"route between {o.leg[0]} and {o.leg[1]}")


def check_table3_com(spec: WorldSpec, table3: Dict[int, dict], sgv: dict,
                     vp: dict) -> List[dict]:
    """Lab: each attempt's loads + the SGV (its own CoM_i) give Table 3's total mass, number of
    loads and real CoM_g (eqs 1-2). Returns report rows."""
    m_v, cx, cy = float(vp["mass_kg"]), float(vp["com_x_m"]), float(vp["com_y_m"])
    rows = []
    for s in spec.sections:
        row = table3[int(s.name.replace("attempt", ""))]
        loads = [resolved_load(l, sgv) for l in s.loads]
        total = m_v + sum(l["mass_kg"] for l in loads)
        rx = (m_v * cx + sum(l["mass_kg"] * l["x_m"] for l in loads)) / total
        ry = (m_v * cy + sum(l["mass_kg"] * l["y_m"] for l in loads)) / total
        want = (row["rx_g_real"] / 100, row["ry_g_real"] / 100)
        if len(loads) != row["n_loads"]:
            fail(spec.name, f"section {s.name}", f"{len(loads)} loads, Table 3 has "
                 f"{row['n_loads']}")
        if abs(total - row["total_mass_kg"]) > 1e-6:
            fail(spec.name, f"section {s.name}", f"total mass {total} != Table 3's "
                 f"{row['total_mass_kg']}")
        if abs(rx - want[0]) > COM_TOL_TABLE3 or abs(ry - want[1]) > COM_TOL_TABLE3:
            fail(spec.name, f"section {s.name}", f"CoM_g ({rx:.4f}, {ry:.4f}) m is not within "
                 f"{COM_TOL_TABLE3} m of Table 3's ({want[0]}, {want[1]}) m")
        rows.append({"section": s.name, "n": len(loads), "total": total,
                     "table_total": row["total_mass_kg"], "rx": rx, "ry": ry,
                     "table_rx": want[0], "table_ry": want[1]})
    return rows


# ----------------------------------------------------------------------------------------------
# Config and paper tables
# ----------------------------------------------------------------------------------------------

def load_sgv(path: Path) -> dict:
    with path.open() as f:
        return yaml.safe_load(f)


def vehicle_params(sgv: dict, name: str) -> dict:
    vehicles = sgv["vehicles"]
    if name not in vehicles:
        raise SystemExit(f"make_worlds: vehicle preset {name!r} is not in config/sgv.yaml")
    v = dict(vehicles[name])
    while "base" in v:
        base = dict(vehicles[v.pop("base")])
        base.update(v)
        v = base
    return v


def load_table2(path: Path) -> Dict[str, dict]:
    with path.open() as f:
        t = json.load(f)["table2_simulation_mission"]
    return {row[0]: dict(zip(t["columns"], row)) for row in t["rows"]}


def load_table3(path: Path) -> Dict[int, dict]:
    with path.open() as f:
        t = json.load(f)["table3_experiments"]
    return {row[0]: dict(zip(t["columns"], row)) for row in t["rows"]}


# ----------------------------------------------------------------------------------------------
# The four worlds
# ----------------------------------------------------------------------------------------------

def stacked_containers() -> List[dict]:
    """§II load: three table5_container stacked at (0.30, +0.15) m, on the SGV's left."""
    return [{"preset": "table5_container", "x_m": 0.30, "y_m": 0.15, "z_m": z}
            for z in (0.09, 0.27, 0.45)]


STACK_NOTES = ["three table5_container stacked (paper §II, 55.5 kg), CoM_l (0.30, +0.15) m: "
               "load on the left", "", ""]


def obstacle_world() -> WorldSpec:
    """Paper Fig. 2: a straight hall, one unexpected box on the path halfway."""
    y = 2.7
    return WorldSpec(
        name="obstacle", paper="Fig. 2",
        description="paper Fig. 2, a straight 16 m run down a 20 m x 5 m hall, "
                    "one unexpected box to pass halfway",
        header=["Paper Fig. 2 (§II, first scenario): the SGV drives 16 m along the centre line of",
                "a 20 m x 5 m hall; an unexpected 0.6 m x 0.8 m box sits on the path halfway,",
                "with 2.1 m free on either side. Load: three stacked containers on the left."],
        size=(20.4, 5.4), free=[Rect(0.2, 0.2, 20.2, 5.2)], solid=[],
        vehicle="table4_sgv", start=(2.0, y), turn_radius=1.0, max_step=2.0,
        sections=[SectionSpec("a", "start", "end", [(18.0, y)], stacked_containers(),
                              STACK_NOTES, target_length=16.0, target_note="about 16 m")],
        obstacles=[Obstacle("O1", "box", 10.0, y, yaw=0.0, length=0.6, width=0.8,
                            note="on the path halfway; 2.1 m free on either side")],
        side_width_both=1.6)


def corridor_world() -> WorldSpec:
    """Paper Fig. 3: from an 8 m x 8 m open area a 90-degree left turn into a 2.4 m corridor."""
    cx, y0 = 6.4, 5.0                         # corridor centre line x, approach line y
    return WorldSpec(
        name="corridor", paper="Fig. 3",
        description="paper Fig. 3, from an 8 m x 8 m open area a 90 deg left turn into "
                    "a 2.4 m wide, 8 m long corridor",
        header=["Paper Fig. 3 (§II, second scenario): the SGV crosses an 8 m x 8 m open area",
                "heading +x, turns 90 deg left (1.5 m radius) into a 2.4 m wide, 8 m long",
                "corridor and stops near its closed far end. No unexpected obstacles.",
                "Load: three stacked containers on the left."],
        size=(8.4, 16.4),
        free=[Rect(0.2, 0.2, 8.2, 8.2), Rect(cx - 1.2, 8.2, cx + 1.2, 16.2)], solid=[],
        vehicle="table4_sgv", start=(1.5, y0), turn_radius=1.5, max_step=2.0,
        sections=[SectionSpec("a", "start", "end", [(cx, y0), (cx, 15.0)],
                              stacked_containers(), STACK_NOTES)],
        obstacles=[], need_turns=(True, False))


# Warehouse layout (m). Outer wall 0.25 m; eight double racks 1.2 m deep, 6.5 m long, in a lower
# and an upper bank; aisles 2.8 m between them; a 4 m main cross aisle between the banks; 4.25 m
# front and back aisles; a 4.55 m side aisle right of the racks; an office block on the left.
WH_SIZE = (40.0, 26.0)
WH_WALL = 0.25
RACK_X0, RACK_W, AISLE_W, N_RACKS = 6.0, 1.2, 2.8, 8
LOWER_BANK, UPPER_BANK = (4.5, 11.0), (15.0, 21.5)
OFFICE = Rect(WH_WALL, 7.0, 3.0, 19.0)
FRONT_Y, CROSS_Y, BACK_Y = 2.4, 13.0, 23.6      # aisle centre lines
SIDE_X = 37.5                                    # side aisle centre line


def aisle_x(k: int) -> float:
    """Centre line of the aisle right of rack k."""
    return round(RACK_X0 + RACK_W + AISLE_W / 2 + k * (RACK_W + AISLE_W), 3)


def warehouse_racks() -> List[Rect]:
    racks = []
    for k in range(N_RACKS):
        x0 = RACK_X0 + k * (RACK_W + AISLE_W)
        for y0, y1 in (LOWER_BANK, UPPER_BANK):
            racks.append(Rect(x0, y0, x0 + RACK_W, y1))
    return racks


def table2_load(row: dict, vehicle_mass: float) -> Tuple[dict, str]:
    """Table 2's load: one 0.40 x 0.30 x 0.25 m box standing on the deck at CoM_l."""
    y = row["ry_l"] / 100
    note = ""
    if row["section"] == "f":
        y = 0.14
        note = ("Table 2 prints ry_l = 4 cm, which cannot give its CoM_g of 4 cm "
                "(33 kg x 0.04 m / 115 kg = 1.1 cm); 14 cm does (33 x 0.14 / 115 = 4.0 cm)")
    load = {"mass_kg": float(row["total_mass_kg"] - vehicle_mass), "length_m": 0.40,
            "width_m": 0.30, "height_m": 0.25, "x_m": row["rx_l"] / 100, "y_m": y, "z_m": 0.125}
    return load, note


def warehouse_world(table2: Dict[str, dict], vehicle_mass: float) -> WorldSpec:
    """Paper Fig. 10 / Table 2: start, stations 1-5, end; six sections a-f."""
    x1, x5, x_end = aisle_x(1), aisle_x(4), aisle_x(0)
    # Each section: the corners of its route, goal last (stations, then the end).
    routes = {
        "a": [(x1, FRONT_Y), (x1, 7.7)],                      # left into aisle 2: station 1
        "b": [(x1, BACK_Y), (22.6, BACK_Y)],                  # north through both banks, right
        "c": [(SIDE_X, BACK_Y), (SIDE_X, 21.3)],              # east, right into the side aisle
        "d": [(SIDE_X, CROSS_Y), (29.1, CROSS_Y)],            # south, right into the cross aisle
        "e": [(x5, CROSS_Y), (x5, BACK_Y), (14.1, BACK_Y)],   # right up aisle 5, left: back aisle
        "f": [(x_end, BACK_Y), (x_end, 16.2)],                # west, left into aisle 1: end
    }
    labels = {"a": ("start", "station 1"), "b": ("station 1", "station 2"),
              "c": ("station 2", "station 3"), "d": ("station 3", "station 4"),
              "e": ("station 4", "station 5"), "f": ("station 5", "end")}
    sections = []
    for name, corners in routes.items():
        row = table2[name]
        load, note = table2_load(row, vehicle_mass)
        sections.append(SectionSpec(
            name, labels[name][0], labels[name][1], corners, [load], [note],
            target_length=float(row["dist_E0"]),
            target_note=f"Table 2, general DWA: {row['dist_E0']} m"))
    obstacles = [
        Obstacle("O1", "box", 7.0, FRONT_Y, yaw=0.0, length=0.8, width=0.6,
                 note="section a, front aisle"),
        Obstacle("O2", "cylinder", 29.5, BACK_Y, radius=0.3, note="section c, back aisle"),
        Obstacle("O3", "box", SIDE_X, 17.8, yaw=0.4, length=0.6, width=0.6,
                 note="section d, side aisle"),
        Obstacle("O4", "cylinder", 33.0, CROSS_Y, radius=0.3, note="section d, cross aisle"),
        Obstacle("O5", "box", 19.2, BACK_Y, yaw=0.0, length=0.7, width=0.5, sections=["e"],
                 on_routes=["b", "e"],
                 note="only on section e, on the back-aisle stretch section b also drives "
                      "(paper Fig. 10's blue obstacle)"),
    ]
    inner = Rect(WH_WALL, WH_WALL, WH_SIZE[0] - WH_WALL, WH_SIZE[1] - WH_WALL)
    return WorldSpec(
        name="warehouse", paper="Fig. 10, Table 2",
        description="paper Fig. 10 and Table 2, a 40 m x 26 m warehouse, start, five stations "
                    "and end, about 111 m through rack aisles with unexpected obstacles",
        header=["Paper Fig. 10 / Table 2: a 40 m x 26 m warehouse with two banks of eight racks",
                "(2.8 m aisles), a 4 m main cross aisle, front and back aisles and a side aisle.",
                "Six sections a-f (start, stations 1-5, end); waypoint-polyline lengths match",
                "Table 2's general-DWA distances. Each section carries Table 2's load: one",
                "0.40 x 0.30 x 0.25 m box of mass total - 82 kg at CoM_l; the SGV is table2_sgv",
                "(CoM_i at P), so the real CoM_g of Table 2 follows."],
        size=WH_SIZE, free=[inner], solid=warehouse_racks() + [OFFICE],
        vehicle="table2_sgv", start=(2.0, FRONT_Y), turn_radius=1.0, max_step=2.5,
        sections=sections, obstacles=obstacles, need_turns=(True, True))


# Lab layout (m), paper Sec. V-D / Figs 13, 20, 21: a 14 m x 10 m hall, outer wall 0.25 m, with two
# 8.7 m x 0.4 m bench rows in the middle (the central bench block, split by a 2.4 m middle aisle)
# and cabinets in the corners. The loop is a figure of eight round the two rows: out along the
# bottom, west through the middle aisle, round the upper row (top aisle east), west through the
# middle aisle again and home along the bottom; the middle aisle is driven twice, both times west.
# Every loop the route makes round a row is longer than twice what the planner's 8 m window shows
# of it (a plan whose later stretch reappears in the window invites short cuts: check_window).
LAB_SIZE = (14.0, 10.0)
LAB_WALL = 0.25
LAB_X = (1.45, 12.55)                            # side aisles' centre lines (2.4 m aisles)
LAB_Y = (1.4, 5.0, 8.6)                          # bottom, middle, top aisles' routes
LAB_ROWS = [Rect(2.65, 3.4, 11.35, 3.8),         # lower bench row: 3.15 m bottom aisle below
            Rect(2.65, 6.2, 11.35, 6.6)]         # upper bench row: 3.15 m top aisle above
LAB_STATION = (4.0, LAB_Y[0])                    # on the bottom aisle, facing +x
# Table 3's load sets: stacks of table5_container, (n, x cm, y cm) relative to P.
TABLE3_STACKS = {
    1: [(2, 5.5, 12.0), (3, 34.5, 12.0)],
    2: [(4, 30.5, -11.5)],
    3: [(4, -27.0, 11.5)],
    4: [(5, -15.0, -10.0)],
    5: [(5, 5.0, 4.0)],
    6: [(2, 12.0, -11.0), (2, 50.0, -11.0)],
}
TABLE3_TURNED = {1}          # stacks 29 cm apart: containers turned 90 deg (0.21 m along x)
CONTAINER_Z0, CONTAINER_DZ = 0.09, 0.18   # container k of a stack: z_m = 0.09 + 0.18 k


def table3_loads(attempt: int, sgv: dict) -> Tuple[List[dict], List[str]]:
    """Table 3's load set of an attempt: its stacks of table5_container, bottom first."""
    preset = sgv["load_presets"]["table5_container"]
    loads, notes = [], []
    for n, x_cm, y_cm in TABLE3_STACKS[attempt]:
        for k in range(n):
            load: dict = {"preset": "table5_container"}
            if attempt in TABLE3_TURNED:
                load.update(length_m=preset["width_m"], width_m=preset["length_m"])
            load.update(x_m=round(x_cm / 100, 6), y_m=round(y_cm / 100, 6),
                        z_m=round(CONTAINER_Z0 + CONTAINER_DZ * k, 6))
            loads.append(load)
            note = ""
            if k == 0:
                note = (f"stack of {n} x table5_container ({n * preset['mass_kg']:g} kg) at "
                        f"({x_cm:g}, {y_cm:g}) cm from P (Table 3, attempt {attempt})")
                if attempt in TABLE3_TURNED:
                    note += ("; turned 90 deg (0.21 m along x, 0.30 m along y) so it clears "
                             "the other stack, 29 cm away")
            notes.append(note)
    return loads, notes


def lab_world(table3: Dict[int, dict], sgv: dict) -> WorldSpec:
    """Paper Sec. V-D / Table 3: station -> waypoint 1 -> waypoint 2 -> station, six attempts."""
    (xl, xr), (yb, ym, yt) = LAB_X, LAB_Y
    loop = [(xr, yb), (xr, ym), (xl, ym),             # bottom aisle east, up, middle aisle west
            (xl, yt), (xr, yt), (xr, ym),             # up, top aisle east, down
            (xl, ym), (xl, yb), LAB_STATION]          # middle aisle west again, down, home
    dt = float(np.mean([table3[a]["DT_E0"] for a in TABLE3_STACKS])) / 28.0
    sections = []
    for a in TABLE3_STACKS:
        loads, notes = table3_loads(a, sgv)
        row = table3[a]
        sections.append(SectionSpec(
            f"attempt{a}", "station", "station", list(loop), loads, notes, target_length=dt,
            target_note=f"Table 3, general DWA: {row['DT_E0']} m / 28 repetitions = "
                        f"{row['DT_E0'] / 28:.1f} m per loop"))
    obstacles = [
        Obstacle("O1", "box", 8.5, yb, yaw=0.0, length=0.6, width=0.4, leg=("station", "1"),
                 note="the first obstacle: bottom aisle, 4.5 m ahead of the station on the way "
                      "to waypoint 1"),
        Obstacle("O2", "box", 6.5, yt, yaw=0.0, length=0.5, width=0.5, leg=("2", "station"),
                 note="the second obstacle: top aisle, on the way from waypoint 2 back to the "
                      "station"),
    ]
    inner = Rect(LAB_WALL, LAB_WALL, LAB_SIZE[0] - LAB_WALL, LAB_SIZE[1] - LAB_WALL)
    w, h, c = LAB_SIZE[0], LAB_SIZE[1], 0.85
    cabinets = [Rect(LAB_WALL, LAB_WALL, c, c), Rect(w - c, LAB_WALL, w - LAB_WALL, c),
                Rect(LAB_WALL, h - c, c, h - LAB_WALL), Rect(w - c, h - c, w - LAB_WALL, h - LAB_WALL)]
    notes = []
    for a in TABLE3_STACKS:
        stacks = ", ".join(f"{n} at ({x:g}, {y:g})" for n, x, y in TABLE3_STACKS[a])
        notes.append(f"attempt{a}: {table3[a]['total_mass_kg']:g} kg, {stacks} cm; "
                     f"real CoM_g ({table3[a]['rx_g_real']:g}, {table3[a]['ry_g_real']:g}) cm")
    return WorldSpec(
        name="lab", paper="§V-D, Figs 13, 20, 21, Table 3",
        description="paper Sec. V-D and Table 3, a 14 m x 10 m lab: six attempts, each a loop "
                    "station -> waypoint 1 -> waypoint 2 -> station past two unexpected obstacles",
        header=["Paper Sec. V-D / Figs 13, 20, 21 / Table 3: a 14 m x 10 m lab hall with two",
                "8.7 m x 0.4 m bench rows in the middle (a 2.4 m middle aisle between them, 3.15 m",
                "aisles above and below, 2.4 m side aisles) and cabinets in the corners. Each",
                "attempt is one loop from the station back to it, a figure of eight round the",
                "rows: east along the bottom aisle to waypoint 1 (right side), west through the",
                "middle aisle to waypoint 2 (left side), east along the top aisle, west through",
                "the middle aisle again and home. Its length is about Table 3's distance per",
                "repetition (DT / 28). O1 stands on the way to waypoint 1, O2 on the way from",
                "waypoint 2 to the station (both present on every attempt). Each attempt carries",
                "Table 3's load set, stacks of table5_container (container k of a stack at",
                "z_m = 0.09 + 0.18 k); the SGV is table4_sgv (CoM_i (-0.04, -0.02) m), so the",
                "real CoM_g of Table 3 follows."],
        size=LAB_SIZE, free=[inner], solid=LAB_ROWS + cabinets,
        vehicle="table4_sgv", start=LAB_STATION, turn_radius=1.0, max_step=2.5,
        sections=sections, obstacles=obstacles, need_turns=(True, True), loop=True,
        # Waypoints 1 and 2 are the paper's; r1-r3 make each leg's shortest path the figure of
        # eight's: up the left aisle and east along the top (r1), down the right aisle to the
        # middle (r2), west through the middle aisle again (r3), then home.
        marks=[("1", (xr, 2.45)), ("2", (xl, 6.0)), ("r1", (9.275, yt)), ("r2", (xr, 6.0)), ("r3", (4.725, ym))],
        route_only=("r1", "r2", "r3"),
        table_notes=notes)


# ----------------------------------------------------------------------------------------------
# Writing
# ----------------------------------------------------------------------------------------------

def num(v: float) -> str:
    r = round(float(v), 6)
    return repr(0.0 if r == 0 else r)


def scalar(s: str) -> str:
    """A YAML scalar for s: plain where YAML reads it back as the same string."""
    try:
        plain_ok = yaml.safe_load(f"k: {s}") == {"k": s} and "#" not in s
    except yaml.YAMLError:
        plain_ok = False
    return s if plain_ok else json.dumps(s)


def flow(d: dict) -> str:
    parts = []
    for k, v in d.items():
        if isinstance(v, list):
            parts.append(f"{k}: [{', '.join(str(x) for x in v)}]")
        elif isinstance(v, str):
            parts.append(f"{k}: {scalar(v)}")
        else:
            parts.append(f"{k}: {num(v)}")
    return "{" + ", ".join(parts) + "}"


def wrap_comment(text: str, width: int = 92) -> List[str]:
    """Comment text as lines of at most `width` characters (none for empty text)."""
    lines: List[str] = []
    for word in text.split():
        if lines and len(lines[-1]) + 1 + len(word) <= width:
            lines[-1] += " " + word
        else:
            lines.append(word)
    return lines


def pose(p: Sequence[float]) -> str:
    return flow({"x_m": p[0], "y_m": p[1], "yaw_rad": p[2]})


def obstacle_entry(o: Obstacle) -> dict:
    d: dict = {"shape": o.shape, "x_m": o.x, "y_m": o.y}
    if o.shape == "box":
        d.update(yaw_rad=o.yaw, length_m=o.length, width_m=o.width)
    else:
        d.update(radius_m=o.radius)
    d["height_m"] = o.height
    if o.sections is not None:
        d["sections"] = list(o.sections)
    return d


def scenario_text(spec: WorldSpec, built: List[Section]) -> str:
    out = [f"# worlds/{spec.name}/scenario.yaml: generated by scripts/make_worlds.py; "
           "do not edit by hand."]
    out += [f"# {line}" for line in spec.header]
    out += ["# Format: worlds/README.md (SI units, poses in the map frame, yaw = direction of "
            "arrival).", ""]
    out += [f"name: {spec.name}", f"description: {scalar(spec.description)}", "map: map.yaml",
            f"vehicle: {spec.vehicle}", f"start: {pose(built[0].prev)}", "sections:"]
    for sec in built:
        s = sec.spec
        note = f"{sec.length:.2f} m of waypoint polyline"
        if s.target_note:
            note += f" ({s.target_note})"
        out += [f"  - name: {s.name}                      # {note}",
                f"    from: {scalar(s.origin)}", f"    to: {scalar(s.to)}",
                f"    goal: {pose(sec.goal)}", "    waypoints:"]
        marks = dict((i, label) for label, i in mark_indices(spec, built))
        kind = lambda i: "route point" if marks[i] in spec.route_only else "waypoint"  # noqa: E731
        out += [f"      - [{num(x)}, {num(y)}]".ljust(32) + f"  # {kind(i)} {marks[i]}"
                if i in marks else f"      - [{num(x)}, {num(y)}]"
                for i, (x, y) in enumerate(sec.waypoints)]
        if spec.loop and marks:
            via = ", ".join(f"[{num(sec.waypoints[i][0])}, {num(sec.waypoints[i][1])}]"
                            for i in sorted(marks))
            paper = [marks[i] for i in sorted(marks) if marks[i] not in spec.route_only]
            route = [marks[i] for i in sorted(marks) if marks[i] in spec.route_only]
            text = (f"via: passed without stopping: waypoints {', '.join(paper)}"
                    + (f", and route points {', '.join(route)}, which keep a shortest-path global"
                       " planner (move_base's navfn sees only the goals) on the figure of eight"
                       if route else ""))
            out += [f"    # {line}" for line in wrap_comment(text)]
            out.append(f"    via: [{via}]")
        if not s.loads:
            out.append("    loads: []")
            continue
        out.append("    loads:")
        for i, load in enumerate(s.loads):
            note = s.load_notes[i] if i < len(s.load_notes) else ""
            out += [f"      # {line}" for line in wrap_comment(note)]
            out.append(f"      - {flow(load)}")
    if not spec.obstacles:
        out.append("obstacles: []                   # unexpected: in the simulated world, "
                   "not in map.png")
    else:
        out += ["# unexpected: in the simulated world, not in map.png; on every section unless",
                "# `sections` lists the sections where the obstacle is present", "obstacles:"]
        for o in spec.obstacles:
            out += [f"  # {line}" for line in wrap_comment(f"{o.ident}: {o.note}")]
            out.append(f"  - {flow(obstacle_entry(o))}")
    return "\n".join(out) + "\n"


MAP_YAML = """\
# worlds/{name}/map.yaml: generated by scripts/make_worlds.py ({w:g} m x {h:g} m, {px} x {py} px).
image: map.png
resolution: {res}
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
"""

SCENARIO_KEYS = {"name", "description", "map", "vehicle", "start", "sections", "obstacles"}
POSE_KEYS = {"x_m", "y_m", "yaw_rad"}
SECTION_KEYS = {"name", "from", "to", "goal", "waypoints", "via", "loads"}
LOAD_KEYS = {"preset", "mass_kg", "length_m", "width_m", "height_m", "x_m", "y_m", "z_m"}
BOX_KEYS = {"shape", "x_m", "y_m", "yaw_rad", "length_m", "width_m", "height_m", "sections"}
CYL_KEYS = {"shape", "x_m", "y_m", "radius_m", "height_m", "sections"}


def validate_scenario(spec: WorldSpec, text: str, built: List[Section], sgv: dict) -> None:
    """Read the text back: only the fields of worlds/README.md, and the values we built."""
    doc = yaml.safe_load(text)
    w = spec.name

    def keys(d: dict, allowed: set, where: str) -> None:
        extra = set(d) - allowed
        if extra:
            fail(w, f"scenario.yaml {where}", f"unknown fields {sorted(extra)}")

    keys(doc, SCENARIO_KEYS, "top level")
    keys(doc["start"], POSE_KEYS, "start")
    if doc["vehicle"] not in sgv["vehicles"]:
        fail(w, "scenario.yaml", f"vehicle {doc['vehicle']} not in config/sgv.yaml")
    for got, sec in zip(doc["sections"], built):
        where = f"section {sec.spec.name}"
        keys(got, SECTION_KEYS, where)
        keys(got["goal"], POSE_KEYS, where + " goal")
        if not np.array_equal(np.array(got["waypoints"], float), sec.waypoints):
            fail(w, f"scenario.yaml {where}", "waypoints do not read back")
        for p in got.get("via", []):
            if not any(np.array_equal(np.array(p, float), q) for q in sec.waypoints[:-1]):
                fail(w, f"scenario.yaml {where}", f"via point {p} is not a waypoint before the goal")
        for load in got["loads"]:
            keys(load, LOAD_KEYS, where + " load")
            if "preset" in load and load["preset"] not in sgv["load_presets"]:
                fail(w, f"scenario.yaml {where}", f"unknown load preset {load['preset']}")
            if "preset" not in load and set(load) != LOAD_KEYS - {"preset"}:
                fail(w, f"scenario.yaml {where}", "a free box load needs every field")
    for o in doc["obstacles"]:
        keys(o, BOX_KEYS if o["shape"] == "box" else CYL_KEYS, "obstacle")


def write_world(spec: WorldSpec, grid: np.ndarray, built: List[Section], out: Path,
                sgv: dict, body: Point, preview: bool) -> None:
    out.mkdir(parents=True, exist_ok=True)
    h, w = grid.shape
    (out / "map.yaml").write_text(MAP_YAML.format(name=spec.name, w=spec.size[0], h=spec.size[1],
                                                  px=w, py=h, res=RES))
    img = grid_image(grid)
    write_gray_png(out / "map.png", img)
    if not np.array_equal(read_gray_png(out / "map.png"), img):
        fail(spec.name, "map.png", "does not read back")
    text = scenario_text(spec, built)
    validate_scenario(spec, text, built, sgv)
    (out / "scenario.yaml").write_text(text)
    if preview:
        draw_preview(spec, grid, built, out / "preview.png", body)


# ----------------------------------------------------------------------------------------------
# Preview
# ----------------------------------------------------------------------------------------------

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
# Main
# ----------------------------------------------------------------------------------------------

def summarise(rows: List[List[str]]) -> str:
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    lines = ["  ".join(c.ljust(widths[i]) if i < 3 else c.rjust(widths[i])
                       for i, c in enumerate(r)).rstrip() for r in rows]
    lines.insert(1, "  ".join("-" * x for x in widths))
    return "\n".join(lines)


def make_world(spec: WorldSpec, sgv: dict, out: Path, preview: bool,
               table2: Optional[Dict[str, dict]] = None,
               table3: Optional[Dict[int, dict]] = None
               ) -> Tuple[List[List[str]], List[dict], List[dict]]:
    vp = vehicle_params(sgv, spec.vehicle)
    body = (float(vp["body_length_m"]), float(vp["body_width_m"]))
    check_loads(spec, sgv, body)
    grid = build_grid(spec)
    check_walls(spec, grid)
    dist = distance_map(grid)
    built = build_sections(spec)
    check_points(spec, dist, built)
    check_headings(spec, built)
    check_lengths(spec, built)
    check_stops(spec, grid, built, body)
    check_loop(spec, built)
    check_legs(spec, built)
    obstacle_rows = check_obstacles(spec, grid, built, body)
    if table2 is not None:
        check_table2_com(spec, table2, float(vp["mass_kg"]))
    com_rows = check_table3_com(spec, table3, sgv, vp) if table3 is not None else []
    write_world(spec, grid, built, out / spec.name, sgv, body, preview)
    rows = []
    for sec in built:
        t = sec.spec.target_length
        n_obst = sum(1 for r in obstacle_rows if r["section"] == sec.spec.name)
        rows.append([spec.name, sec.spec.name, f"{sec.spec.origin} -> {sec.spec.to}",
                     f"{sec.length:.2f}", f"{t:.1f}" if t else "-",
                     f"{100 * (sec.length - t) / t:+.1f}" if t else "-",
                     str(len(sec.waypoints)), str(n_obst)])
    return rows, obstacle_rows, com_rows


def parse_args(argv: Optional[Sequence[str]] = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(
        description="Generate worlds/{obstacle,corridor,warehouse,lab}/ (map.yaml, map.png, "
                    "scenario.yaml, preview.png), checking clearances, waypoint spacing, "
                    "obstacle passing room and section lengths first. Deterministic.")
    p.add_argument("--out", type=Path, default=REPO / "worlds",
                   help="folder to write the worlds into (default: %(default)s)")
    p.add_argument("--worlds", nargs="+", choices=["obstacle", "corridor", "warehouse", "lab"],
                   default=["obstacle", "corridor", "warehouse", "lab"],
                   help="which worlds to make")
    p.add_argument("--no-preview", action="store_true", help="skip preview.png (faster)")
    p.add_argument("--sgv", type=Path, default=REPO / "config" / "sgv.yaml",
                   help="vehicle and load presets (default: %(default)s)")
    p.add_argument("--tables", type=Path, default=REPO / "reference" / "paper_tables.json",
                   help="the paper's tables (default: %(default)s)")
    return p.parse_args(argv)


def main(argv: Optional[Sequence[str]] = None) -> int:
    args = parse_args(argv)
    sgv = load_sgv(args.sgv)
    table2 = load_table2(args.tables)
    table3 = load_table3(args.tables)
    mass = float(vehicle_params(sgv, "table2_sgv")["mass_kg"])
    makers = {"obstacle": lambda: (obstacle_world(), None, None),
              "corridor": lambda: (corridor_world(), None, None),
              "warehouse": lambda: (warehouse_world(table2, mass), table2, None),
              "lab": lambda: (lab_world(table3, sgv), None, table3)}
    table = [["world", "section", "from -> to", "length m", "target m", "dev %", "#waypoints",
              "#obstacles"]]
    obst = [["world", "obstacle", "shape", "x m", "y m", "present", "on section",
             "free left m", "free right m"]]
    com = [["world", "section", "#loads", "total kg", "Table 3 kg", "rx_g cm", "Table 3 rx",
            "ry_g cm", "Table 3 ry"]]
    for name in args.worlds:
        spec, t2, t3 = makers[name]()
        rows, orows, crows = make_world(spec, sgv, args.out, not args.no_preview, t2, t3)
        com += [[name, r["section"], str(r["n"]), f"{r['total']:.1f}", f"{r['table_total']:.1f}",
                 f"{100 * r['rx']:.2f}", f"{100 * r['table_rx']:.1f}", f"{100 * r['ry']:.2f}",
                 f"{100 * r['table_ry']:.1f}"] for r in crows]
        table += rows
        obst += [[name, r["obstacle"], r["shape"], f"{r['x']:.2f}", f"{r['y']:.2f}", r["only"],
                  r["section"], f"{r['left']:.2f}", f"{r['right']:.2f}"] for r in orows]
        total = sum(float(r[3]) for r in rows)
        table.append([name, "total", "", f"{total:.2f}", "", "", "", ""])
    print(summarise(table))
    print()
    print("unexpected obstacles on their routes (free width beside them, left/right of travel):")
    print(summarise(obst))
    if len(com) > 1:
        print(f"\nTable 3 load sets (SGV + stacked table5_container; real CoM_g within "
              f"{100 * COM_TOL_TABLE3:g} cm):")
        print(summarise(com))
    print(f"\nwrote {', '.join(args.worlds)} under {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
