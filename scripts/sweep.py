#!/usr/bin/python3
"""sweep: the energy-time sweep (issue 12, item 4) that chooses the shipped energy_scale.

Runs the headless mission_bench (the same simulator, planner core and load estimator as every
mission report) for

  E   the energy-aware DWA (estimated load) at each energy_scale δ of --energy-scales, and
  E0  the general DWA (δ = 0) at a handful of settings of its own weights (--e0): the shipped
      weights and path_distance_bias, goal_distance_bias, forward_velocity_scale and max_vel_x
      moved one at a time, set through mission_bench --param,

on each world (default: the warehouse and the lab, 2 noise seeds each; E0's moved weights on the
first world only, --e0-worlds), every point with the same seeds. E at δ = 0 is the general DWA, so by
default it takes E0 shipped's runs (--run-zero runs it as well; test_sweep checks they agree). Per point and world it gives the mean mission energy and time over the clean runs
(every section reached, no collision), and plots both fronts on the energy-time plane beside the
energy floor of the route (report/floor_<world>_free.json and report/floor_<world>.json, written by
the energy_floor tool).

The rule that picks δ (select(); stated in the report too):
  1. eligible: every run of the point in every world is clean, and in every world its mean time
     is no longer than that of E0 with the shipped weights (the reference);
  2. score: the point's energy relative to the reference's, per world (paired by seed, mean over
     the seeds), averaged over the worlds (each world counts the same);
  3. the least score wins; points within --tie-pct (default 0.3 %, about two standard errors of
     the seed-to-seed noise of the score measured here) of it are a tie, which goes to the
     smallest δ (the one that departs least from the path-following DWA).

With --confirm-movebase it then drives E0, E at the shipped δ and E at the picked δ through the
real move_base (scripts/movebase_bench.py, the warehouse, its own report in report/sweep_movebase/)
and puts the result beside the headless one. Writes report/sweep.{json,md} and
report/sweep_energy_time.png; --from-json writes them again from an earlier sweep.json.

  scripts/sweep.py -j 2                                    # the sweep, 2 mission_bench at a time
  scripts/sweep.py -j 2 --confirm-movebase --port 11800    # and the move_base check
  scripts/sweep.py --worlds corridor:1 --energy-scales 0,3 --e0 shipped --out-dir /tmp/s
"""
from __future__ import annotations

import argparse
import json
import math
import os
import pathlib
import re
import statistics
import subprocess
import sys
import time
from collections.abc import Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import dataclass, field

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))
import movebase_bench  # noqa: E402  (machine: the line every report names its machine with)
WS = ROOT / ".build" / "ws"
PKG = "energy_dwa_local_planner"
MISSION_BENCH = WS / "devel" / "lib" / PKG / "mission_bench"

DEFAULT_SCALES = "0,0.5,1,2,3,5,8,12"
DEFAULT_WORLDS = "warehouse:2,lab:2"
# E0's settings: name -> the planner parameters set over config/planner.yaml (mission_bench --param).
E0_SETTINGS: dict[str, dict[str, float]] = {
    "shipped": {},
    "pdist16": {"path_distance_bias": 16.0},
    "pdist64": {"path_distance_bias": 64.0},
    "gdist12": {"goal_distance_bias": 12.0},
    "gdist48": {"goal_distance_bias": 48.0},
    "fvel2": {"forward_velocity_scale": 2.0},
    "fvel8": {"forward_velocity_scale": 8.0},
    "vmax0.6": {"max_vel_x": 0.6, "max_vel_trans": 0.6},
}
DEFAULT_E0 = "shipped,pdist16,pdist64,gdist48,fvel8,vmax0.6"
REFERENCE = "E0 shipped"
TIE_PCT = 0.3


@dataclass(frozen=True)
class Point:
    """One planner setting of the sweep."""
    family: str                      # "E" or "E0"
    name: str                        # "E δ=3", "E0 pdist16"
    energy_scale: float
    params: tuple[tuple[str, float], ...] = ()

    def args(self) -> list[str]:
        out = ["--variants", self.family, "--energy-scale", repr(self.energy_scale)]
        for k, v in self.params:
            out += ["--param", f"{k}={v:g}"]
        return out


@dataclass
class Job:
    point: Point
    world: str
    seed: int
    out_dir: pathlib.Path
    record: dict = field(default_factory=dict)


def e_point(delta: float) -> Point:
    return Point("E", f"E δ={delta:g}", delta)


def e0_point(setting: str) -> Point:
    if setting not in E0_SETTINGS:
        raise ValueError(f"--e0: unknown setting {setting!r}, expected some of {', '.join(E0_SETTINGS)}")
    return Point("E0", f"E0 {setting}", 0.0, tuple(sorted(E0_SETTINGS[setting].items())))


def parse_scales(text: str) -> list[float]:
    out = []
    for part in text.split(","):
        part = part.strip()
        try:
            d = float(part)
        except ValueError:
            raise ValueError(f"--energy-scales: {part!r} is not a number (expected a comma list such as 0,1,3)") from None
        if not (math.isfinite(d) and d >= 0):
            raise ValueError(f"--energy-scales: {part!r}: expected a finite value >= 0")
        out.append(d)
    if len(set(out)) != len(out):
        raise ValueError(f"--energy-scales: {text!r} repeats a value")
    return out


def parse_worlds(text: str) -> dict[str, int]:
    """'warehouse:2,lab:3' -> {world: seeds}."""
    out: dict[str, int] = {}
    for part in text.split(","):
        name, _, n = part.strip().partition(":")
        try:
            seeds = int(n) if n else 1
        except ValueError:
            raise ValueError(f"--worlds: {part!r}: expected WORLD or WORLD:SEEDS with SEEDS a whole number") from None
        if seeds < 1:
            raise ValueError(f"--worlds: {part!r}: expected at least 1 seed")
        if not (ROOT / "worlds" / name / "scenario.yaml").exists():
            raise ValueError(f"--worlds: no worlds/{name}/scenario.yaml")
        out[name] = seeds
    return out


# ----- running

