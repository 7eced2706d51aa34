#!/usr/bin/python3
"""Tables and figures of a mission benchmark run (mission_bench's JSON and trace).

Writes <stem>.md (our Table 2 or 3 beside the paper's; for the lab also <stem>_table3.json, the
Table 3 side by side per attempt; the energy breakdown per variant and per section), and PNGs: the
paths over the map (Fig. 10 / 13), the velocities (Fig. 11 / 14), the motor power (Fig. 12 / 15)
and the energy breakdown as stacked bars (<stem>_energy_breakdown.png), and prints the tables.
Reads mission_bench's and mission_node's JSON alike. Usage:
mission_report.py [--stem report/mission] [--section a]   (lab: --stem report/mission_lab)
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

import floor as energy_floor  # noqa: E402  (scripts/floor.py)

ROOT = pathlib.Path(__file__).resolve().parent.parent
from variant_colours import COLOURS  # noqa: E402  (scripts/ is on the path)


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


def clean(r: dict) -> bool:
    """A section (or a run's totals) that succeeded without collision."""
    return r.get("success", r.get("failed", 1) == 0) and r["collisions"] == 0


def paired_saving(base: list[dict], other: list[dict], key: str = "energy_j") -> tuple[float, float]:
    """Energy saving of `other` against `base` in %, positive = less energy, paired by seed (the
    runs of both variants with one seed share the noise), as mean ± std over the pairs where both
    succeeded without collision (a failed run's energy is not a mission's)."""
    b = {r["seed"]: r for r in base}
    pairs = [(b[r["seed"]][key], r[key]) for r in other if r["seed"] in b and clean(r) and clean(b[r["seed"]])]
    return mean_std([100.0 * (e0 - e1) / e0 for e0, e1 in pairs if e0 > 0])


def saving_text(base: list[dict], other: list[dict], repeat: int) -> str:
    """paired_saving as text, with the number of pairs when some seeds had no clean pair."""
    b = {r["seed"]: r for r in base}
    n = sum(1 for r in other if r["seed"] in b and clean(r) and clean(b[r["seed"]]))
    m, sd = paired_saving(base, other)
    if n == 0:
        return "–"
    return f"{m:.1f}" + (f" ± {sd:.1f}" if n > 1 else "") + (f" (n={n})" if n < len(other) else "")


def cms(rows: list[dict], key: str, digits: int) -> str:
    """Mean ± std over the clean rows only ('–' if none; no ± for one)."""
    good = [r for r in rows if clean(r)]
    return fmt(*mean_std([r[key] for r in good]), digits, len(good))


def ok_count(rows: list[dict]) -> str:
    return f"{sum(1 for r in rows if clean(r))}/{len(rows)}"


def section_runs(runs: list[dict], k: int) -> list[dict]:
    """Section k of every repetition, with the repetition's seed."""
    return [dict(r["sections"][k], seed=r["seed"]) for r in runs]


def ms(rows: list[dict], key: str, digits: int, repeat: int, scale: float = 1.0) -> str:
    return fmt(*[x * scale for x in mean_std([r[key] for r in rows])], digits, repeat)


def table(data: dict, paper: dict) -> str:
    runs = by_variant(data["runs"])
    repeat = data["repeat"]
    world = data["world"]
    variants = list(runs)
    base = "E0" if "E0" in runs else variants[0]
    lines = [f"# Mission benchmark: {world}", ""]
    lines.append(f"{repeat} repetition(s) per variant (mean ± std over noise seeds), energy_scale δ = {data['energy_scale']}, "
                 f"power model `{data['power_model']}`, headless, {data['wall_s']:.0f} s wall for all variants"
                 + (f" ({data['jobs']} run(s) at once on {data['machine']} at the start)." if "machine" in data else "."))
    lines.append("")
    # Totals per variant.
    lines.append(f"| variant | predictor | load | time s | distance m | energy J | saving vs {base} (%) | collisions | "
                 "failed sections | clean runs | planner ms (median) |")
    lines.append("|---|---|---|---|---|---|---|---|---|---|---|")
    for v in variants:
        t = [dict(totals(r), seed=r["seed"]) for r in runs[v]]
        saving = saving_text([dict(totals(r), seed=r["seed"]) for r in runs[base]], t, repeat)
        lines.append(f"| {v} | {runs[v][0]['predictor']} | {runs[v][0]['load']} | {ms(t, 'time_s', 1, repeat)} | "
                     f"{ms(t, 'distance_m', 1, repeat)} | {ms(t, 'energy_j', 0, repeat)} | "
                     f"{'–' if v == base else saving} | {sum(x['collisions'] for x in t)} | "
                     f"{sum(x['failed'] for x in t)} | {ok_count(t)} | "
                     f"{statistics.fmean(r['planner_cycle_median_ms'] for r in runs[v]):.2f} |")
    lines.append("")
    lines.append(f"Saving vs {base}: positive = less energy than {base}, paired by seed, over the seeds where both "
                 "runs (or sections) succeeded without collision ('–': no such pair). Time, distance and energy "
                 "average every run, failed ones included. Clean: succeeded without collision.")
    lines.append("")
    if "E" in runs and "E0" in runs:
        if world == "lab":
            lines += lab_table(runs, repeat, paper)[0]
        else:
            lines += section_table(runs, repeat, paper)
    lines.append("")
    lines += breakdown_table(data)
    problems = [(r["variant"], r["seed"], s["section"], s["reason"]) for r in data["runs"] for s in r["sections"] if s["reason"]]
    if problems:
        lines.append("")
        lines.append("Failures and collisions:")
        lines.append("")
        for v, seed, s, why in problems:
            lines.append(f"- {v}, seed {seed}, section {s}: {why}")
    return "\n".join(lines) + "\n"


def section_table(runs: dict, repeat: int, paper: dict) -> list[str]:
    """Per section, E0 vs E (mean ± std), ours beside the paper's Table 2."""
    cols = paper.get("columns", []) if paper else []
    prows = {row[0]: dict(zip(cols, row)) for row in paper.get("rows", [])} if paper else {}
    lines = ["Per section, general DWA (E0) vs energy-aware DWA (E), ours beside the paper's "
             "(CoM in cm; paper values in parentheses; time, distance, energy: mean ± std over the clean runs):", "",
             "| section | mass kg | CoM_l x, y | real CoM_g x, y | est. CoM_g x, y | time E0 / E s | distance E0 / E m | "
             "energy E0 / E J | saving vs E0 (%) |",
             "|---|---|---|---|---|---|---|---|---|"]
    for k, first in enumerate(runs["E"][0]["sections"]):
        name = first["section"]
        s0, s1 = section_runs(runs["E0"], k), section_runs(runs["E"], k)
        p = prows.get(name)
        par = (lambda *keys: " (" + ", ".join(str(p[x]) for x in keys) + ")") if p else (lambda *keys: "")
        par2 = (lambda a, b: f" ({p[a]} / {p[b]})") if p else (lambda a, b: "")
        fails = "" if all(clean(x) for x in s0 + s1) else " ⚠"
        est_x = statistics.fmean(x["est_com_x_m"] for x in s1) * 100
        est_y = statistics.fmean(x["est_com_y_m"] for x in s1) * 100
        lines.append(
            f"| {name}{fails} | {first['total_mass_kg']:.0f}{par('total_mass_kg')} | "
            f"{first['load_com_x_m']*100:.1f}, {first['load_com_y_m']*100:.1f}{par('rx_l', 'ry_l')} | "
            f"{first['real_com_x_m']*100:.1f}, {first['real_com_y_m']*100:.1f}{par('rx_g_real', 'ry_g_real')} | "
            f"{est_x:.1f}, {est_y:.1f}{par('rx_g_est', 'ry_g_est')} | "
            f"{cms(s0, 'time_s', 1)} / {cms(s1, 'time_s', 1)}{par2('time_E0', 'time_E')} | "
            f"{cms(s0, 'distance_m', 1)} / {cms(s1, 'distance_m', 1)}{par2('dist_E0', 'dist_E')} | "
            f"{cms(s0, 'energy_j', 0)} / {cms(s1, 'energy_j', 0)}{par2('energy_E0', 'energy_E')} | "
            f"{saving_text(s0, s1, repeat)}{par('efficiency_pct')} |")
    if paper and "total" in paper:
        t = paper["total"]
        lines.append("")
        lines.append(f"Paper totals: time {t['time_E0']} / {t['time_E']} s, distance {t['dist_E0']} / {t['dist_E']} m, "
                     f"energy {t['energy_E0']} / {t['energy_E']} J, saving {t['efficiency_pct']} %.")
    return lines


def lab_table(runs: dict, repeat: int, paper: dict) -> tuple[list[str], dict]:
    """Table 3 side by side: per attempt, ours (one loop, mean ± std over the repetitions) beside
    the paper's (its sums over 28 repetitions, divided by 28 to give one loop)."""
    cols = paper["columns"]
    prows = {f"attempt{row[0]}": dict(zip(cols, row)) for row in paper["rows"]}
    n_paper = 28
    lines = ["Table 3 side by side, per attempt and per loop: ours (mean ± std over the clean runs of "
             f"{repeat} repetition(s): succeeded without collision) beside the paper's (its sums over {n_paper} repetitions / {n_paper}; "
             "ET min → s, EC kJ → J). Saving vs E0: positive = less energy than E0 (paper: EE), paired by seed; n: clean pairs when not all.", "",
             "| attempt | mass kg | real CoM_g cm (paper) | est. CoM_g cm (paper) | clean E0 / E | time E0 / E s | paper s | "
             "distance E0 / E m | paper m | energy E0 / E J | paper J | saving vs E0 (%) | paper (%) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    out: dict = {"repeat": repeat, "paper_repetitions": n_paper, "attempts": []}
    all0, all1 = defaultdict(float), defaultdict(float)
    for k, first in enumerate(runs["E"][0]["sections"]):
        name = first["section"]
        s0, s1 = section_runs(runs["E0"], k), section_runs(runs["E"], k)
        p = prows[name]
        sav = paired_saving(s0, s1)
        fails = "" if all(x["success"] and x["collisions"] == 0 for x in s0 + s1) else " ⚠"
        est = (100 * statistics.fmean(x["est_com_x_m"] for x in s1), 100 * statistics.fmean(x["est_com_y_m"] for x in s1))
        per = lambda key, scale: p[key] * scale / n_paper  # noqa: E731
        lines.append(
            f"| {name[len('attempt'):]}{fails} | {first['total_mass_kg']:.1f} ({p['total_mass_kg']}) | "
            f"{100*first['real_com_x_m']:.1f}, {100*first['real_com_y_m']:.1f} ({p['rx_g_real']}, {p['ry_g_real']}) | "
            f"{est[0]:.1f}, {est[1]:.1f} ({p['rx_g_est']}, {p['ry_g_est']}) | {ok_count(s0)} / {ok_count(s1)} | "
            f"{cms(s0, 'time_s', 1)} / {cms(s1, 'time_s', 1)} | {per('ET_E0', 60):.1f} / {per('ET_E', 60):.1f} | "
            f"{cms(s0, 'distance_m', 1)} / {cms(s1, 'distance_m', 1)} | {per('DT_E0', 1):.1f} / {per('DT_E', 1):.1f} | "
            f"{cms(s0, 'energy_j', 0)} / {cms(s1, 'energy_j', 0)} | {per('EC_E0', 1000):.0f} / {per('EC_E', 1000):.0f} | "
            f"{saving_text(s0, s1, repeat)} | {p['EE_pct']} |")
        row = {"attempt": int(name[len("attempt"):]), "section": name, "total_mass_kg": first["total_mass_kg"],
               "real_com_cm": [100 * first["real_com_x_m"], 100 * first["real_com_y_m"]], "est_com_cm_E": list(est),
               "ours": {}, "paper_per_loop": {"time_s_E0": per("ET_E0", 60), "time_s_E": per("ET_E", 60),
                                              "distance_m_E0": per("DT_E0", 1), "distance_m_E": per("DT_E", 1),
                                              "energy_j_E0": per("EC_E0", 1000), "energy_j_E": per("EC_E", 1000),
                                              "saving_pct": p["EE_pct"]},
               "paper_row": p}
        for v, rows in (("E0", s0), ("E", s1)):
            for key in ("time_s", "distance_m", "energy_j"):
                m, sd = mean_std([r[key] for r in rows if clean(r)])
                row["ours"][f"{key}_{v}"] = {"mean": m, "std": sd}
                (all0 if v == "E0" else all1)[key] += m
            row["ours"][f"failed_{v}"] = sum(0 if r["success"] else 1 for r in rows)
            row["ours"][f"collisions_{v}"] = sum(r["collisions"] for r in rows)
        row["ours"]["saving_pct"] = {"mean": sav[0], "std": sav[1], "clean_pairs": sum(
            1 for a, b in zip(s0, s1) if clean(a) and clean(b))}
        out["attempts"].append(row)
    t = paper["total"]
    complete = all(clean(x) for k in range(len(runs["E"][0]["sections"]))
                   for x in section_runs(runs["E0"], k) + section_runs(runs["E"], k))
    tot_sav = 100 * (all0["energy_j"] - all1["energy_j"]) / all0["energy_j"] if complete else math.nan
    def pair(key: str, digits: int) -> str:
        return " / ".join("–" if math.isnan(a[key]) else f"{a[key]:.{digits}f}" for a in (all0, all1))

    lines.append(f"| all | | | | | {pair('time_s', 1)} | {t['ET_E0'] * 60 / n_paper:.1f} / "
                 f"{t['ET_E'] * 60 / n_paper:.1f} | {pair('distance_m', 1)} | "
                 f"{t['DT_E0'] / n_paper:.1f} / {t['DT_E'] / n_paper:.1f} | {pair('energy_j', 0)} | "
                 f"{t['EC_E0'] * 1000 / n_paper:.0f} / {t['EC_E'] * 1000 / n_paper:.0f} | "
                 f"{fmt(tot_sav, 0.0, 1, 1)} | {t['EE_pct']} |")
    lines.append("")
    lines.append("The last row sums the per-attempt means (one loop of each attempt); its saving is given only when every "
                 "run of every attempt was clean. ⚠: some run of the attempt failed or collided (see below). The paper's "
                 "rows are real-robot experiments, 28 repetitions nonstop; ours are the simulator, each repetition one "
                 "loop from rest at the station with its own noise seed.")
    nan_none = lambda x: None if math.isnan(x) else x  # noqa: E731
    all0 = {k: nan_none(x) for k, x in all0.items()}
    all1 = {k: nan_none(x) for k, x in all1.items()}
    out["total"] = {"ours": {"time_s_E0": all0["time_s"], "time_s_E": all1["time_s"], "distance_m_E0": all0["distance_m"],
                             "distance_m_E": all1["distance_m"], "energy_j_E0": all0["energy_j"],
                             "energy_j_E": all1["energy_j"],
                             "saving_pct": None if math.isnan(tot_sav) else tot_sav, "every_run_clean": complete},
                    "paper": t}
    return lines, out


# The energy breakdown's buckets (energy/energy_breakdown.hpp): they add up to the section's energy.
BUCKETS = [("idle_j", "idle", "#9e9e9e"), ("copper_j", "copper R i²", "#e6550d"),
           ("drivetrain_j", "drivetrain friction", "#756bb1"), ("wheel_rolling_j", "wheel rolling", "#3182bd"),
           ("caster_rolling_j", "caster rolling", "#9ecae1"), ("braking_j", "braking (no regen)", "#d62728"),
           ("kinetic_j", "kinetic (still moving)", "#fdd0a2"), ("residual_j", "residual", "#000000")]


def has_breakdown(data: dict) -> bool:
    return all("breakdown" in s for r in data["runs"] for s in r["sections"])


def itemised(data: dict) -> bool:
    return all(s["breakdown"]["itemised"] for r in data["runs"] for s in r["sections"])


def mean_breakdown(rows: list[dict]) -> dict[str, float] | None:
    """The breakdown averaged over the clean rows (sections or run totals); None if none is clean."""
    good = [r["breakdown"] for r in rows if clean(r)]
    if not good:
        return None
    keys = [k for k, _, _ in BUCKETS] + ["total_j", "turning_j"]
    return {k: statistics.fmean(b[k] for b in good) for k in keys}


def run_breakdown(run: dict) -> dict:
    """A run's totals with its breakdown summed over the sections."""
    keys = [k for k, _, _ in BUCKETS] + ["total_j", "turning_j"]
    out = dict(totals(run), seed=run["seed"])
    out["breakdown"] = {k: sum(s["breakdown"][k] for s in run["sections"]) for k in keys}
    return out


def breakdown_rows(data: dict) -> tuple[list[tuple[str, dict]], list[tuple[str, str, dict]]]:
    """Per variant the mission's mean breakdown, and per section and variant the section's (clean runs only)."""
    runs = by_variant(data["runs"])
    totals_rows, section_rows = [], []
    for v, rs in runs.items():
        m = mean_breakdown([run_breakdown(r) for r in rs])
        if m:
            totals_rows.append((v, m))
    first = next(iter(runs.values()))[0]["sections"]
    for k, sec in enumerate(first):
        for v, rs in runs.items():
            m = mean_breakdown(section_runs(rs, k))
            if m:
                section_rows.append((sec["section"], v, m))
    return totals_rows, section_rows


def breakdown_table(data: dict) -> list[str]:
    """Where the energy goes: the breakdown per variant (J and % of the total) and per section and variant (J)."""
    if not has_breakdown(data):
        return ["Energy breakdown: not in this report (written before the breakdown existed)."]
    if not itemised(data):
        return [f"Energy breakdown: not itemised under the `{data['power_model']}` power model (only dc_motor's "
                "P = τφ̇ + R i² + P_idle splits into losses; energy/energy_breakdown.hpp)."]
    totals_rows, section_rows = breakdown_rows(data)
    repeat = data["repeat"]
    names = [n for _, n, _ in BUCKETS]
    lines = ["## Where the energy goes", "",
             "The simulator splits each motor's electrical energy, from its ground truth, into the buckets below "
             "(exact definitions in `include/energy_dwa_local_planner/energy/energy_breakdown.hpp`); they add up to the "
             "energy of the section. *Kinetic*: energy still in the motion at the section's end. *Residual*: what the "
             "vehicle's energy balance does not close (contact compliance, wheel slip, integration). *Turning*: the part "
             "of the total the motors drew beyond the same translational torque and wheel speed on both wheels "
             "(the differential mode: yaw moment × ω plus the copper loss of the differential torque); it cuts "
             "across the buckets. " + (f"Means over the clean runs of {repeat} repetitions. " if repeat > 1 else "") +
             "Whole mission, J (% of the total):", "",
             "| variant | energy J | " + " | ".join(names) + " | turning |",
             "|---|---|" + "---|" * (len(names) + 1)]
    for v, m in totals_rows:
        cells = [f"{m[k]:.0f} ({100 * m[k] / m['total_j']:.1f} %)" for k, _, _ in BUCKETS]
        lines.append(f"| {v} | {m['total_j']:.0f} | " + " | ".join(cells) +
                     f" | {m['turning_j']:.0f} ({100 * m['turning_j'] / m['total_j']:.1f} %) |")
    lines += ["", "Per section and variant, J (turning: J and % of the section's energy):", "",
              "| section | variant | energy J | " + " | ".join(names) + " | turning |",
              "|---|---|---|" + "---|" * (len(names) + 1)]
    for sec, v, m in section_rows:
        digits = {"residual_j": 2, "kinetic_j": 1}
        cells = [f"{m[k]:.{digits.get(k, 0)}f}" for k, _, _ in BUCKETS]
        lines.append(f"| {sec} | {v} | {m['total_j']:.0f} | " + " | ".join(cells) +
                     f" | {m['turning_j']:.0f} ({100 * m['turning_j'] / m['total_j']:.1f} %) |")
    worst = max((abs(s["breakdown"]["residual_j"]) / s["breakdown"]["total_j"] for r in data["runs"]
                 for s in r["sections"] if s["breakdown"]["total_j"] > 0), default=0.0)
    lines += ["", f"Largest residual of any section of any run: {100 * worst:.3f} % of its energy."]
    return lines


def breakdown_figure(stem: pathlib.Path, data: dict) -> pathlib.Path | None:
    """Stacked bars of the breakdown: the whole mission per variant, and per section and variant; below,
    the turning share."""
    if not has_breakdown(data) or not itemised(data):
        return None
    totals_rows, section_rows = breakdown_rows(data)
    variants = [v for v, _ in totals_rows]
    sections = list(dict.fromkeys(s for s, _, _ in section_rows))
    fig = plt.figure(figsize=(15, 7.8))
    grid = fig.add_gridspec(2, 2, width_ratios=[1, 4.2], height_ratios=[3.2, 1], wspace=0.12, hspace=0.08)
    ax_t, ax_s = fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[0, 1])
    ax_tt, ax_st = fig.add_subplot(grid[1, 0], sharex=ax_t), fig.add_subplot(grid[1, 1], sharex=ax_s)

    def stack(ax, xs: list[float], ms: list[dict], width: float, legend: bool) -> None:
        bottom = np.zeros(len(xs))
        for key, name, colour in BUCKETS:
            h = np.array([max(0.0, m[key]) for m in ms])  # kinetic and residual may be a hair below 0
            ax.bar(xs, h, width, bottom=bottom, color=colour, edgecolor="white", linewidth=0.3,
                   label=name if legend else None)
            bottom += h

    xs_t = list(range(len(totals_rows)))
    stack(ax_t, xs_t, [m for _, m in totals_rows], 0.7, False)
    for x, (_, m) in zip(xs_t, totals_rows):
        ax_t.text(x, m["total_j"], f"{m['total_j']:.0f}", ha="center", va="bottom", fontsize=7)
    pad = max(0.0, (3 - len(xs_t)) / 2)  # one or two variants: bars of the usual width, centred
    ax_t.set_xlim(-0.6 - pad, len(xs_t) - 0.4 + pad)
    ax_t.set_ylabel("energy [J]")
    ax_t.set_title("whole mission", fontsize=10)
    ax_tt.bar(xs_t, [100 * m["turning_j"] / m["total_j"] for _, m in totals_rows],
              color=[COLOURS.get(v, "gray") for v in variants], width=0.7)
    ax_tt.set_xticks(xs_t, variants, rotation=45, ha="right", fontsize=8)
    ax_tt.set_ylabel("turning [%]")
    plt.setp(ax_t.get_xticklabels(), visible=False)

    n = len(variants)
    width = 0.8 / n
    xs, ms, colours, labels = [], [], [], []
    for i, sec in enumerate(sections):
        for j, v in enumerate(variants):
            m = next((m for s, vv, m in section_rows if s == sec and vv == v), None)
            if m is None:
                continue
            xs.append(i + (j - (n - 1) / 2) * width)
            ms.append(m)
            colours.append(COLOURS.get(v, "gray"))
            labels.append(v)
    stack(ax_s, xs, ms, width * 0.9, True)
    ax_s.set_title("per section (bars left to right: " + ", ".join(variants) + ")", fontsize=10)
    ax_s.legend(loc="upper left", ncol=4, fontsize=8, framealpha=0.9)
    ax_s.set_ylim(0, 1.25 * max(m["total_j"] for m in ms))
    plt.setp(ax_s.get_xticklabels(), visible=False)
    ax_st.bar(xs, [100 * m["turning_j"] / m["total_j"] for m in ms], width * 0.9, color=colours)
    ax_st.set_xticks(range(len(sections)), sections)
    ax_st.set_xlabel("section" if data["world"] != "lab" else "attempt")
    for v in variants:
        ax_st.bar([0], [0], color=COLOURS.get(v, "gray"), label=v)
    ax_st.legend(loc="upper right", ncol=len(variants), fontsize=7)
    for ax in (ax_t, ax_s, ax_tt, ax_st):
        ax.grid(axis="y", alpha=0.3)
    reps = f", mean of the clean runs of {data['repeat']} repetitions" if data["repeat"] > 1 else ""
    fig.suptitle(f"{data['world']}: where the energy goes (stacked: the buckets add up to the energy; "
                 f"below: the share spent turning){reps}", fontsize=11)
    path = pathlib.Path(str(stem) + "_energy_breakdown.png")
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path


def read_trace(stem: pathlib.Path) -> dict[str, dict[str, np.ndarray]]:
    cols: dict[str, dict[str, list]] = defaultdict(lambda: defaultdict(list))
    with open(str(stem) + "_trace.csv") as f:
        for row in csv.DictReader(f):
            c = cols[row["variant"]]
            for k, v in row.items():
                if k not in ("variant",):
                    c[k].append(v if k == "section" else float(v))
    return {v: {k: np.asarray(x) for k, x in c.items()} for v, c in cols.items()}


def draw_map(ax, scenario_path: pathlib.Path, marks: bool = True) -> None:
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
    for i, s in enumerate(sc["sections"] if marks else []):
        ax.plot(s["goal"]["x_m"], s["goal"]["y_m"], "o", ms=10, mfc="gold", mec="k")
        ax.annotate(str(i + 1) if i + 1 < len(sc["sections"]) else "end", (s["goal"]["x_m"], s["goal"]["y_m"]),
                    ha="center", va="center", fontsize=6)


def plot_sections(ax, t: dict[str, np.ndarray], colour, label: str, only: str | None = None,
                  failed: set[str] | frozenset = frozenset()) -> None:
    """One line per section (no line from one section's end to the next one's start); a cross
    where a failed section stopped."""
    names = list(dict.fromkeys(t["section"]))
    first = True
    for name in names:
        if only is not None and name != only:
            continue
        keep = t["section"] == name
        ax.plot(t["x_m"][keep], t["y_m"][keep], color=colour, lw=1.2, label=label if first else None)
        if name in failed and keep.any():
            ax.plot(t["x_m"][keep][-1], t["y_m"][keep][-1], "x", color=colour, ms=9, mew=2,
                    label=f"{label} failed" if only is not None else None)
        first = False


def failed_sections(data: dict) -> dict[str, set[str]]:
    """Per variant, the sections of its first repetition (the one in the trace) that failed or
    collided."""
    out: dict[str, set[str]] = {}
    for v, runs in by_variant(data["runs"]).items():
        out[v] = {s["section"] for s in runs[0]["sections"] if not clean(s)}
    return out


def figures(stem: pathlib.Path, world: str, section: str | None, data: dict) -> list[pathlib.Path]:
    trace = read_trace(stem)
    failed = failed_sections(data)
    scenario = ROOT / "worlds" / world / "scenario.yaml"
    shown = [v for v in ("E0", "E", "E-mlp", "E-oracle") if v in trace] or list(trace)
    out = []
    if world == "lab":
        # Every attempt drives the same loop: one panel per attempt.
        names = list(dict.fromkeys(np.concatenate([trace[v]["section"] for v in shown])))
        cols = 3
        rows = (len(names) + cols - 1) // cols
        fig, axes = plt.subplots(rows, cols, figsize=(16, 3.9 * rows), squeeze=False)
        for ax, name in zip(axes.flat, names):
            draw_map(ax, scenario, marks=False)
            for v in shown:
                plot_sections(ax, trace[v], COLOURS.get(v, None), v, only=name, failed=failed.get(v, set()))
            ax.set_title(name, fontsize=10)
            ax.set_aspect("equal")
            ax.legend(loc="center", fontsize=7)
        for ax in list(axes.flat)[len(names):]:
            ax.axis("off")
        fig.suptitle("lab: SGV paths per attempt, general DWA (E0) and energy-aware DWA (paper Figs 13, 20, 21), "
                     "first repetition (x: where a failed attempt stopped)")
    else:
        fig, ax = plt.subplots(figsize=(11, 7.5))
        draw_map(ax, scenario)
        for v in shown:
            plot_sections(ax, trace[v], COLOURS.get(v, None), v, failed=failed.get(v, set()))
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_title(f"{world}: SGV paths, general DWA (E0) and energy-aware DWA (paper Fig. 10)")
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
            t0 = t["t_s"][keep][0] if section else 0
            for ax, q in zip(axes, quantity):
                first = True
                for name in dict.fromkeys(t["section"][keep]):
                    part = keep & (t["section"] == name)
                    ax.plot(t["t_s"][part] - t0, t[q][part], color=COLOURS.get(v, None), lw=0.8, label=v if first else None)
                    first = False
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


def floor_section(stem: pathlib.Path, data: dict, with_figure: bool) -> str:
    """The runs against the energy floor (issue 12): per section the floor, E0, E and the share of
    the avoidable energy E avoids, and the energy-time plane (<stem>_energy_time.png). '' when
    energy_floor has not written <stem's folder>/floor_<world>.json."""
    path = energy_floor.floor_path(data["world"], stem.parent)
    variants = by_variant(data["runs"])
    if not path.exists() or "E0" not in variants or "E" not in variants:
        return ""
    fl = energy_floor.load_floor(path)
    lines = ["", "## Against the energy floor", "",
             f"The floor (`{path.name}`, from `energy_floor --world {data['world']}`): per section the least energy the "
             "route allows the SGV with its true load, and the least time (each with its own profile), from the core's "
             "models, within the planner's limits. E0, E: mean over the clean runs. Avoidable in E0: "
             "(E0 − floor) / E0. Share E avoids: (E0 − E) / (E0 − floor), 100 % at the floor. The floor is the energy of "
             "a feasible trajectory found on finite grids (see the floor's report for its convergence), and it knows "
             "the unexpected obstacles from the start." +
             (" Floor driven in the simulator: the floor's trajectory tracked through the same simulator "
              "(`energy_floor --drive`), so E − driven floor is the part of E's gap that is not the model-vs-simulator "
              "gap; ⚠: that drive touched a wall or obstacle or missed the goal (the floor's report says which), so it "
              "gives no share." if energy_floor.has_driven(fl) else ""), ""]
    lines += energy_floor.share_table(fl, data, "E0", "E")
    if with_figure:
        per, tot = energy_floor.mission_points(data)
        png = energy_floor.plot_energy_time(pathlib.Path(str(stem) + "_energy_time.png"), fl, per,
                                            f"{data['world']}: each variant's clean runs against the energy floor "
                                            "(star) and the least time (diamond)", tot)
        lines += ["", f"![{png.stem}]({png.name})"]
    return "\n".join(lines) + "\n"


def kept_figures(stem: pathlib.Path) -> list[pathlib.Path]:
    """The figures() PNGs that exist beside the stem, in figures()' order."""
    pngs = [pathlib.Path(str(stem) + f"_{name}.png") for name in ("paths", "velocities", "power")]
    missing = [p.name for p in pngs if not p.exists()]
    if missing:
        raise FileNotFoundError(f"--keep-figures: {', '.join(missing)} not found beside {stem}")
    return pngs


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--stem", type=pathlib.Path, default=ROOT / "report" / "mission", help="mission_bench's output stem")
    ap.add_argument("--section", default=None, help="only this section in the velocity and power figures "
                    "(default: all; lab: attempt1, as the paper's Figs 14-15)")
    ap.add_argument("--figures", choices=("all", "breakdown", "none"), default="all",
                    help="which PNGs: all, only the energy breakdown's (needs no trace), or none")
    ap.add_argument("--no-figures", action="store_true", help="same as --figures none")
    ap.add_argument("--keep-figures", action="store_true",
                    help="link the path, velocity and power figures already drawn beside the JSON instead of drawing "
                         "them (for a run whose trace is gone: the trace is not committed)")
    args = ap.parse_args()
    data = load_runs(args.stem)
    paper_all = json.load(open(ROOT / "reference" / "paper_tables.json"))
    paper = paper_all["table2_simulation_mission"] if data["world"] == "warehouse" else (
        paper_all["table3_experiments"] if data["world"] == "lab" else {})
    md = table(data, paper)
    md += floor_section(args.stem, data, not args.no_figures)
    if data["world"] == "lab" and "E" in by_variant(data["runs"]) and "E0" in by_variant(data["runs"]):
        _, side = lab_table(by_variant(data["runs"]), data["repeat"], paper)
        def finite(x):  # NaN (no clean run) as null: strict JSON
            if isinstance(x, dict):
                return {k: finite(v) for k, v in x.items()}
            if isinstance(x, list):
                return [finite(v) for v in x]
            return None if isinstance(x, float) and math.isnan(x) else x
        with open(str(args.stem) + "_table3.json", "w") as f:
            json.dump(finite(side), f, indent=1, allow_nan=False)
    which = "none" if args.no_figures else args.figures
    if args.keep_figures:
        for p in kept_figures(args.stem):
            md += f"\n![{p.stem}]({p.name})\n"
    elif which == "all":
        for p in figures(args.stem, data["world"], args.section or ("attempt1" if data["world"] == "lab" else None), data):
            md += f"\n![{p.stem}]({p.name})\n"
    if which in ("all", "breakdown"):
        p = breakdown_figure(args.stem, data)
        if p:
            md += f"\n![{p.stem}]({p.name})\n"
    with open(args.stem.with_suffix(".md"), "w") as f:
        f.write(md)
    print(md)
    return 0


if __name__ == "__main__":
    sys.exit(main())
