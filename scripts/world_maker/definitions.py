"""The four worlds (obstacle, corridor, warehouse, lab) as specs, and the config and paper tables
they are built from."""
from __future__ import annotations

import json
from pathlib import Path
from typing import Dict, List, Tuple

import numpy as np
import yaml

from .spec import Obstacle, Rect, SectionSpec, WorldSpec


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