def run_job(job: Job) -> dict:
    """One mission_bench run: one point, one world, one seed. Returns its record."""
    job.out_dir.mkdir(parents=True, exist_ok=True)
    cmd = [str(MISSION_BENCH), "--world", job.world, "--repeat", "1", "--seed", str(job.seed),
           "--out-dir", str(job.out_dir)] + job.point.args()
    t0 = time.monotonic()
    with open(job.out_dir / "mission_bench.log", "w") as log:
        done = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT)
    rec = {"family": job.point.family, "point": job.point.name, "energy_scale": job.point.energy_scale,
           "params": dict(job.point.params), "world": job.world, "seed": job.seed,
           "wall_s": time.monotonic() - t0, "failure": "", "sections": []}
    found = sorted(job.out_dir.glob("mission*.json"))
    if done.returncode != 0 or not found:
        tail = (job.out_dir / "mission_bench.log").read_text(errors="replace").strip().splitlines()[-3:]
        rec["failure"] = f"mission_bench exited with {done.returncode}: {' / '.join(tail)}"
        return rec
    data = json.loads(found[0].read_text())
    run = data["runs"][0]
    rec["planner_overrides"] = data.get("planner_overrides", [])
    rec["sections"] = [{k: s[k] for k in ("section", "time_s", "distance_m", "energy_j", "collisions", "success", "reason")}
                       for s in run["sections"]]
    return rec


def clean(rec: Mapping) -> bool:
    """The run drove every section to its goal without collision."""
    return not rec["failure"] and bool(rec["sections"]) and all(s["success"] and s["collisions"] == 0 for s in rec["sections"])


def total(rec: Mapping, key: str) -> float:
    return sum(s[key] for s in rec["sections"])


# ----- the numbers and the rule

def mean_sd(values: Sequence[float]) -> tuple[float, float]:
    if not values:
        return math.nan, math.nan
    return statistics.fmean(values), (statistics.stdev(values) if len(values) > 1 else 0.0)


def summarise(records: Sequence[Mapping]) -> dict[str, dict[str, dict]]:
    """point -> world -> {runs, clean, energy_j, energy_sd, time_s, time_sd, distance_m, seeds: {seed: (E, t)}}."""
    out: dict[str, dict[str, dict]] = {}
    for r in records:
        out.setdefault(r["point"], {}).setdefault(r["world"], {"runs": 0, "clean": 0, "seeds": {}})
        w = out[r["point"]][r["world"]]
        w["runs"] += 1
        if clean(r):
            w["clean"] += 1
            w["seeds"][str(r["seed"])] = [total(r, "energy_j"), total(r, "time_s"), total(r, "distance_m")]
    for per in out.values():
        for w in per.values():
            vals = list(w["seeds"].values())
            w["energy_j"], w["energy_sd"] = mean_sd([v[0] for v in vals])
            w["time_s"], w["time_sd"] = mean_sd([v[1] for v in vals])
            w["distance_m"], _ = mean_sd([v[2] for v in vals])
    return out


def relative(point: Mapping[str, dict], ref: Mapping[str, dict], world: str, index: int) -> tuple[float, float]:
    """Mean and standard error over the seeds both ran clean of point / reference (index 0: energy, 1: time)."""
    a, b = point[world]["seeds"], ref[world]["seeds"]
    ratios = [a[s][index] / b[s][index] for s in a if s in b]
    if not ratios:
        return math.nan, math.nan
    m, sd = mean_sd(ratios)
    return m, sd / math.sqrt(len(ratios))


def select(summary: Mapping[str, Mapping[str, dict]], deltas: Mapping[str, float], worlds: Sequence[str],
           reference: str = REFERENCE, tie_pct: float = TIE_PCT) -> dict:
    """The rule of the module's docstring over the E points `deltas` (name -> δ).

    Returns {"pick": name or None, "energy_scale": δ or None, "best": name, "candidates": {name: {eligible,
    why, score, score_se, time_ratio}}, "reference": reference, "tie_pct": tie_pct}."""
    if reference not in summary:
        raise ValueError(f"the reference {reference!r} was not run")
    ref = summary[reference]
    cands: dict[str, dict] = {}
    for name, delta in deltas.items():
        per = summary.get(name, {})
        why = []
        scores, ses, times = [], [], []
        for w in worlds:
            s = per.get(w)
            if s is None or s["runs"] == 0:
                why.append(f"{w}: not run")
                continue
            if s["clean"] < s["runs"]:
                why.append(f"{w}: {s['runs'] - s['clean']} of {s['runs']} runs not clean")
                continue
            if ref[w]["clean"] == 0:
                why.append(f"{w}: the reference has no clean run")
                continue
            e, e_se = relative(per, ref, w, 0)
            t, _ = relative(per, ref, w, 1)
            scores.append(e)
            ses.append(e_se)
            times.append(t)
            if s["time_s"] > ref[w]["time_s"]:
                why.append(f"{w}: slower than {reference} ({s['time_s']:.1f} s > {ref[w]['time_s']:.1f} s)")
        ok = not why and len(scores) == len(worlds)
        cands[name] = {"energy_scale": delta, "eligible": ok, "why": "; ".join(why),
                       "score": statistics.fmean(scores) if len(scores) == len(worlds) else math.nan,
                       "score_se": math.sqrt(sum(x * x for x in ses)) / len(ses) if len(ses) == len(worlds) else math.nan,
                       "time_ratio": statistics.fmean(times) if len(times) == len(worlds) else math.nan}
    eligible = {n: c for n, c in cands.items() if c["eligible"]}
    out = {"reference": reference, "tie_pct": tie_pct, "candidates": cands, "pick": None, "energy_scale": None, "best": None,
           "tied": []}
    if not eligible:
        return out
    best = min(eligible, key=lambda n: (eligible[n]["score"], eligible[n]["energy_scale"]))
    tied = [n for n, c in eligible.items() if c["score"] <= eligible[best]["score"] + tie_pct / 100.0]
    pick = min(tied, key=lambda n: eligible[n]["energy_scale"])
    out.update(pick=pick, energy_scale=eligible[pick]["energy_scale"], best=best,
               tied=sorted(tied, key=lambda n: eligible[n]["energy_scale"]))
    return out


