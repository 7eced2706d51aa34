#!/usr/bin/python3
"""The energy floor in reports (issue 12): read report/floor_<world>.json (written by energy_floor),
draw variants' runs on an energy-time plane against the floor, and compute the share of the
avoidable energy a variant avoids relative to a baseline,

    share = (E_baseline - E_variant) / (E_baseline - E_floor)

(1 = the variant reaches the floor, 0 = no better than the baseline, < 0 = worse).

When energy_floor ran with --drive, each profile also has what the ODE simulator measured driving it
("driven"): the table adds the floor driven in the simulator and, where that drive was clean (no
collision, goal reached), the share against it (the part of the avoidable energy that is not the
model-vs-simulator gap); the plane a hollow star for it.

Other report scripts import it (scripts/mission_report.py does). As a command it prints the per
section table for a mission_bench JSON and writes the energy-time figure:

    floor.py --floor report/floor_warehouse.json --mission report/mission.json --out report/mission_energy_time.png
"""
from __future__ import annotations

import argparse
import json
import math
import pathlib
import statistics
import sys
from collections.abc import Mapping, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402
from PIL import Image  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
from variant_colours import COLOURS  # noqa: E402  (scripts/ is on the path)

# (time s, energy J) of one run of one section (or of a whole mission).
Point = tuple[float, float]


def floor_path(world: str, report_dir: pathlib.Path = ROOT / "report") -> pathlib.Path:
    """Where energy_floor writes a world's floor."""
    return report_dir / f"floor_{world}.json"


def load_floor(path: pathlib.Path) -> dict:
    """energy_floor's JSON: {world, limits, sections: [{section, floor: {energy_j, time_s, length_m, path,
    driven (with --drive)}, least_time: {...}, load, ...}], totals: {..., driven (with --drive)}}."""
    with open(path) as f:
        data = json.load(f)
    if data.get("tool") != "energy_floor" or "sections" not in data:
        raise ValueError(f"{path}: not an energy_floor report (expected 'tool': 'energy_floor' and 'sections')")
    return data


def sections_by_name(floor: Mapping) -> dict[str, dict]:
    return {s["section"]: s for s in floor["sections"]}


def floor_point(section: Mapping) -> Point:
    """(time, energy) of the least-energy profile."""
    return section["floor"]["time_s"], section["floor"]["energy_j"]


def least_time_point(section: Mapping) -> Point:
    """(time, energy) of the least-time profile."""
    return section["least_time"]["time_s"], section["least_time"]["energy_j"]


def driven(section: Mapping, profile: str = "floor") -> dict | None:
    """What the simulator measured driving the section's `profile` ('floor' or 'least_time'):
    {energy_j, time_s, ok, tracking: {...}, collisions, ...}, or None when energy_floor ran without --drive."""
    return section[profile].get("driven")


def driven_clean(d: Mapping) -> bool:
    """The drive completed without collision and ended within the goal tolerance."""
    return bool(d["ok"] and d["tracking"]["within_goal_tolerance"])


def driven_floor_point(section: Mapping) -> Point | None:
    """(time, energy) of the floor driven in the simulator, None when not driven."""
    d = driven(section)
    return None if d is None else (d["time_s"], d["energy_j"])


def has_driven(floor: Mapping) -> bool:
    """Every section's floor was driven in the simulator (energy_floor --drive)."""
    return bool(floor["sections"]) and all(driven(s) is not None for s in floor["sections"])


def totals_points(floor: Mapping, names: Sequence[str] | None = None) -> tuple[Point, Point]:
    """The floor and least-time points summed over the given sections (default all)."""
    secs = [s for s in floor["sections"] if names is None or s["section"] in names]
    return ((sum(s["floor"]["time_s"] for s in secs), sum(s["floor"]["energy_j"] for s in secs)),
            (sum(s["least_time"]["time_s"] for s in secs), sum(s["least_time"]["energy_j"] for s in secs)))


def avoided_share(e_baseline: float, e_variant: float, e_floor: float) -> float:
    """(E_baseline - E_variant) / (E_baseline - E_floor): the share of the energy the baseline could
    have avoided that the variant does avoid. NaN when the baseline is not above the floor."""
    avoidable = e_baseline - e_floor
    if not (avoidable > 0) or any(math.isnan(x) for x in (e_baseline, e_variant, e_floor)):
        return math.nan
    return (e_baseline - e_variant) / avoidable


