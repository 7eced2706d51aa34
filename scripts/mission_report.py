#!/usr/bin/python3
"""Tables and figures of a mission benchmark run (mission_bench's JSON and trace).

Writes <stem>.md (our Table 2 or 3 beside the paper's), and PNGs: the paths over the map
(Fig. 10 / 13), the velocities (Fig. 11 / 14) and the motor power (Fig. 12 / 15), and prints the
table. Usage: mission_report.py [--stem report/mission] [--world warehouse] [--section a]
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import pathlib
import statistics
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402
from PIL import Image  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
COLOURS = {"E0": "tab:red", "E": "tab:blue", "E-nominal": "tab:orange", "E-oracle": "tab:green",
           "E-mlp": "tab:purple", "E-mlp-nominal": "tab:brown", "E-mlp-oracle": "tab:olive"}


def mean_std(values: list[float]) -> tuple[float, float]:
    if not values:
        return math.nan, math.nan
    return statistics.fmean(values), (statistics.stdev(values) if len(values) > 1 else 0.0)


def fmt(m: float, s: float, digits: int = 1, repeat: int = 1) -> str:
    if math.isnan(m):
        return "–"
    return f"{m:.{digits}f}" + (f" ± {s:.{digits}f}" if repeat > 1 else "")


def load_runs(stem: pathlib.Path) -> dict:
    with open(stem.with_suffix(".json")) as f:
        return json.load(f)


def by_variant(runs: list[dict]) -> dict[str, list[dict]]:
    out: dict[str, list[dict]] = defaultdict(list)
    for r in runs:
        out[r["variant"]].append(r)
    return out


def totals(run: dict) -> dict[str, float]:
    secs = run["sections"]
    return {"time_s": sum(s["time_s"] for s in secs), "distance_m": sum(s["distance_m"] for s in secs),
            "energy_j": sum(s["energy_j"] for s in secs), "collisions": sum(s["collisions"] for s in secs),
            "failed": sum(0 if s["success"] else 1 for s in secs)}


def table(data: dict, paper: dict) -> str:
    runs = by_variant(data["runs"])
    repeat = data["repeat"]
    world = data["world"]
    variants = list(runs)
    base = "E0" if "E0" in runs else variants[0]
    lines = [f"# Mission benchmark: {world}", ""]
    lines.append(f"{repeat} repetition(s) per variant (mean ± std over seeds), energy_scale δ = {data['energy_scale']}, "
                 f"power model `{data['power_model']}`, headless, {data['wall_s']:.0f} s wall for all variants.")
    lines.append("")
    # Totals per variant.
    lines.append("| variant | predictor | load | time s | distance m | energy J | vs E0 | collisions | failed sections | planner ms (median) |")
    lines.append("|---|---|---|---|---|---|---|---|---|---|")
    base_e = statistics.fmean(totals(r)["energy_j"] for r in runs[base])
    for v in variants:
        t = [totals(r) for r in runs[v]]
        e = mean_std([x["energy_j"] for x in t])
        saving = 100.0 * (base_e - e[0]) / base_e
        lines.append(f"| {v} | {runs[v][0]['predictor']} | {runs[v][0]['load']} | {fmt(*mean_std([x['time_s'] for x in t]), 1, repeat)} | "
                     f"{fmt(*mean_std([x['distance_m'] for x in t]), 1, repeat)} | {fmt(*e, 0, repeat)} | "
                     f"{'–' if v == base else f'{saving:+.1f} %'} | {sum(x['collisions'] for x in t)} | "
                     f"{sum(x['failed'] for x in t)} | {statistics.fmean(r['planner_cycle_median_ms'] for r in runs[v]):.2f} |")
    lines.append("")
    # Per section, E0 vs E, beside the paper.
    if "E" in runs and "E0" in runs:
        prows = {row[0]: row for row in paper.get("rows", [])} if paper else {}
        lines.append("Per section, general DWA (E0) vs energy-aware DWA (E), ours beside the paper's "
                     "(CoM in cm; paper columns in parentheses):")
        lines.append("")
        lines.append("| section | mass kg | CoM_l x, y | real CoM_g x, y | est. CoM_g x, y | time E0 / E s | distance E0 / E m | "
                     "energy E0 / E J | saving % |")
        lines.append("|---|---|---|---|---|---|---|---|---|")
        names = [s["section"] for s in runs["E"][0]["sections"]]
        for k, name in enumerate(names):
            s0 = [r["sections"][k] for r in runs["E0"]]
            s1 = [r["sections"][k] for r in runs["E"]]
            first = s1[0]
            e0 = statistics.fmean(x["energy_j"] for x in s0)
            e1 = statistics.fmean(x["energy_j"] for x in s1)
            est_x = statistics.fmean(x["est_com_x_m"] for x in s1) * 100
            est_y = statistics.fmean(x["est_com_y_m"] for x in s1) * 100
            p = prows.get(name)
            pp = (lambda i: f" ({p[i]})") if p else (lambda i: "")
            fails = "" if all(x["success"] for x in s0 + s1) else " ⚠"
            lines.append(
                f"| {name}{fails} | {first['total_mass_kg']:.0f}{pp(3)} | {first['load_com_x_m']*100:.1f}, {first['load_com_y_m']*100:.1f}"
                f"{(' (' + str(p[4]) + ', ' + str(p[5]) + ')') if p else ''} | "
                f"{first['real_com_x_m']*100:.1f}, {first['real_com_y_m']*100:.1f}{(' (' + str(p[6]) + ', ' + str(p[7]) + ')') if p else ''} | "
                f"{est_x:.1f}, {est_y:.1f}{(' (' + str(p[8]) + ', ' + str(p[9]) + ')') if p else ''} | "
                f"{statistics.fmean(x['time_s'] for x in s0):.1f} / {statistics.fmean(x['time_s'] for x in s1):.1f}"
                f"{(' (' + str(p[10]) + ' / ' + str(p[11]) + ')') if p else ''} | "
                f"{statistics.fmean(x['distance_m'] for x in s0):.1f} / {statistics.fmean(x['distance_m'] for x in s1):.1f}"
                f"{(' (' + str(p[12]) + ' / ' + str(p[13]) + ')') if p else ''} | "
                f"{e0:.0f} / {e1:.0f}{(' (' + str(p[14]) + ' / ' + str(p[15]) + ')') if p else ''} | "
                f"{100*(e0-e1)/e0:+.1f}{(' (' + str(p[16]) + ')') if p else ''} |")
        if paper and "total" in paper:
            t = paper["total"]
            lines.append("")
            lines.append(f"Paper totals: time {t.get('time_E0', t.get('ET_E0'))} / {t.get('time_E', t.get('ET_E'))}, "
                         f"distance {t.get('dist_E0', t.get('DT_E0'))} / {t.get('dist_E', t.get('DT_E'))}, energy "
                         f"{t.get('energy_E0', t.get('EC_E0'))} / {t.get('energy_E', t.get('EC_E'))}, saving "
                         f"{t.get('efficiency_pct', t.get('EE_pct'))} %.")
    problems = [(r["variant"], s["section"], s["reason"]) for r in data["runs"] for s in r["sections"] if s["reason"]]
    if problems:
        lines.append("")
        lines.append("Failures and collisions:")
        lines.append("")
        for v, s, why in problems:
            lines.append(f"- {v}, section {s}: {why}")
    return "\n".join(lines) + "\n"


def read_trace(stem: pathlib.Path) -> dict[str, dict[str, np.ndarray]]:
    cols: dict[str, dict[str, list]] = defaultdict(lambda: defaultdict(list))
    with open(str(stem) + "_trace.csv") as f:
        for row in csv.DictReader(f):
            c = cols[row["variant"]]
            for k, v in row.items():
                if k not in ("variant",):
                    c[k].append(v if k == "section" else float(v))
    return {v: {k: np.asarray(x) for k, x in c.items()} for v, c in cols.items()}


def draw_map(ax, scenario_path: pathlib.Path) -> None:
    sc = yaml.safe_load(open(scenario_path))
    mp = yaml.safe_load(open(scenario_path.parent / sc["map"]))
    img = np.asarray(Image.open(scenario_path.parent / mp["image"]).convert("L"))
    res = mp["resolution"]
    ox, oy = mp["origin"][0], mp["origin"][1]
    h, w = img.shape
    ax.imshow(img, cmap="gray", extent=(ox, ox + w * res, oy, oy + h * res), vmin=0, vmax=255)
    for o in sc.get("obstacles", []):
        if o["shape"] == "box":
            ax.add_patch(plt.Rectangle((o["x_m"] - o["length_m"] / 2, o["y_m"] - o["width_m"] / 2), o["length_m"], o["width_m"],
                                       angle=math.degrees(o.get("yaw_rad", 0.0)), rotation_point="center", color="black"))
        else:
            ax.add_patch(plt.Circle((o["x_m"], o["y_m"]), o["radius_m"], color="black"))
    pts = [(sc["start"]["x_m"], sc["start"]["y_m"])]
    for s in sc["sections"]:
        pts += [tuple(p) for p in s["waypoints"]]
    pts = np.asarray(pts)
    ax.plot(pts[:, 0], pts[:, 1], ":", color="gray", lw=1, label="global path (waypoints)")
    for i, s in enumerate(sc["sections"]):
        ax.plot(s["goal"]["x_m"], s["goal"]["y_m"], "o", ms=10, mfc="gold", mec="k")
        ax.annotate(str(i + 1) if i + 1 < len(sc["sections"]) else "end", (s["goal"]["x_m"], s["goal"]["y_m"]),
                    ha="center", va="center", fontsize=6)


def figures(stem: pathlib.Path, world: str, section: str | None) -> list[pathlib.Path]:
    trace = read_trace(stem)
    scenario = ROOT / "worlds" / world / "scenario.yaml"
    shown = [v for v in ("E0", "E", "E-mlp", "E-oracle") if v in trace] or list(trace)
    out = []
    fig, ax = plt.subplots(figsize=(11, 7.5))
    draw_map(ax, scenario)
    for v in shown:
        t = trace[v]
        ax.plot(t["x_m"], t["y_m"], color=COLOURS.get(v, None), lw=1.2, label=v)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"{world}: SGV paths, general DWA (E0) and energy-aware DWA (paper Fig. {10 if world == 'warehouse' else 13})")
    ax.legend(loc="upper right", fontsize=8)
    path = pathlib.Path(str(stem) + "_paths.png")
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    out.append(path)
    for quantity, ylabels, fname, figno in ((("v_mps", "omega_rps"), ("v [m/s]", "ω [rad/s]"), "velocities", (11, 14)),
                                            (("power_right_w", "power_left_w"), ("P right [W]", "P left [W]"), "power", (12, 15))):
        fig, axes = plt.subplots(2, 1, figsize=(11, 6), sharex=True)
        for v in shown:
            t = trace[v]
            keep = np.ones(len(t["t_s"]), bool) if section is None else (t["section"] == section)
            for ax, q in zip(axes, quantity):
                ax.plot(t["t_s"][keep] - (t["t_s"][keep][0] if section else 0), t[q][keep], color=COLOURS.get(v, None), lw=0.8, label=v)
        for ax, yl in zip(axes, ylabels):
            ax.set_ylabel(yl)
            ax.grid(alpha=0.3)
        axes[0].legend(fontsize=8)
        axes[-1].set_xlabel("time [s]" + (f" (section {section})" if section else ""))
        axes[0].set_title(f"{world}: {fname} of E0 and E (paper Fig. {figno[0] if world == 'warehouse' else figno[1]})")
        path = pathlib.Path(str(stem) + f"_{fname}.png")
        fig.savefig(path, dpi=110, bbox_inches="tight")
        plt.close(fig)
        out.append(path)
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--stem", type=pathlib.Path, default=ROOT / "report" / "mission", help="mission_bench's output stem")
    ap.add_argument("--section", default=None, help="only this section in the velocity and power figures")
    ap.add_argument("--no-figures", action="store_true")
    args = ap.parse_args()
    data = load_runs(args.stem)
    paper_all = json.load(open(ROOT / "reference" / "paper_tables.json"))
    paper = paper_all["table2_simulation_mission"] if data["world"] == "warehouse" else (
        paper_all["table3_experiments"] if data["world"] == "lab" else {})
    md = table(data, paper)
    if not args.no_figures:
        for p in figures(args.stem, data["world"], args.section):
            md += f"\n![{p.stem}]({p.name})\n"
    with open(args.stem.with_suffix(".md"), "w") as f:
        f.write(md)
    print(md)
    return 0


if __name__ == "__main__":
    sys.exit(main())
