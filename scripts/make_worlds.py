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
  * section lengths close to their targets (Table 2's general-DWA distances for the warehouse).
Clearances come from a Euclidean distance map of the static occupancy grid, computed here in numpy
(exact separable transform: column pass, then a brute-force row pass). The load sets are placed
here and judged where the planner and simulator judge them: test/sim/test_worlds.cpp reads the
written scenarios through the C++ loader (presets resolved by SgvConfig::resolveLoad, every load
on the deck, resting, no overlap) and composeLoads (eqs 1-5), and checks the warehouse against
Table 2 and the lab against Table 3; test/scripts/test_make_worlds.py checks that this script
still writes exactly the committed worlds/.

The parts live in scripts/world_maker/ (spec and routes, grid, checks, the four worlds, the
writers, the preview); YAML values are rendered by PyYAML.

Run with /usr/bin/python3 (numpy, matplotlib, PIL, python3-yaml and the standard library only).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import List, Optional, Sequence, Tuple

from world_maker.checks import (check_headings, check_legs, check_lengths, check_loop, check_obstacles,
                                check_points, check_stops, check_walls)
from world_maker.definitions import (corridor_world, lab_world, load_sgv, load_table2, load_table3,
                                     obstacle_world, vehicle_params, warehouse_world)
from world_maker.emit import write_world
from world_maker.grid import build_grid, distance_map
from world_maker.spec import REPO, WorldSpec, build_sections


def summarise(rows: List[List[str]]) -> str:
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    lines = ["  ".join(c.ljust(widths[i]) if i < 3 else c.rjust(widths[i])
                       for i, c in enumerate(r)).rstrip() for r in rows]
    lines.insert(1, "  ".join("-" * x for x in widths))
    return "\n".join(lines)


def make_world(spec: WorldSpec, sgv: dict, out: Path, preview: bool
               ) -> Tuple[List[List[str]], List[dict]]:
    vp = vehicle_params(sgv, spec.vehicle)
    body = (float(vp["body_length_m"]), float(vp["body_width_m"]))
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
    write_world(spec, grid, built, out / spec.name, sgv, body, preview)
    rows = []
    for sec in built:
        t = sec.spec.target_length
        n_obst = sum(1 for r in obstacle_rows if r["section"] == sec.spec.name)
        rows.append([spec.name, sec.spec.name, f"{sec.spec.origin} -> {sec.spec.to}",
                     f"{sec.length:.2f}", f"{t:.1f}" if t else "-",
                     f"{100 * (sec.length - t) / t:+.1f}" if t else "-",
                     str(len(sec.waypoints)), str(n_obst)])
    return rows, obstacle_rows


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
    makers = {"obstacle": obstacle_world, "corridor": corridor_world,
              "warehouse": lambda: warehouse_world(table2, mass),
              "lab": lambda: lab_world(table3, sgv)}
    table = [["world", "section", "from -> to", "length m", "target m", "dev %", "#waypoints",
              "#obstacles"]]
    obst = [["world", "obstacle", "shape", "x m", "y m", "present", "on section",
             "free left m", "free right m"]]
    for name in args.worlds:
        rows, orows = make_world(makers[name](), sgv, args.out, not args.no_preview)
        table += rows
        obst += [[name, r["obstacle"], r["shape"], f"{r['x']:.2f}", f"{r['y']:.2f}", r["only"],
                  r["section"], f"{r['left']:.2f}", f"{r['right']:.2f}"] for r in orows]
        total = sum(float(r[3]) for r in rows)
        table.append([name, "total", "", f"{total:.2f}", "", "", "", ""])
    print(summarise(table))
    print()
    print("unexpected obstacles on their routes (free width beside them, left/right of travel):")
    print(summarise(obst))
    print(f"\nwrote {', '.join(args.worlds)} under {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