def avoidable_fraction(e_measured: float, e_floor: float) -> float:
    """(E - E_floor) / E: the part of a measured energy that the floor says was avoidable."""
    return (e_measured - e_floor) / e_measured if e_measured > 0 else math.nan


def mean(values: Sequence[float]) -> float:
    return statistics.fmean(values) if values else math.nan


def plot_energy_time(out: pathlib.Path, floor: Mapping, runs: Mapping[str, Mapping[str, Sequence[Point]]],
                     title: str, totals: Mapping[str, Sequence[Point]] | None = None) -> pathlib.Path:
    """One panel per section (and one for the whole mission when `totals` is given): each variant's
    runs as (time, energy) points, the floor (star) and the least-time profile (diamond).
    runs: variant -> section -> points; totals: variant -> points."""
    names = [s["section"] for s in floor["sections"]]
    panels = names + (["all"] if totals is not None else [])
    cols = min(4, len(panels))
    rows = (len(panels) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(3.6 * cols, 3.2 * rows), squeeze=False)
    by_name = sections_by_name(floor)
    for ax, name in zip(axes.flat, panels):
        if name == "all":
            fp, lp = totals_points(floor)
            series = totals or {}
        else:
            fp, lp = floor_point(by_name[name]), least_time_point(by_name[name])
            series = {v: per[name] for v, per in runs.items() if name in per}
        for v, pts in series.items():
            if pts:
                ax.scatter([p[0] for p in pts], [p[1] for p in pts], s=22, color=COLOURS.get(v), label=v, zorder=3)
        ax.scatter([fp[0]], [fp[1]], marker="*", s=160, color="black", label="floor (model)", zorder=4)
        if has_driven(floor):
            dp = ((sum(s["floor"]["driven"]["time_s"] for s in floor["sections"]),
                   sum(s["floor"]["driven"]["energy_j"] for s in floor["sections"])) if name == "all"
                  else driven_floor_point(by_name[name]))
            ax.scatter([dp[0]], [dp[1]], marker="*", s=160, facecolors="none", edgecolors="black",
                       label="floor driven in the simulator", zorder=4)
        ax.scatter([lp[0]], [lp[1]], marker="D", s=40, facecolors="none", edgecolors="black",
                   label="least time", zorder=4)
        ax.set_title(name if name == "all" else f"section {name}", fontsize=9)
        ax.set_xlabel("time [s]", fontsize=8)
        ax.set_ylabel("energy [J]", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
    for ax in list(axes.flat)[len(panels):]:
        ax.axis("off")
    handles, labels = axes.flat[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize=8, frameon=False)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout(rect=(0, 0.06, 1, 0.96))
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def plot_floor_paths(out: pathlib.Path, floor: Mapping, scenario_path: pathlib.Path | None = None,
                     sections: Sequence[str] | None = None) -> pathlib.Path:
    """The floor's paths over the map with the section's obstacles, coloured by speed (one panel per
    section when the sections overlap, as the lab's loops do)."""
    scenario_path = scenario_path or ROOT / "worlds" / floor["world"] / "scenario.yaml"
    sc = yaml.safe_load(open(scenario_path))
    mp = yaml.safe_load(open(scenario_path.parent / sc["map"]))
    img = np.asarray(Image.open(scenario_path.parent / mp["image"]).convert("L"))
    res, (ox, oy) = mp["resolution"], mp["origin"][:2]
    secs = [s for s in floor["sections"] if sections is None or s["section"] in sections]
    overlap = floor["world"] == "lab"
    panels = secs if overlap else [None]
    cols = min(3, len(panels))
    rows = (len(panels) + cols - 1) // cols
    panel_w = 5.2 if overlap else 10.0
    panel_h = panel_w * img.shape[0] / img.shape[1] + 0.5
    fig, axes = plt.subplots(rows, cols, figsize=(panel_w * cols + 1.2, panel_h * rows + 0.4), squeeze=False,
                             layout="constrained")
    vmax = floor["limits"]["max_vel_x"]
    for ax, panel in zip(axes.flat, panels):
        h, w = img.shape
        ax.imshow(img, cmap="gray", extent=(ox, ox + w * res, oy, oy + h * res), vmin=0, vmax=255)
        shown = secs if panel is None else [panel]
        names = {s["section"] for s in shown}
        for o in sc.get("obstacles") or []:
            if o.get("sections") and not names & set(o["sections"]):
                continue
            if o["shape"] == "box":
                ax.add_patch(plt.Rectangle((o["x_m"] - o["length_m"] / 2, o["y_m"] - o["width_m"] / 2), o["length_m"],
                                           o["width_m"], angle=math.degrees(o.get("yaw_rad", 0.0)),
                                           rotation_point="center", color="black"))
            else:
                ax.add_patch(plt.Circle((o["x_m"], o["y_m"]), o["radius_m"], color="black"))
        for s in shown:
            spec = next(x for x in sc["sections"] if x["name"] == s["section"])
            wp = np.asarray([s["start"][:2]] + [p for p in spec["waypoints"]])
            ax.plot(wp[:, 0], wp[:, 1], ":", color="gray", lw=1)
            path = np.asarray(s["floor"]["path"])
            if len(path):
                sc_ = ax.scatter(path[:, 0], path[:, 1], c=path[:, 2], cmap="viridis", vmin=0, vmax=vmax, s=3)
        ax.set_aspect("equal")
        ax.set_title(f"section {panel['section']}" if panel else floor["world"], fontsize=9)
    for ax in list(axes.flat)[len(panels):]:
        ax.axis("off")
    if secs:
        fig.colorbar(sc_, ax=axes.ravel().tolist(), shrink=0.8, label="floor speed v [m/s]")
    fig.suptitle(f"{floor['world']}: energy-floor paths (dotted: the global path's waypoints)", fontsize=10)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def mission_points(mission: Mapping, clean_only: bool = True) -> tuple[dict[str, dict[str, list[Point]]], dict[str, list[Point]]]:
    """From a mission_bench JSON: variant -> section -> (time, energy) of each run's section, and
    variant -> (time, energy) of each whole run (only runs whose every section was clean)."""
    per: dict[str, dict[str, list[Point]]] = {}
    tot: dict[str, list[Point]] = {}
    for r in mission["runs"]:
        v = r["variant"]
        clean = [s["success"] and s["collisions"] == 0 for s in r["sections"]]
        for s, ok in zip(r["sections"], clean):
            if ok or not clean_only:
                per.setdefault(v, {}).setdefault(s["section"], []).append((s["time_s"], s["energy_j"]))
        if all(clean) or not clean_only:
            tot.setdefault(v, []).append((sum(s["time_s"] for s in r["sections"]), sum(s["energy_j"] for s in r["sections"])))
    return per, tot


def share_table(floor: Mapping, mission: Mapping, baseline: str = "E0", variant: str = "E") -> list[str]:
    """Markdown rows: per section the floor, the baseline's and the variant's mean energy over their
    clean runs, and the share of the avoidable energy the variant avoids."""
    per, _ = mission_points(mission)
    fl = sections_by_name(floor)
    drv = has_driven(floor)
    lines = [f"| section | floor J (s, m) | least time s (J) | {baseline} J (s) | {variant} J (s) | avoidable in {baseline} | "
             f"share of avoidable energy {variant} avoids |" +
             (f" floor driven in the simulator J (s) | share {variant} avoids, against the driven floor |" if drv else ""),
             "|---|---|---|---|---|---|---|" + ("---|---|" if drv else "")]
    sums = [0.0] * 8
    d_sum, d_clean = 0.0, True  # a drive that collided or missed the goal gives no share
    complete = True
    for name, s in fl.items():
        e_f = s["floor"]["energy_j"]
        b, v = per.get(baseline, {}).get(name, []), per.get(variant, {}).get(name, [])
        e_b, t_b = mean([p[1] for p in b]), mean([p[0] for p in b])
        e_v, t_v = mean([p[1] for p in v]), mean([p[0] for p in v])
        complete = complete and not (math.isnan(e_b) or math.isnan(e_v))
        row = (e_f, s["floor"]["time_s"], s["floor"]["length_m"], s["least_time"]["time_s"], s["least_time"]["energy_j"],
               e_b, e_v, t_b + t_v)
        sums = [a + x for a, x in zip(sums, row)]
        cells = ""
        if drv:
            d = driven(s)
            d_sum += d["energy_j"]
            clean = driven_clean(d)
            d_clean = d_clean and clean
            cells = (f" {d['energy_j']:.0f}{'' if clean else ' ⚠'} ({d['time_s']:.1f}) | "
                     f"{pct(avoided_share(e_b, e_v, d['energy_j'])) if clean else '– (not clean)'} |")
        lines.append(f"| {name} | {e_f:.0f} ({s['floor']['time_s']:.1f} s, {s['floor']['length_m']:.1f} m) | "
                     f"{s['least_time']['time_s']:.1f} ({s['least_time']['energy_j']:.0f} J) | {fmt(e_b, 0)} ({fmt(t_b, 1)}) | "
                     f"{fmt(e_v, 0)} ({fmt(t_v, 1)}) | {pct(avoidable_fraction(e_b, e_f))} | {pct(avoided_share(e_b, e_v, e_f))} |"
                     + cells)
    if complete and len(fl) > 1:
        t_b = sum(mean([p[0] for p in per[baseline][n]]) for n in fl)
        t_v = sum(mean([p[0] for p in per[variant][n]]) for n in fl)
        lines.append(f"| all | {sums[0]:.0f} ({sums[1]:.1f} s, {sums[2]:.1f} m) | {sums[3]:.1f} ({sums[4]:.0f} J) | "
                     f"{sums[5]:.0f} ({t_b:.1f}) | {sums[6]:.0f} ({t_v:.1f}) | {pct(avoidable_fraction(sums[5], sums[0]))} | "
                     f"{pct(avoided_share(sums[5], sums[6], sums[0]))} |" +
                     (f" {d_sum:.0f} ({sum(driven(s)['time_s'] for s in fl.values()):.1f}) | "
                      f"{pct(avoided_share(sums[5], sums[6], d_sum)) if d_clean else '– (not all clean)'} |" if drv else ""))
    return lines


def fmt(x: float, digits: int) -> str:
    return "–" if math.isnan(x) else f"{x:.{digits}f}"


def pct(x: float) -> str:
    return "–" if math.isnan(x) else f"{100 * x:.1f} %"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--floor", type=pathlib.Path, default=floor_path("warehouse"), help="energy_floor's JSON")
    ap.add_argument("--mission", type=pathlib.Path, default=None, help="a mission_bench JSON to place on the plane")
    ap.add_argument("--baseline", default="E0", help="the baseline variant of the share (default E0)")
    ap.add_argument("--variant", default="E", help="the variant whose share is computed (default E)")
    ap.add_argument("--out", type=pathlib.Path, default=None, help="PNG of the energy-time plane")
    ap.add_argument("--paths", type=pathlib.Path, default=None, help="PNG of the floor's paths over the map")
    args = ap.parse_args()
    floor = load_floor(args.floor)
    runs: dict[str, dict[str, list[Point]]] = {}
    totals: dict[str, list[Point]] | None = None
    if args.mission:
        with open(args.mission) as f:
            mission = json.load(f)
        print("\n".join(share_table(floor, mission, args.baseline, args.variant)))
        runs, totals = mission_points(mission)
    else:
        for s in floor["sections"]:
            line = (f"{s['section']}: floor (model) {s['floor']['energy_j']:.0f} J {s['floor']['time_s']:.1f} s "
                    f"{s['floor']['length_m']:.2f} m; least time (model) {s['least_time']['time_s']:.1f} s "
                    f"{s['least_time']['energy_j']:.0f} J")
            for prof, label in (("floor", "floor"), ("least_time", "least time")):
                d = driven(s, prof)
                if d is not None:
                    tr = d["tracking"]
                    line += (f"\n    {label} driven in the simulator: {d['energy_j']:.0f} J {d['time_s']:.1f} s "
                             f"({d['ratio_to_model']:.3f} x the model), {d['collisions']} collision(s), lateral max "
                             f"{100 * tr['lateral_max_m']:.1f} cm, end {tr['goal_distance_m']:.3f} m from the goal"
                             f"{'' if driven_clean(d) else ' ⚠ ' + d['reason']}")
            print(line)
        t = floor["totals"]
        print(f"all: floor (model) {t['floor_energy_j']:.0f} J {t['floor_time_s']:.1f} s; least time (model) "
              f"{t['least_time_s']:.1f} s {t['least_time_energy_j']:.0f} J")
        if "driven" in t:
            d = t["driven"]
            print(f"all, driven in the simulator ({d['sections']} sections): floor {d['floor_energy_j']:.0f} J "
                  f"{d['floor_time_s']:.1f} s ({d['floor_ratio']:.3f} x the model); least time {d['least_time_energy_j']:.0f} J "
                  f"{d['least_time_s']:.1f} s ({d['least_time_ratio']:.3f} x){'' if d['all_ok'] else ' ⚠ not all clean'}")
    if args.out:
        plot_energy_time(args.out, floor, runs, f"{floor['world']}: energy-time plane", totals)
        print(f"wrote {args.out}")
    if args.paths:
        plot_floor_paths(args.paths, floor)
        print(f"wrote {args.paths}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
