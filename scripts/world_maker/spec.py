"""What a world is: its constants, rectangles, obstacles, section and world specs, the built
sections, the error every check raises; and how a section's route is built from its corners."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import List, Optional, Sequence, Tuple

import numpy as np

REPO = Path(__file__).resolve().parents[2]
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
