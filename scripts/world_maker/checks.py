"""The checks every world passes before it is written; each raises WorldError naming the world,
the section and the point. The loads (on the deck, resting, no overlap) and the paper's Tables 2
and 3 are checked on the written scenario by the C++ loader and load composition
(test/sim/test_worlds.cpp), the one home of preset resolution and eqs 1-2."""
from __future__ import annotations

import math
from typing import List, Sequence, Tuple

import numpy as np

from .grid import (body_mask, clearance_at, footprint_mask, occupied_at, present_on, support)
from .spec import (LENGTH_TOL, MAX_WAYPOINT_GAP, MIN_WALL, OBSTACLE_SIDE_WIDTH, OBSTACLE_STOP_GAP,
                   ON_ROUTE_TOL, RES, SEGMENT_CLEARANCE, STOP_BODY_MARGIN, WAYPOINT_CLEARANCE,
                   Obstacle, Point, Section, WorldSpec, fail, heading, mark_indices, turns_of,
                   unit, wrap)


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