def shipped_energy_scale() -> float:
    import yaml

    return float(yaml.safe_load(open(ROOT / "config" / "planner.yaml"))["energy_scale"])


# ----- floors

def floors_of(world: str, floor_dir: pathlib.Path) -> dict[str, dict]:
    """route -> {energy_j, time_s, least_time_s, least_time_energy_j} from floor_<world>_free.json and floor_<world>.json."""
    import floor as fl  # scripts/floor.py

    out = {}
    for route, path in (("free", floor_dir / f"floor_{world}_free.json"), ("waypoints", floor_dir / f"floor_{world}.json")):
        if not path.exists():
            continue
        data = fl.load_floor(path)
        (ft, fe), (lt, le) = fl.totals_points(data)
        out[route] = {"file": path.name, "route": data.get("route", route), "energy_j": fe, "time_s": ft,
                      "least_time_s": lt, "least_time_energy_j": le, "all_ok": data.get("totals", {}).get("all_ok", True)}
    return out


# ----- the figure

def world_panel(ax, w: str, summary: Mapping, e_pts: Sequence[Point], e0_pts: Sequence[Point], floors: Mapping,
                choice: Mapping, shipped: float, label_e0: bool) -> None:
    """One world's energy-time plane: E's front by δ, E0's settings, the pick, the value shipped before, the floors."""
    def xy(p: Point) -> tuple[float, float, float, float] | None:
        s = summary.get(p.name, {}).get(w)
        if not s or s["clean"] == 0:
            return None
        return s["time_s"], s["energy_j"], s["time_sd"], s["energy_sd"]
    es = [(p, xy(p)) for p in e_pts if xy(p)]
    if es:
        ax.errorbar([v[0] for _, v in es], [v[1] for _, v in es], xerr=[v[2] for _, v in es],
                    yerr=[v[3] for _, v in es], color="tab:blue", marker="o", ms=5, lw=1.2, capsize=2,
                    label="E: energy_scale δ (label)", zorder=3)
        for p, v in es:
            unclean = summary[p.name][w]["clean"] < summary[p.name][w]["runs"]
            ax.annotate(f"{p.energy_scale:g}" + ("!" if unclean else ""), (v[0], v[1]), textcoords="offset points",
                        xytext=(5, 4), fontsize=8, color="tab:blue")
    first = True
    for p in e0_pts:
        v = xy(p)
        if not v:
            continue
        ref = p.name == REFERENCE
        ax.errorbar([v[0]], [v[1]], xerr=[v[2]], yerr=[v[3]], color="tab:red", marker="s", ms=6,
                    mfc="tab:red" if ref else "white", ls="none", capsize=2, zorder=3,
                    label="E0: its weights (filled: shipped)" if first else None)
        first = False
        if label_e0:
            ax.annotate(p.name.removeprefix("E0 "), (v[0], v[1]), textcoords="offset points", xytext=(5, -9), fontsize=7,
                        color="tab:red")
    for name, ring, label in ((choice.get("pick"), "black", "picked by the rule"),
                              (f"E δ={shipped:g}", "tab:green", f"shipped before (δ={shipped:g})")):
        s = summary.get(name or "", {}).get(w)
        if s and s["clean"]:
            ax.scatter([s["time_s"]], [s["energy_j"]], s=220 if ring == "black" else 140, facecolors="none",
                       edgecolors=ring, lw=1.6, label=label, zorder=4)
    ref = summary.get(REFERENCE, {}).get(w)
    if ref and ref["clean"]:
        ax.axvline(ref["time_s"], color="tab:red", lw=0.8, ls=":", label=f"time of {REFERENCE}: the rule's limit")
    fl = floors.get(w, {})
    for route, label in (("free", "floor, free route"), ("waypoints", "floor, waypoint route")):
        if route in fl:
            f = fl[route]
            edge = "black" if route == "free" else "dimgray"
            ax.scatter([f["time_s"]], [f["energy_j"]], marker="*", s=180, edgecolors=edge,
                       facecolors="black" if route == "free" else "none", label=label, zorder=4)
            ax.scatter([f["least_time_s"]], [f["least_time_energy_j"]], marker="D", s=40, facecolors="none",
                       edgecolors=edge, label=f"least time, {route} route", zorder=4)
    ax.set_title(f"{w}: whole mission, mean ± sd over seeds" + ("" if fl else " (zoomed on the planners)"), fontsize=10)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("energy (J)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="lower right" if fl else "best")


def plot(out: pathlib.Path, summary: Mapping, points: Sequence[Point], worlds: Sequence[str], floors: Mapping,
         choice: Mapping, shipped: float) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    e_pts = [p for p in points if p.family == "E"]
    e0_pts = [p for p in points if p.family == "E0"]
    # Top row: each world's plane with the floor; bottom row: the same zoomed on the planners' points.
    fig, axes = plt.subplots(2, len(worlds) + 1, figsize=(6.2 * (len(worlds) + 1), 10.4), squeeze=False)
    for col, w in enumerate(worlds):
        for row, with_floor in ((0, True), (1, False)):
            world_panel(axes[row][col], w, summary, e_pts, e0_pts, floors if with_floor else {}, choice, shipped,
                        label_e0=not with_floor)
    # Bottom right: E's front alone (δ > 0) in the first world, where its points crowd.
    world_panel(axes[1][-1], worlds[0], summary, [p for p in e_pts if p.energy_scale > 0], [], {}, choice, shipped,
                label_e0=False)
    axes[1][-1].set_title(f"{worlds[0]}: E's front alone (δ > 0)", fontsize=10)
    pick = choice.get("pick")
    fig.suptitle("Energy-time sweep: picked δ = " + (f"{choice['energy_scale']:g}" if pick else "none") +
                 f" (shipped before: δ = {shipped:g}); the rule: every run clean, time no longer than {REFERENCE}'s in "
                 f"every world, least energy vs {REFERENCE} (mean over the worlds), ties within "
                 f"{choice.get('tie_pct', TIE_PCT):g} % to the smallest δ", fontsize=9)
    ax = axes[0][-1]
    cands = choice.get("candidates", {})
    names = [p.name for p in e_pts if p.name in cands and not math.isnan(cands[p.name]["score"])]
    ds = [cands[n]["energy_scale"] for n in names]
    ax.errorbar(ds, [100 * (cands[n]["score"] - 1) for n in names], yerr=[100 * cands[n]["score_se"] for n in names],
                marker="o", color="tab:blue", capsize=2, label="energy vs E0 shipped (mean over worlds)")
    ax.plot(ds, [100 * (cands[n]["time_ratio"] - 1) for n in names], marker="s", color="tab:orange",
            label="time vs E0 shipped (mean over worlds)")
    for n, d in zip(names, ds):
        if not cands[n]["eligible"]:
            ax.scatter([d], [100 * (cands[n]["score"] - 1)], marker="x", s=80, color="black", zorder=4)
    if choice.get("pick"):
        d = choice["energy_scale"]
        ax.axvline(d, color="black", lw=1, ls="--", label=f"picked δ = {d:g}")
    ax.axvline(shipped, color="tab:green", lw=1, ls=":", label=f"shipped before δ = {shipped:g}")
    ax.axhline(0, color="gray", lw=0.8)
    ax.set_xscale("symlog", linthresh=1.0)
    ax.set_xlabel("energy_scale δ")
    ax.set_ylabel("% vs E0 with the shipped weights")
    ax.set_title("the rule: least energy, time no worse than E0 (x: not eligible)", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    fig.savefig(out, dpi=110)
    plt.close(fig)


# ----- the report

def fmt_ms(m: float, sd: float, digits: int, n: int) -> str:
    if math.isnan(m):
        return "–"
    return f"{m:.{digits}f}" + (f" ± {sd:.{digits}f}" if n > 1 else "")


def markdown(meta: Mapping, summary: Mapping, points: Sequence[Point], worlds: Mapping[str, int], floors: Mapping,
             choice: Mapping, shipped: float, movebase: Mapping | None) -> str:
    cands = choice["candidates"]
    ref = summary[REFERENCE]
    world_list = list(worlds)
    lines = ["# Energy-time sweep: energy_scale (E) and the general DWA's weights (E0)", "",
             f"`scripts/sweep.py` ({meta['command']}): the headless `mission_bench` (simulator, planner core, load "
             f"estimator as in every mission report), one run per point, world and noise seed, every point with the same "
             f"seeds: " + ", ".join(f"{w} {n} seed(s) ({meta['seed']}–{meta['seed'] + n - 1})" for w, n in worlds.items()) +
             f". {meta['runs']} runs, {meta.get('run_wall_sum_s', math.nan) / 60:.0f} min of wall time between them, "
             f"{meta['jobs']} at a time"
             + (f" ({meta['kept_from_earlier']} of them from an interrupted invocation, resumed)" if meta.get("kept_from_earlier")
                else f", {meta['wall_s'] / 60:.1f} min wall") + f", on {meta['machine']}.",
             "",
             "E = the energy-aware DWA with the estimated load at energy_scale δ; E0 = the general DWA (δ = 0) with the "
             "shipped weights (`E0 shipped`) or one weight moved (`mission_bench --param`): " +
             "; ".join(f"`E0 {k}` " + (", ".join(f"{a} {b:g}" for a, b in sorted(v.items())) if v else "config/planner.yaml")
                       for k, v in E0_SETTINGS.items() if f"E0 {k}" in summary) + ". " +
             (f"E0's settings other than the shipped one ran on " + ", ".join(f"{w} ({n} seed(s))" for w, n in
               meta.get("e0_worlds", {}).items()) + " only, to save machine time; they do not enter the rule."
              if meta.get("e0_worlds") is not None and meta.get("e0_worlds") != dict(worlds) else ""), "",
             "## The rule", "",
             f"1. **Eligible**: every run of δ in every world is clean (all sections reached, no collision), and in every "
             f"world its mean mission time is no longer than that of `{REFERENCE}`.",
             f"2. **Score**: δ's mission energy relative to `{REFERENCE}`'s, per world paired by seed and averaged over the "
             "seeds, then averaged over the worlds (each world counts the same).",
             f"3. **Pick**: the least score; eligible δ within {choice['tie_pct']:g} % of it (about two standard errors of "
             "the score's seed-to-seed noise here, column ± below) are a tie, and the tie goes to the smallest δ (the "
             "one that departs least from the path-following DWA).", ""]
    pick = choice["pick"]
    if pick:
        c = cands[pick]
        lines += [f"**Picked: energy_scale δ = {choice['energy_scale']:g}** ({100 * (1 - c['score']):.1f} % less energy "
                  f"than `{REFERENCE}`, {100 * (1 - c['time_ratio']):.1f} % less time, mean over the worlds). "
                  + (f"The least score is `{choice['best']}`; tied within {choice['tie_pct']:g} %: "
                     + ", ".join(f"`{n}`" for n in choice["tied"]) + ". " if len(choice["tied"]) > 1 else "")
                  + (f"It is the value shipped when the sweep ran (δ = {shipped:g})." if math.isclose(choice["energy_scale"], shipped)
                     else f"**It differs from the value shipped when the sweep ran (δ = {shipped:g})**: every report "
                          "that ran E with the shipped default needs regenerating."), ""]
    else:
        lines += [f"**No δ is eligible**: none drove every run clean without being slower than `{REFERENCE}`; the "
                  f"shipped δ = {shipped:g} is not confirmed by this sweep.", ""]
    # The E front.
    head = "| point | " + " | ".join(f"{w} clean | {w} time s | {w} energy J | {w} energy vs ref" for w in world_list)
    lines += ["## E: energy_scale δ", "",
              f"Mean ± sd over the clean runs; \"vs ref\": paired by seed with `{REFERENCE}`, mean ± standard error. "
              "Score and time: means over the worlds of the relative energy and time.", "",
              head + " | score (energy vs ref) | time vs ref | eligible |",
              "|---|" + "---|---|---|---|" * len(world_list) + "---|---|---|"]

    def world_cells(name: str) -> str:
        cells = []
        for w in world_list:
            s = summary.get(name, {}).get(w)
            if not s:
                cells += ["–"] * 4
                continue
            n = s["clean"]
            e, e_se = relative(summary[name], ref, w, 0) if n and ref[w]["clean"] else (math.nan, math.nan)
            cells += [f"{n}/{s['runs']}", fmt_ms(s["time_s"], s["time_sd"], 1, n), fmt_ms(s["energy_j"], s["energy_sd"], 0, n),
                      f"{100 * (e - 1):+.2f} ± {100 * e_se:.2f} %" if not math.isnan(e) else "–"]
        return " | ".join(cells)

    for p in points:
        if p.family != "E":
            continue
        c = cands.get(p.name)
        mark = " **(picked)**" if p.name == pick else ""
        mark += " (shipped before)" if math.isclose(p.energy_scale, shipped) else ""
        elig = "yes" if c and c["eligible"] else f"no: {c['why']}" if c else "–"
        score = f"{100 * (c['score'] - 1):+.2f} ± {100 * c['score_se']:.2f} %" if c and not math.isnan(c["score"]) else "–"
        tr = f"{100 * (c['time_ratio'] - 1):+.2f} %" if c and not math.isnan(c["time_ratio"]) else "–"
        lines.append(f"| {p.name}{mark} | {world_cells(p.name)} | {score} | {tr} | {elig} |")
    lines += ["", "## E0: the general DWA's weights", "",
              "The same columns for E0 (δ = 0) with one weight moved at a time: E0's own front, to compare with E's.", "",
              "| point | " + " | ".join(f"{w} clean | {w} time s | {w} energy J | {w} energy vs ref" for w in world_list) + " |",
              "|---|" + "---|---|---|---|" * len(world_list)]
    for p in points:
        if p.family == "E0":
            lines.append(f"| {p.name} | {world_cells(p.name)} |")
    # Determinism check.
    if meta.get("zero_aliased") and "E δ=0" in summary:
        lines += ["", f"`E δ=0` is `{REFERENCE}`'s runs: with the energy term at weight 0 E is the general DWA (the "
                  "load estimate feeds only that term), so it was not run twice; `test_sweep` runs both on the corridor "
                  "and checks they are the same run for run (`--run-zero` runs it here too)."]
    elif "E δ=0" in summary:
        same = all(summary["E δ=0"].get(w, {}).get("seeds") == ref.get(w, {}).get("seeds") for w in world_list)
        lines += ["", f"`E δ=0` against `{REFERENCE}`: " + ("the same energy, time and distance in every run (the "
                  "energy term at weight 0 changes nothing, and the runs are deterministic)." if same else
                  "**not the same runs** (the energy term at weight 0 should change nothing): see sweep.json.")]
    # Against the floor.
    lines += ["", "## Against the energy floor", "",
              "The floor (`energy_floor`, report/floor_<world>_free.md and floor_<world>.md): the least energy the route "
              "allows the SGV with its true load within the planner's limits, of the free route (only the via points, as "
              "move_base's global planner sees it) and of the waypoint route (every waypoint within 1.5 m, as "
              "mission_bench's plan); also the least time. Share = (E0 − E) / (E0 − floor of the waypoint route): how "
              f"much of the energy `{REFERENCE}` could have avoided a point avoids.", "",
              "| world | floor free J (s) | floor waypoints J (s) | least time s (J) | " + REFERENCE + " J (s) | " +
              (f"picked {pick} J (s) | share | " if pick else "") + f"E δ={shipped:g} J (s) | share | best E0 setting J (s) | share |",
              "|---|---|---|---|---|" + ("---|---|" if pick else "") + "---|---|---|---|"]
    import floor as fl

    for w in world_list:
        f = floors.get(w, {})
        ff, fw = f.get("free"), f.get("waypoints")
        base = ref[w]["energy_j"]
        floor_e = fw["energy_j"] if fw else (ff["energy_j"] if ff else math.nan)

        def cell(name: str) -> str:
            s = summary.get(name, {}).get(w)
            if not s or not s["clean"]:
                return "– | –"
            return f"{s['energy_j']:.0f} ({s['time_s']:.1f}) | {fl.pct(fl.avoided_share(base, s['energy_j'], floor_e))}"

        e0_best = min((p.name for p in points if p.family == "E0" and summary.get(p.name, {}).get(w, {}).get("clean")),
                      key=lambda n: summary[n][w]["energy_j"], default=None)
        lt = fw or ff
        row = (f"| {w} | " + (f"{ff['energy_j']:.0f} ({ff['time_s']:.1f})" if ff else "–") + " | " +
               (f"{fw['energy_j']:.0f} ({fw['time_s']:.1f})" if fw else "–") + " | " +
               (f"{lt['least_time_s']:.1f} ({lt['least_time_energy_j']:.0f})" if lt else "–") +
               f" | {base:.0f} ({ref[w]['time_s']:.1f}) | " + (cell(pick) + " | " if pick else "") +
               cell(f"E δ={shipped:g}") + " | " + (f"{e0_best}: " + cell(e0_best) if e0_best else "– | –") + " |")
        lines.append(row)
    lines += ["", "## Reading", ""] + reading(summary, points, world_list, choice, shipped, movebase)
    lines += ["", "![energy-time plane](sweep_energy_time.png)", "",
              "Left panels: each point's mean mission time and energy (± sd over seeds, clean runs), E's front by δ in "
              "blue (\"!\": some run not clean), E0's settings in red (filled: the shipped weights), the pick ringed in "
              "black and the value shipped before in green; stars: the floor of the free (black) and of the waypoint "
              "route (grey), diamonds: the least time. Right: the rule, energy and time against δ relative to "
              f"`{REFERENCE}`.", ""]
    if movebase:
        lines += movebase_lines(movebase)
    return "\n".join(lines)


def reading(summary: Mapping, points: Sequence[Point], worlds: Sequence[str], choice: Mapping, shipped: float,
            movebase: Mapping | None) -> list[str]:
    """What the numbers say, computed from them: where E's energy is least per world, E against E0's best
    setting, the pick against the value shipped before, and in move_base."""
    out = []
    pick = choice.get("pick")
    e_pts = [p for p in points if p.family == "E" and p.energy_scale > 0]
    for w in worlds:
        have = [p for p in e_pts if summary.get(p.name, {}).get(w, {}).get("clean")]
        if not have:
            continue
        least = min(have, key=lambda p: summary[p.name][w]["energy_j"])
        fastest = min(have, key=lambda p: summary[p.name][w]["time_s"])
        line = (f"- {w}: E's energy is least at δ = {least.energy_scale:g} ({summary[least.name][w]['energy_j']:.0f} J) and "
                f"its time at δ = {fastest.energy_scale:g} ({summary[fastest.name][w]['time_s']:.1f} s); every δ > 0 "
                f"runs from {min(summary[p.name][w]['energy_j'] for p in have):.0f} to "
                f"{max(summary[p.name][w]['energy_j'] for p in have):.0f} J against {summary[REFERENCE][w]['energy_j']:.0f} J "
                f"for {REFERENCE}.")
        e0 = [p for p in points if p.family == "E0" and p.name != REFERENCE and summary.get(p.name, {}).get(w, {}).get("clean")]
        if e0 and pick and summary.get(pick, {}).get(w, {}).get("clean"):
            best = min(e0, key=lambda p: summary[p.name][w]["energy_j"])
            b, q, r = summary[best.name][w], summary[pick][w], summary[REFERENCE][w]
            line += (f" E0's best setting, `{best.name}`, saves {100 * (1 - b['energy_j'] / r['energy_j']):.1f} % of "
                     f"{REFERENCE}'s energy ({b['time_s']:.1f} s): re-weighting the general DWA alone gets "
                     f"{100 * (r['energy_j'] - b['energy_j']) / (r['energy_j'] - q['energy_j']):.0f} % of what the pick saves; "
                     f"the pick uses {100 * (1 - q['energy_j'] / b['energy_j']):.1f} % less than it.")
        out.append(line)
    if pick:
        c = choice["candidates"][pick]
        sh = choice["candidates"].get(f"E δ={shipped:g}")
        if sh and not math.isclose(c["energy_scale"], shipped) and not math.isnan(sh["score"]):
            out.append(f"- The pick against δ = {shipped:g}: {100 * (sh['score'] - c['score']):+.2f} percentage points of "
                       f"E0's energy and {100 * (sh['time_ratio'] - c['time_ratio']):+.2f} of its time in the pick's favour "
                       f"(± {100 * math.hypot(c['score_se'], sh['score_se']):.2f} from the seeds): a small difference, "
                       "inside the tie band, and the pick is the least score outright." if choice["best"] == pick else
                       f"- The pick against δ = {shipped:g}: see the table; the tie rule chose the smaller δ.")
    if movebase:
        per = movebase["summary"].get("warehouse", {})
        e0 = per.get("E0")
        rows = {v: s for v, s in per.items() if isinstance(s, dict) and v != "E0" and s.get("energy_j")}
        if e0 and e0.get("energy_j") and rows:
            slower = [v for v, s in rows.items() if s["time_s"] > e0["time_s"]]
            least = min(rows, key=lambda v: rows[v]["energy_j"])
            out.append(f"- In the real move_base (warehouse): the least energy is `{least}` "
                       f"({100 * (1 - rows[least]['energy_j'] / e0['energy_j']):.1f} % below E0); "
                       + (f"every E variant is slower than E0 there ({', '.join(f'`{v}`' for v in slower)}), so the "
                          "rule's time condition would admit none of them in move_base (headless, much of E's saving is "
                          "distance, the corners of the waypoint route E cuts; navfn's plan gives E0 a route about as "
                          "short: the distances in report/sweep_movebase/movebase.md)."
                          if len(slower) == len(rows) else
                          f"slower than E0: {', '.join(f'`{v}`' for v in slower) or 'none'}."))
    return out


def movebase_lines(mb: Mapping) -> list[str]:
    """The confirmation through real move_base: movebase_bench's summary (report/sweep_movebase/movebase.json)."""
    lines = ["## In the real move_base", "",
             f"`scripts/movebase_bench.py` ({mb.get('command', '')}): the same planners as the EnergyDWAPlannerROS plugin "
             f"inside move_base built from the upstream navigation snapshot, on the simulator with command sync; "
             f"{mb['repeat']} seed(s), {mb['wall_s'] / 60:.1f} min wall, {mb.get('jobs', '?')} at a time. Its own report: "
             "`report/sweep_movebase/movebase.md`. Mean over clean runs, paired savings vs E0 by seed:", "",
             "| world | variant | energy_scale | clean runs | time s | energy J | energy vs E0 | time vs E0 |", "|---|---|---|---|---|---|---|---|"]
    for w, per in mb["summary"].items():
        runs = [r for r in mb["runs"] if r["world"] == w]
        for v, s in per.items():
            if not isinstance(s, dict):
                continue
            rs = [r for r in runs if r["variant"] == v]
            delta = next((r.get("energy_scale") for r in rs if r.get("energy_scale") is not None), None)
            e_sav, t_sav = paired_vs(runs, "E0", v)
            lines.append(f"| {w} | {v} | {delta if delta is not None else '–'} | {s['clean']}/{s['runs']} | "
                         + (f"{s['time_s']:.1f}" if s["time_s"] is not None else "–") + " | "
                         + (f"{s['energy_j']:.0f}" if s["energy_j"] is not None else "–") + " | "
                         + (f"{e_sav:+.1f} %" if not math.isnan(e_sav) else "–") + " | "
                         + (f"{t_sav:+.1f} %" if not math.isnan(t_sav) else "–") + " |")
    lines.append("")
    lines.append("(+ = more than E0; over the seeds both runs drove every section clean.)")
    lines.append("")
    return lines


def paired_vs(runs: Sequence[Mapping], base: str, other: str) -> tuple[float, float]:
    """Mean over seeds, both runs clean, of (other − base) / base for energy and time, %."""
    def ok(r: Mapping) -> bool:
        return not r["failure"] and bool(r["sections"]) and all(s["success"] and s["collisions"] == 0 for s in r["sections"])
    by = {(r["variant"], r["seed"]): r for r in runs if ok(r)}
    e, t = [], []
    for (v, seed), rb in by.items():
        if v == base and (other, seed) in by and other != base:
            ro = by[(other, seed)]
            e.append(100 * (total(ro, "energy_j") / total(rb, "energy_j") - 1))
            t.append(100 * (total(ro, "time_s") / total(rb, "time_s") - 1))
    return (statistics.fmean(e) if e else math.nan), (statistics.fmean(t) if t else math.nan)


def confirm_movebase(args: argparse.Namespace, shipped: float, picked: float | None) -> dict | None:
    """E0, E at the shipped δ and E at the picked δ through real move_base (movebase_bench) on --movebase-worlds."""
    deltas = [shipped] + ([picked] if picked is not None and not math.isclose(picked, shipped) else [])
    out_dir = args.out_dir / "sweep_movebase"
    cmd = [sys.executable, str(ROOT / "scripts" / "movebase_bench.py"), "--worlds", args.movebase_worlds,
           "--repeat", str(args.movebase_repeat), "--port", str(args.port), "-j", str(min(args.jobs, 2)),
           "--out-dir", str(out_dir)]
    names = ["E0"]
    for d in deltas:
        name = f"E-d{d:g}"
        names.append(name)
        cmd += ["--variant", f"{name}=energy:{{EnergyDWAPlannerROS: {{energy_scale: {d!r}}}}}"]
    cmd += ["--variants", ",".join(names)]
    print("sweep: confirming in the real move_base: " + " ".join(cmd[1:]), flush=True)
    done = subprocess.run(cmd)
    path = out_dir / "movebase.json"
    if done.returncode != 0 or not path.exists():
        print(f"sweep: movebase_bench did not complete (exit {done.returncode}); the report goes without it", file=sys.stderr)
        return None
    mb = json.loads(path.read_text())
    mb["command"] = "`" + " ".join(["scripts/movebase_bench.py"] + [
        f"'{c}'" if " " in c else c for c in cmd[2:]]).replace(str(ROOT) + "/", "") + "`"
    return mb


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--worlds", default=DEFAULT_WORLDS, help=f"WORLD:SEEDS comma list (default {DEFAULT_WORLDS})")
    ap.add_argument("--energy-scales", default=DEFAULT_SCALES, help=f"E's energy_scale values (default {DEFAULT_SCALES})")
    ap.add_argument("--e0", default=DEFAULT_E0,
                    help="E0's settings, of " + ", ".join(f"{k} ({v or 'config/planner.yaml'})" for k, v in E0_SETTINGS.items()) +
                         " "
                         f"(default {DEFAULT_E0}; 'shipped' is always run, it is the rule's reference)")
    ap.add_argument("--e0-worlds", default="",
                    help="WORLD:SEEDS of E0's settings other than the shipped one (default: the first of --worlds, "
                         "with its seeds; each must be among --worlds with no more seeds)")
    ap.add_argument("--run-zero", action="store_true",
                    help="run E at δ = 0 too (by default its runs are E0 shipped's: the energy term at weight 0 is the "
                         "same planner; test_sweep checks that run for run)")
    ap.add_argument("--seed", type=int, default=1, help="first noise seed (default 1)")
    ap.add_argument("--tie-pct", type=float, default=TIE_PCT, help=f"tie band of the rule, %% (default {TIE_PCT})")
    ap.add_argument("-j", "--jobs", type=int, default=1, help="mission_bench processes at once (default 1)")
    ap.add_argument("--out-dir", type=pathlib.Path, default=ROOT / "report", help="where sweep.{json,md,png} go (default report/)")
    ap.add_argument("--floor-dir", type=pathlib.Path, default=ROOT / "report",
                    help="where floor_<world>_free.json and floor_<world>.json are (default report/)")
    ap.add_argument("--work-dir", type=pathlib.Path, default=ROOT / ".build" / "sweep",
                    help="where each run's mission_bench output goes (default .build/sweep)")
    ap.add_argument("--resume", action="store_true",
                    help="keep the runs already in WORK_DIR/records.jsonl (an interrupted sweep) and run only the rest")
    ap.add_argument("--from-json", type=pathlib.Path, default=None, help="write the report again from an earlier sweep.json")
    ap.add_argument("--confirm-movebase", action="store_true",
                    help="then drive E0, E at the shipped and at the picked δ through real move_base (movebase_bench)")
    ap.add_argument("--movebase-json", type=pathlib.Path, default=None,
                    help="put an earlier confirmation (report/sweep_movebase/movebase.json) in the report")
    ap.add_argument("--movebase-worlds", default="warehouse", help="worlds of the move_base check (default warehouse)")
    ap.add_argument("--movebase-repeat", type=int, default=2, help="seeds of the move_base check (default 2)")
    ap.add_argument("--port", type=int, default=11800, help="first ROS master port of the move_base check (default 11800)")
    args = ap.parse_args()
    if args.jobs < 1:
        ap.error(f"-j/--jobs = {args.jobs}: expected at least 1")
    if not (args.tie_pct >= 0 and math.isfinite(args.tie_pct)):
        ap.error(f"--tie-pct = {args.tie_pct}: expected a finite value >= 0")
    try:
        worlds = parse_worlds(args.worlds)
        scales = parse_scales(args.energy_scales)
        settings = [s.strip() for s in args.e0.split(",") if s.strip()]
        if "shipped" not in settings:
            settings.insert(0, "shipped")
        points = [e_point(d) for d in scales] + [e0_point(s) for s in settings]
        first = next(iter(worlds))
        e0_worlds = parse_worlds(args.e0_worlds) if args.e0_worlds else {first: worlds[first]}
        for w, n in e0_worlds.items():
            if worlds.get(w, 0) < n:
                raise ValueError(f"--e0-worlds: {w}:{n} is not within --worlds {args.worlds}")
    except ValueError as err:
        ap.error(str(err))
    shipped = shipped_energy_scale()
    args.out_dir.mkdir(parents=True, exist_ok=True)
    t0 = time.monotonic()
    if args.from_json:
        old = json.loads(args.from_json.read_text())
        shipped = old.get("shipped_energy_scale", shipped)  # what config/planner.yaml had when the sweep ran
        records = old["records"]
        meta = old["meta"]
        worlds = {w: int(n) for w, n in old["worlds"].items()}
        points = [Point(p["family"], p["name"], p["energy_scale"], tuple(sorted(p["params"].items()))) for p in old["points"]]
    else:
        if not MISSION_BENCH.exists():
            print(f"sweep: {MISSION_BENCH} is not built (make build)", file=sys.stderr)
            return 1
        tmp = args.work_dir
        def runs_in(p: Point, w: str) -> int:
            if p.family == "E0" and p.name != REFERENCE:
                return e0_worlds.get(w, 0)
            if p.family == "E" and p.energy_scale == 0 and not args.run_zero:
                return 0  # E δ=0 takes E0 shipped's runs (aliased below)
            return worlds[w]
        jobs = [Job(p, w, s, tmp / w / re.sub(r"[^A-Za-z0-9.=_-]+", "_", p.name) / f"seed{s}")
                for w, n in worlds.items() for s in range(args.seed, args.seed + n) for p in points
                if s < args.seed + runs_in(p, w)]
        # Every finished run is appended to records.jsonl at once, so an interrupted sweep resumes (--resume).
        tmp.mkdir(parents=True, exist_ok=True)
        journal = tmp / "records.jsonl"
        records = []
        if args.resume and journal.exists():
            wanted = {(j.point.name, j.world, j.seed) for j in jobs}
            for line in journal.read_text().splitlines():
                r = json.loads(line)
                if (r["point"], r["world"], r["seed"]) in wanted:
                    records.append(r)
                    wanted.discard((r["point"], r["world"], r["seed"]))
        elif journal.exists():
            journal.unlink()
        done_keys = {(r["point"], r["world"], r["seed"]) for r in records}
        # The rule needs only E and the reference: those first, E0's other settings after them.
        todo = sorted((j for j in jobs if (j.point.name, j.world, j.seed) not in done_keys),
                      key=lambda j: j.point.family == "E0" and j.point.name != REFERENCE)
        print(f"sweep: {len(jobs)} mission_bench runs ({len(points)} points x "
              + ", ".join(f"{w} {n} seed(s)" for w, n in worlds.items()) + f"), {args.jobs} at a time"
              + (f"; {len(records)} kept from {journal}" if records else ""), flush=True)
        with ThreadPoolExecutor(max_workers=args.jobs) as pool:
            futures = {pool.submit(run_job, j): j for j in todo}
            for i, fut in enumerate(as_completed(futures), 1):
                rec = fut.result()
                records.append(rec)
                with open(journal, "a") as f:
                    f.write(json.dumps(rec) + "\n")
                el = time.monotonic() - t0
                eta = el / i * (len(todo) - i)
                state = "clean" if clean(rec) else "NOT CLEAN: " + (rec["failure"] or "; ".join(
                    f"{s['section']}: {s['reason'] or 'collision'}" for s in rec["sections"]
                    if not s["success"] or s["collisions"]))
                print(f"[{i}/{len(todo)}] {rec['world']} {rec['point']} seed {rec['seed']}: "
                      f"{total(rec, 'time_s'):.1f} s, {total(rec, 'energy_j'):.0f} J, {rec['wall_s']:.0f} s wall, {state}"
                      f" — {el / 60:.1f} min gone, about {eta / 60:.1f} min to go", flush=True)
        order = {(p.name, w, s): k for k, (p, w, s) in enumerate((j.point, j.world, j.seed) for j in jobs)}
        records.sort(key=lambda r: order[(r["point"], r["world"], r["seed"])])
        meta = {"command": "`scripts/sweep.py " + " ".join(a if " " not in a else f"'{a}'" for a in sys.argv[1:]) + "`",
                "machine": movebase_bench.machine(), "wall_s": time.monotonic() - t0, "jobs": args.jobs, "runs": len(records),
                "seed": args.seed, "run_wall_sum_s": sum(r["wall_s"] for r in records),
                "kept_from_earlier": len(done_keys), "e0_worlds": e0_worlds, "zero_aliased": not args.run_zero}
    summary = summarise(records)
    if meta.get("zero_aliased") and "E δ=0" in {p.name for p in points} and REFERENCE in summary:
        summary["E δ=0"] = json.loads(json.dumps(summary[REFERENCE]))  # the same planner: E0 shipped's runs
    deltas = {p.name: p.energy_scale for p in points if p.family == "E"}
    choice = select(summary, deltas, list(worlds), REFERENCE, args.tie_pct)
    floors = {w: floors_of(w, args.floor_dir) for w in worlds}
    movebase = None
    if args.movebase_json:
        movebase = json.loads(args.movebase_json.read_text())
    elif args.from_json and old.get("movebase"):
        movebase = old["movebase"]
    if args.confirm_movebase:
        movebase = confirm_movebase(args, shipped, choice["energy_scale"]) or movebase
    fig = args.out_dir / "sweep_energy_time.png"
    plot(fig, summary, points, list(worlds), floors, choice, shipped)
    md = markdown(meta, summary, points, worlds, floors, choice, shipped, movebase)
    (args.out_dir / "sweep.md").write_text(md + "\n")
    (args.out_dir / "sweep.json").write_text(json.dumps(
        {"tool": "sweep", "meta": meta, "worlds": worlds, "reference": REFERENCE, "rule": {
            "eligible": f"every run clean and, in every world, mean time <= {REFERENCE}'s",
            "score": f"energy / {REFERENCE}'s, paired by seed, mean over seeds, then over worlds",
            "pick": "least score; within tie_pct of it, the smallest energy_scale", "tie_pct": args.tie_pct},
         "shipped_energy_scale": shipped, "choice": choice,
         "points": [{"family": p.family, "name": p.name, "energy_scale": p.energy_scale, "params": dict(p.params)}
                    for p in points],
         "summary": summary, "floors": floors, "movebase": movebase, "records": records}, indent=1))
    print(md)
    print(f"sweep: wrote {args.out_dir / 'sweep.md'}, sweep.json and {fig.name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
