#!/usr/bin/python3
"""movebase_bench: the planners users compare, inside the real move_base, on this package's simulator.

Drives worlds (default: the warehouse, sections a-f, and the lab, attempts 1-6) through real
move_base (launch/move_base_sim.launch: sim_node with command sync, estimator_node, move_base,
mission_node) for each variant and noise seed, one roslaunch per run with its own ROS master:

  dwa          dwa_local_planner/DWAPlannerROS with this package's limits, sampling (20 x 40) and
               weights under its names (config/move_base_dwa.yaml)
  dwa-default  the same at dwa_local_planner's own default sampling (vx_samples 3, vth_samples 20,
               sim_granularity 0.025), which keeps its control rate on a small computer
  E0           EnergyDWAPlannerROS with energy_scale 0: the general DWA
  E            EnergyDWAPlannerROS with its shipped defaults (config/move_base_energy_dwa.yaml)
  E-mlp        E with energy_predictor mlp (model 2)

Per section and variant it reports reached, time, distance, energy, collisions; per run
move_base's full control-cycle time (wall clock, median and p99) and its "Control loop missed its
desired rate" warnings; totals with savings paired by seed against dwa_local_planner (the better
of its two configurations) and against E0. It writes report/movebase.{json,md}, the per-world
runs in mission_bench's format (report/movebase_<world>.json, renderable with
scripts/mission_report.py) and a figure of the paths (report/movebase_paths.png). A run that
fails (move_base aborts, a node dies, a timeout) is reported with its reason and the rest goes on.

Needs the plugin built against ROS navigation (make build does it where navigation or the
upstream snapshot is available); otherwise it says so and exits 0.

  scripts/movebase_bench.py                               # warehouse + lab, 2 seeds, all variants
  scripts/movebase_bench.py --worlds obstacle --variants dwa,E --repeat 1
"""
from __future__ import annotations

import argparse
import json
import math
import os
import pathlib
import re
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor

ROOT = pathlib.Path(__file__).resolve().parent.parent
WS = ROOT / ".build" / "ws"
PKG = "energy_dwa_local_planner"

VARIANTS: dict[str, dict] = {
    "dwa": {"planner": "dwa", "overrides": {}},
    "dwa-default": {"planner": "dwa",
                    "overrides": {"DWAPlannerROS": {"vx_samples": 3, "vth_samples": 20, "sim_granularity": 0.025}}},
    # Tuned for the lab's U-turns (with sim_time 1.7 it aborts most lab loops "Robot is oscillating").
    "dwa-sim-time-3": {"planner": "dwa", "overrides": {"DWAPlannerROS": {"vx_samples": 3, "vth_samples": 20,
                                                                          "sim_granularity": 0.025, "sim_time": 3.0}}},
    "E0": {"planner": "energy", "overrides": {"EnergyDWAPlannerROS": {"energy_scale": 0.0}}},
    "E": {"planner": "energy", "overrides": {}},
    "E-mlp": {"planner": "energy", "overrides": {"EnergyDWAPlannerROS": {"energy_predictor": "mlp"}}},
}


def dwa_variants(recs: list[dict]) -> set[str]:
    """The variants that ran dwa_local_planner: the two built in and any --variant NAME=dwa:..."""
    return {r["variant"] for r in recs if r["planner"] == "dwa"}

CYCLE_RE = re.compile(r"Full control cycle time: ([0-9.eE+-]+)")
MISSED_RE = re.compile(r"Control loop missed its desired rate")
# The plugin's own profile of computeVelocityCommands (its last line is cumulative over the run).
STAGES_RE = re.compile(r"EnergyDWAPlannerROS: cycle stages over (\d+) cycles \(median/p99 ms\): (.*)$")
STAGE_RE = re.compile(r"([^,]+?) ([0-9.]+)/([0-9.]+)(?:,|$)")
# rosconsole's colour codes around a message (in the node's stdout log too).
ANSI_RE = re.compile(r"\x1b\[[0-9;]*m")


def parse_stages(line: str) -> dict | None:
    """The plugin's profile line: {"cycles": N, "stages": [{"stage", "median_ms", "p99_ms"}, ...]}.
    The colour code closing the line is dropped first (else the last stage would not match)."""
    m = STAGES_RE.search(ANSI_RE.sub("", line).rstrip())
    if not m:
        return None
    stages = [{"stage": g.group(1).strip(), "median_ms": float(g.group(2)), "p99_ms": float(g.group(3))}
              for g in STAGE_RE.finditer(m.group(2))]
    return {"cycles": int(m.group(1)), "stages": stages}
DIED_RE = re.compile(r"\[([\w/]+)-\d+\] process has died \[pid \d+, exit code (-?\d+)")


def ros_env(port: int, log_dir: pathlib.Path) -> dict[str, str]:
    """The environment of one run: the workspace's setup (it chains navigation's), its own master."""
    setup = WS / "devel" / "setup.bash"
    out = subprocess.run(["/bin/bash", "-c", f"source '{setup}' && env -0"], check=True, capture_output=True,
                         env={"PATH": "/usr/bin:/bin:/usr/sbin:/sbin", "HOME": os.environ.get("HOME", "/root")})
    env = dict(kv.split("=", 1) for kv in out.stdout.decode().split("\0") if "=" in kv)
    env.update(ROS_MASTER_URI=f"http://localhost:{port}", ROS_HOSTNAME="localhost", ROS_LOG_DIR=str(log_dir),
               ROS_HOME=str(log_dir.parent), PYTHONUNBUFFERED="1")
    env["PATH"] = "/usr/bin:/bin:/usr/sbin:/sbin:" + env.get("PATH", "")
    return env


def plugin_available(env: dict[str, str]) -> str:
    """'' when move_base, dwa_local_planner and the plugin are there, else why not."""
    if not (WS / "devel" / "lib" / "libenergy_dwa_planner_ros.so").exists():
        return "the plugin libenergy_dwa_planner_ros.so is not built (no ROS navigation found by make build)"
    for pkg in ("move_base", "dwa_local_planner"):
        if subprocess.run(["rospack", "find", pkg], env=env, capture_output=True).returncode != 0:
            return f"rospack cannot find {pkg}"
    return ""


def route_length(world: str) -> tuple[float, int]:
    """Total waypoint-polyline length (m) and section count of a world, for timeouts."""
    import yaml  # Debian's python3-yaml

    sc = yaml.safe_load(open(ROOT / "worlds" / world / "scenario.yaml"))
    x, y = sc["start"]["x_m"], sc["start"]["y_m"]
    total = 0.0
    for s in sc["sections"]:
        for px, py in s["waypoints"]:
            total += math.hypot(px - x, py - y)
            x, y = px, py
    return total, len(sc["sections"])


def write_overrides(path: pathlib.Path, overrides: dict) -> None:
    import yaml

    path.write_text(yaml.safe_dump(overrides, default_flow_style=False) if overrides else "{}\n")


def cycle_stats(values: list[float], period_s: float) -> dict:
    if not values:
        return {"n": 0}
    v = sorted(values)
    p99 = v[min(len(v) - 1, int(math.ceil(0.99 * len(v))) - 1)]
    return {"n": len(v), "median_ms": 1e3 * statistics.median(v), "p99_ms": 1e3 * p99, "max_ms": 1e3 * v[-1],
            "over_period_share": sum(1 for x in v if x > period_s) / len(v)}



def stop_group(proc: subprocess.Popen, grace_s: float) -> None:
    """Ends the process group `proc` leads (roslaunch and its nodes): SIGINT, then after grace_s
    SIGKILL; returns once it is gone. A group that already ended is left alone."""
    if proc.poll() is not None:
        return
    os.killpg(proc.pid, signal.SIGINT)
    try:
        proc.wait(timeout=grace_s)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()

def run_one(job: dict) -> dict:
    """One roslaunch of the rig for (world, variant, seed); returns its run record."""
    world, variant, seed, port, out_dir = job["world"], job["variant"], job["seed"], job["port"], job["tmp"]
    spec = VARIANTS[variant]
    rundir = out_dir / f"{world}_{variant}_{seed}"
    shutil.rmtree(rundir, ignore_errors=True)
    (rundir / "log").mkdir(parents=True)
    overrides = rundir / "overrides.yaml"
    write_overrides(overrides, spec["overrides"])
    logcfg = rundir / "rosconsole.config"
    # move_base's "Full control cycle time" is a DEBUG message of its logger ros.move_base.
    logcfg.write_text("log4j.logger.ros=INFO\nlog4j.logger.ros.move_base.move_base=DEBUG\n")
    stem = rundir / "mission"
    env = ros_env(port, rundir / "log")
    cmd = ["roslaunch", "-p", str(port), PKG, "move_base_sim.launch", f"world:={world}", f"planner:={spec['planner']}",
           "mission:=true", f"variant:={variant}", f"report_stem:={stem}", f"seed:={seed}", f"noise:={job['noise']}",
           f"realtime_factor:={job['rtf']}", f"planner_overrides:={overrides}", f"move_base_log_level:={logcfg}"]
    length, sections = route_length(world)
    # mission_node times each section out at 4 x length / 0.5 m/s + 20 s of sim time; allow for
    # runs slower than real time (dwa_local_planner at 20 x 40 samples) and for start-up.
    timeout = (4.0 * length / 0.5 + 20.0 * sections) / 0.5 + 120.0
    t0 = time.monotonic()
    record = {"world": world, "variant": variant, "planner": spec["planner"], "seed": seed, "overrides": spec["overrides"]}
    with open(rundir / "launch.log", "w") as log:
        proc = subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        try:
            proc.wait(timeout=timeout)
            failure = "" if proc.returncode == 0 else f"roslaunch exited with {proc.returncode}"
        except subprocess.TimeoutExpired:
            failure = f"timeout after {timeout:.0f} s of wall time"
            stop_group(proc, 20)
    record["wall_s"] = time.monotonic() - t0
    launch_log = (rundir / "launch.log").read_text(errors="replace")
    died = [f"{m.group(1)} died (exit code {m.group(2)})" for m in DIED_RE.finditer(launch_log)
            if m.group(1) != "mission_node"]
    if died:
        failure = "; ".join(died) + (f"; {failure}" if failure else "")
    # move_base's own log: control-cycle times and missed-rate warnings.
    cycles: list[float] = []
    missed = 0
    stages = None
    for f in (rundir / "log").rglob("move_base-*stdout.log"):
        for line in open(f, errors="replace"):
            m = CYCLE_RE.search(line)
            if m:
                cycles.append(float(m.group(1)))
            elif MISSED_RE.search(line):
                missed += 1
            else:
                stages = parse_stages(line) or stages
    record["cycle"] = cycle_stats(cycles, 1.0 / job["controller_frequency"])
    record["missed_rate_warnings"] = missed
    record["plugin_stages"] = stages
    report = pathlib.Path(str(stem) + ".json")
    if report.exists():
        data = json.loads(report.read_text())
        run = data["runs"][0]
        record.update(energy_scale=run.get("energy_scale"), predictor=run.get("predictor"), sections=run["sections"],
                      power_model=data.get("power_model"))
        done = len(run["sections"])
        if done < sections and not failure:
            failure = f"only {done} of {sections} sections reported"
    else:
        record["sections"] = []
        failure = failure or "mission_node wrote no report"
    record["failure"] = failure
    trace = pathlib.Path(str(stem) + "_trace.csv")
    record["trace"] = str(trace) if trace.exists() else ""
    return record


def fmt_ms(values: list[float], digits: int = 0) -> str:
    if not values:
        return "–"
    m = statistics.mean(values)
    if len(values) == 1:
        return f"{m:.{digits}f}"
    return f"{m:.{digits}f} ± {statistics.stdev(values):.{digits}f}"


def totals(rec: dict) -> dict:
    s = rec["sections"]
    return {"time_s": sum(x["time_s"] for x in s), "distance_m": sum(x["distance_m"] for x in s),
            "energy_j": sum(x["energy_j"] for x in s), "collisions": sum(x["collisions"] for x in s),
            "reached": sum(1 for x in s if x["success"]), "sections": len(s)}


def clean(rec: dict, n_sections: int) -> bool:
    """Every section reached, no collision, no failure of the run."""
    t = totals(rec)
    return not rec["failure"] and t["reached"] == n_sections and t["collisions"] == 0


def paired(records: list[dict], base: str, other: str, n_sections: int) -> tuple[list[float], list[float], int, int]:
    """Per seed, over the sections both runs drove clean (reached, no collision): the energy and
    time saving of `other` vs `base` (%, + = less). Also how many sections were paired, of how many."""
    by = {(r["variant"], r["seed"]): r for r in records}
    e, t, matched, total = [], [], 0, 0
    ok = lambda x: x["success"] and x["collisions"] == 0  # noqa: E731
    for (v, seed), rb in by.items():
        if v != base or (other, seed) not in by:
            continue
        ro = by[(other, seed)]
        so = {x["section"]: x for x in ro["sections"]}
        both = [(x, so[x["section"]]) for x in rb["sections"] if x["section"] in so and ok(x) and ok(so[x["section"]])]
        total += n_sections
        matched += len(both)
        if not both:
            continue
        eb, eo = sum(a["energy_j"] for a, _ in both), sum(b["energy_j"] for _, b in both)
        tb, to = sum(a["time_s"] for a, _ in both), sum(b["time_s"] for _, b in both)
        e.append(100.0 * (eb - eo) / eb)
        t.append(100.0 * (tb - to) / tb)
    return e, t, matched, total


def floor_lines(world: str, recs: list[dict], floor: dict, best_dwa: str | None, variants: list[str],
                out_dir: pathlib.Path) -> list[str]:
    """Per section: the free route's energy floor, each variant's mean energy over its clean runs and the
    share of the avoidable energy (best dwa − floor) it avoids; the energy-time plane as a figure."""
    sys.path.insert(0, str(ROOT / "scripts"))
    import floor as fl  # noqa: E402

    dwa_runs = dwa_variants(recs)
    by = fl.sections_by_name(floor)
    names = list(by)
    mean_of = {}
    for v in variants:
        for n in names:
            es = [s["energy_j"] for r in recs if r["variant"] == v for s in r["sections"]
                  if s["section"] == n and s["success"] and s["collisions"] == 0]
            mean_of[(v, n)] = statistics.mean(es) if es else float("nan")
    lines = [f"Against the energy floor of the free route (`energy_floor --world {world} --route free`, "
             f"`report/floor_{world}_free.md`: the least energy the SGV with its true load needs from each section's start "
             "to its goal through the map and the section's obstacles, passing only the via points, within the planner's "
             "limits; a feasible trajectory of the model found on finite grids, about 1-2 % above the model's own minimum). "
             f"Share = (E_{best_dwa} − E) / (E_{best_dwa} − floor): how much of what dwa_local_planner could have saved "
             "a variant saves. Mean energy J over clean runs:", "",
             "| section | floor J (s) | " + " | ".join(variants) + " | " +
             " | ".join(f"share {v}" for v in variants if v not in dwa_runs) + " |",
             "|---|---|" + "---|" * (len(variants) + sum(v not in dwa_runs for v in variants))]
    for n in names + ["all"]:
        if n == "all":
            e_f = sum(by[x]["floor"]["energy_j"] for x in names)
            t_f = sum(by[x]["floor"]["time_s"] for x in names)
            e = {v: sum(mean_of[(v, x)] for x in names) for v in variants}
        else:
            e_f, t_f = by[n]["floor"]["energy_j"], by[n]["floor"]["time_s"]
            e = {v: mean_of[(v, n)] for v in variants}
        base = e.get(best_dwa, float("nan")) if best_dwa else float("nan")
        shares = [fl.pct(fl.avoided_share(base, e[v], e_f)) for v in variants if v not in dwa_runs]
        lines.append(f"| {n} | {e_f:.0f} ({t_f:.1f}) | " + " | ".join(fl.fmt(e[v], 0) for v in variants) + " | " +
                     " | ".join(shares) + " |")
    data = {"runs": [{"variant": r["variant"], "sections": r["sections"]} for r in recs]}
    per, tot = fl.mission_points(data)
    fig = fl.plot_energy_time(out_dir / f"movebase_{world}_energy_time.png", floor, per,
                              f"{world} through real move_base: each run's time and energy against the floor", totals=tot)
    lines += ["", f"![energy-time plane]({fig.name})", ""]
    return lines


def stage_lines(recs: list[dict], variants: list[str]) -> list[str]:
    """Where the plugin's computeVelocityCommands spends its time, per stage and variant."""
    have = [v for v in variants if any(r.get("plugin_stages") for r in recs if r["variant"] == v)]
    if not have:
        return []
    names: list[str] = []
    for r in recs:
        for st in (r.get("plugin_stages") or {}).get("stages", []):
            if st["stage"] not in names:
                names.append(st["stage"])
    lines = ["", "The plugin's own cycle (its log line \"cycle stages\", wall clock, cumulative over each run; mean over "
             "runs of each run's median / p99, ms). `plugin cycle` is the whole computeVelocityCommands; `goal approach` "
             "runs instead of the trajectories and critics while stopping and turning at a goal; a critic's figure is "
             "its prepare and score. move_base's full cycle above also holds the costmaps' locking, move_base's "
             "own bookkeeping and publishing the command:", "",
             "| stage | " + " | ".join(have) + " |", "|---|" + "---:|" * len(have)]
    for name in names:
        cells = []
        for v in have:
            meds, p99s = [], []
            for r in recs:
                if r["variant"] != v or not r.get("plugin_stages"):
                    continue
                for st in r["plugin_stages"]["stages"]:
                    if st["stage"] == name:
                        meds.append(st["median_ms"])
                        p99s.append(st["p99_ms"])
            cells.append(f"{statistics.mean(meds):.3f} / {statistics.mean(p99s):.3f}" if meds else "–")
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return lines


def headless_lines(world: str, recs: list[dict], out_dir: pathlib.Path) -> list[str]:
    """The same world and variants in the headless mission_bench (report/mission.json for the
    warehouse, report/mission_lab.json for the lab), beside these move_base runs, and why they differ."""
    path = out_dir / ("mission.json" if world == "warehouse" else f"mission_{world}.json")
    if not path.exists():
        return []
    head = json.loads(path.read_text())
    lines = [f"Beside the headless `mission_bench` on the same world (`{path.name}`, its own runs: per variant the mean "
             "over its clean runs, whole mission):", "",
             "| variant | mission_bench: energy J, time s, distance m | movebase_bench: energy J, time s, distance m | energy "
             "difference |", "|---|---|---|---|"]
    for v in ("E0", "E", "E-mlp"):
        hv = [r for r in head["runs"] if r["variant"] == v and all(x["success"] and x["collisions"] == 0 for x in r["sections"])]
        mv = [r for r in recs if r["variant"] == v and not r["failure"] and r["sections"]
              and all(x["success"] and x["collisions"] == 0 for x in r["sections"])]
        if not hv or not mv:
            continue
        def mean_tot(rs, key):
            return statistics.mean(sum(x[key] for x in r["sections"]) for r in rs)
        he, ht, hd = (mean_tot(hv, k) for k in ("energy_j", "time_s", "distance_m"))
        me, mt, md = (mean_tot(mv, k) for k in ("energy_j", "time_s", "distance_m"))
        lines.append(f"| {v} | {he:.0f}, {ht:.1f}, {hd:.1f} | {me:.0f}, {mt:.1f}, {md:.1f} | {100 * (me - he) / he:+.1f} % |")
    lines += ["", "They are not the same experiment, and differ by more than a few percent where the routes differ: "
              "`mission_bench` hands the planner the scenario's waypoint polyline as its global plan (the paper's "
              "route, round every corner of the aisles) and plans on its own local grid (static map, lidar, no costmap "
              "layers), in lockstep with the simulator; here navfn plans from the costmaps (cutting across where the "
              "map allows, so the distances above differ), costmap_2d marks and clears, the goals are move_base "
              "actions (a via point is a new goal, replanned) and move_base's control loop runs with its own timing "
              "(command sync bounds it). The distances show how much of the difference is the route.", ""]
    return lines


def markdown(worlds: dict[str, list[dict]], args, machine: str, floors: dict[str, dict] | None = None,
             data: dict[str, dict] | None = None) -> str:
    lines = ["# movebase_bench: the planners inside the real move_base", "",
             "Generated by `scripts/movebase_bench.py` (`make movebase_bench`). Real move_base, navfn, costmap_2d and "
             "the real dwa_local_planner (ROS navigation noetic-devel 1.17.3, built from the upstream snapshot or an "
             "installed Noetic) on this package's ODE simulator (`launch/move_base_sim.launch`): the same move_base and "
             "costmap configuration (`config/move_base_energy_dwa.yaml`) for every variant; only the local planner "
             "differs. The simulator runs with command sync (simulated time waits for each control period's command), "
             f"capped at {args.realtime_factor:g}x real time, noise type {args.noise}, seeds {args.seed}..{args.seed + args.repeat - 1}.",
             "", f"Machine: {machine}.", "",
             "Variants: `dwa` = dwa_local_planner with our limits, sampling (20 x 40, sim_granularity 0.05) and weights "
             "under its names (`config/move_base_dwa.yaml`); `dwa-default` = the same at its default sampling (3 x 20, "
             "0.025); `dwa-sim-time-3` = dwa-default with sim_time 3.0 (tuned for the lab's U-turns); savings are against "
             "the better dwa configuration of each world (more sections clean, then less energy); `E0` = EnergyDWAPlannerROS with energy_scale 0 (the general DWA); `E` = its shipped defaults; "
             "`E-mlp` = E with model 2. Cycle times are move_base's \"Full control cycle time\" (wall clock, "
             "everything move_base does in one control cycle including the local planner); \"> period\" is the share "
             "of cycles longer than the control period, i.e. that would miss the rate on this machine at real time; "
             "\"missed\" counts move_base's own missed-rate warnings, measured in simulated time (command sync hides "
             "slow cycles from it).", ""]
    summary = {}
    for world, recs in worlds.items():
        _, n_sections = route_length(world)
        variants = [v for v in VARIANTS if any(r["variant"] == v for r in recs)]
        lines += [f"## {world}", "", "| variant | runs clean | reached | time (s) | distance (m) | energy (J) | collisions "
                  "| cycle median (ms) | cycle p99 (ms) | > period | missed |", "|---|---|---|---|---|---|---|---|---|---|---|"]
        summary[world] = {}
        for v in variants:
            rs = [r for r in recs if r["variant"] == v]
            ts = [totals(r) for r in rs]
            ok = [t for r, t in zip(rs, ts) if clean(r, n_sections)]
            cyc = [r["cycle"] for r in rs if r["cycle"].get("n")]
            lines.append(
                f"| {v} | {len(ok)}/{len(rs)} | {sum(t['reached'] for t in ts)}/{n_sections * len(rs)} "
                f"| {fmt_ms([t['time_s'] for t in ok], 1)} | {fmt_ms([t['distance_m'] for t in ok], 1)} "
                f"| {fmt_ms([t['energy_j'] for t in ok])} | {sum(t['collisions'] for t in ts)} "
                f"| {fmt_ms([c['median_ms'] for c in cyc], 1)} | {fmt_ms([c['p99_ms'] for c in cyc], 1)} "
                f"| {fmt_ms([100 * c['over_period_share'] for c in cyc], 0)} % | {sum(r['missed_rate_warnings'] for r in rs)} |")
            summary[world][v] = {"runs": len(rs), "clean": len(ok),
                                 "energy_j": statistics.mean([t["energy_j"] for t in ok]) if ok else None,
                                 "time_s": statistics.mean([t["time_s"] for t in ok]) if ok else None}
        lines += stage_lines(recs, variants)
        fails = [r for r in recs if not clean(r, n_sections)]
        if fails:
            lines += ["", "Runs that were not clean:", ""]
            for r in fails:
                why = r["failure"] or "; ".join(f"{s['section']}: {s['reason']}" for s in r["sections"] if s["reason"])
                lines.append(f"- {r['variant']} seed {r['seed']}: {why or 'a collision'}")
        # Savings paired by seed: vs the better dwa configuration (lower mean energy), and vs E0.
        # The better dwa_local_planner configuration: the one that drove more sections clean, then the
        # one with less energy per clean section.
        def dwa_score(v: str) -> tuple:
            secs = [x for r in recs if r["variant"] == v for x in r["sections"] if x["success"] and x["collisions"] == 0]
            return (-len(secs), statistics.mean(x["energy_j"] for x in secs) if secs else float("inf"))
        dwas = [v for v in variants if v in dwa_variants(recs)]
        best_dwa = min(dwas, key=dwa_score) if dwas else None
        lines += ["", "Savings paired by seed (+ = less than the baseline), over the sections both runs of a seed drove "
                  "clean (reached, no collision); how many sections that is, of all:", "",
                  "| variant | vs " + (best_dwa or "dwa") + ": energy | time | sections | vs E0: energy | time | sections |",
                  "|---|---|---|---|---|---|---|"]
        for v in variants:
            if v in dwas:
                continue
            cells = []
            for base in (best_dwa, "E0"):
                if base is None or base == v or base not in variants:
                    cells += ["–", "–", "–"]
                    continue
                e, t, matched, total = paired(recs, base, v, n_sections)
                cells += [fmt_ms(e, 1) + " %" if e else "–", fmt_ms(t, 1) + " %" if t else "–", f"{matched}/{total}"]
            lines.append(f"| {v} | " + " | ".join(cells) + " |")
        summary[world]["best_dwa"] = best_dwa
        # Per section: mean energy and time of the clean sections.
        lines += ["", "Per section (mean over seeds; energy J / time s):", "",
                  "| section | " + " | ".join(variants) + " |", "|---|" + "---|" * len(variants)]
        names = []
        for r in recs:
            for s in r["sections"]:
                if s["section"] not in names:
                    names.append(s["section"])
        for name in names:
            row = [name]
            for v in variants:
                ss = [s for r in recs if r["variant"] == v for s in r["sections"] if s["section"] == name and s["success"]
                      and s["collisions"] == 0]
                row.append(f"{statistics.mean(s['energy_j'] for s in ss):.0f} / {statistics.mean(s['time_s'] for s in ss):.1f}"
                           if ss else "failed")
            lines.append("| " + " | ".join(row) + " |")
        lines.append("")
        if floors and world in floors:
            lines += floor_lines(world, recs, floors[world], best_dwa, variants, args.out_dir)
        lines += headless_lines(world, recs, ROOT / "report")
        if data and world in data:
            sys.path.insert(0, str(ROOT / "scripts"))
            import mission_report  # noqa: E402

            bd = mission_report.breakdown_table(data[world])
            lines += [line.replace("## Where the energy goes", f"### {world}: where the energy goes") for line in bd]
            fig = mission_report.breakdown_figure(args.out_dir / f"movebase_{world}", data[world])
            if fig:
                lines += ["", f"![energy breakdown]({fig.name})"]
            lines.append("")
    lines += ["![paths](movebase_paths.png)", ""]
    return "\n".join(lines), summary


def paths_figure(worlds: dict[str, list[dict]], out: pathlib.Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    sys.path.insert(0, str(ROOT / "scripts"))
    import mission_report  # noqa: E402  (draw_map, read_trace)

    fig, axes = plt.subplots(1, len(worlds), figsize=(8 * len(worlds), 6), squeeze=False)
    for ax, (world, recs) in zip(axes[0], worlds.items()):
        mission_report.draw_map(ax, ROOT / "worlds" / world / "scenario.yaml")
        first_seed = min(r["seed"] for r in recs)
        for r in recs:
            if r["seed"] != first_seed or not r["trace"]:
                continue
            t = mission_report.read_trace(pathlib.Path(r["trace"][: -len("_trace.csv")]))
            for v, cols in t.items():
                mission_report.plot_sections(ax, cols, mission_report.COLOURS.get(v, "k"), v)
        ax.set_title(f"{world}: real move_base, seed {first_seed}")
        ax.set_aspect("equal")
        ax.legend(loc="best", fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def machine() -> str:
    cpu = "?"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{cpu}, {os.cpu_count()} cores, {time.strftime('%Y-%m-%d %H:%M')}"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--worlds", default="warehouse,lab", help="comma-separated worlds (default: warehouse,lab)")
    ap.add_argument("--variants", default=",".join(VARIANTS), help=f"comma-separated, of {', '.join(VARIANTS)}")
    ap.add_argument("--repeat", type=int, default=int(os.environ.get("MOVEBASE_REPEAT", "2")),
                    help="noise seeds per variant (default 2, or $MOVEBASE_REPEAT)")
    ap.add_argument("--seed", type=int, default=1, help="first noise seed (default 1)")
    ap.add_argument("--noise", default="1", help="sensor noise type: none, 1, 2, 3, stress (default 1)")
    ap.add_argument("--realtime-factor", type=float, default=2.0,
                    help="cap on the simulation speed (default 2; command sync slows it further for slow planners)")
    ap.add_argument("-j", "--jobs", type=int, default=1, help="runs at once, each with its own ROS master (default 1)")
    ap.add_argument("--port", type=int, default=11600, help="first ROS master port (default 11600)")
    ap.add_argument("--out-dir", type=pathlib.Path, default=ROOT / "report")
    ap.add_argument("--from-json", type=pathlib.Path, default=None,
                    help="write the report again from a movebase.json of earlier runs (no new runs)")
    ap.add_argument("--variant", action="append", default=[], metavar="NAME=PLANNER:YAML",
                    help="an extra variant: NAME=energy:{EnergyDWAPlannerROS: {path_distance_bias: 16}} "
                         "(planner energy or dwa, then the overrides as flow YAML); may repeat; add NAME to --variants")
    args = ap.parse_args()
    import yaml

    for spec in args.variant:
        name, _, rest = spec.partition("=")
        planner, _, text = rest.partition(":")
        if not name or planner not in ("energy", "dwa"):
            ap.error(f"--variant {spec!r}: expected NAME=energy:YAML or NAME=dwa:YAML")
        try:
            overrides = yaml.safe_load(text) or {}
        except yaml.YAMLError as err:
            ap.error(f"--variant {spec!r}: the overrides are not YAML: {err}")
        if not isinstance(overrides, dict):
            ap.error(f"--variant {spec!r}: the overrides must be a mapping, got {overrides!r}")
        VARIANTS[name] = {"planner": planner, "overrides": overrides}
    variants = [v.strip() for v in args.variants.split(",") if v.strip()]
    bad = [v for v in variants if v not in VARIANTS]
    if bad:
        ap.error(f"unknown variant(s) {', '.join(bad)}: expected some of {', '.join(VARIANTS)}")
    worlds = [w.strip() for w in args.worlds.split(",") if w.strip()]
    for w in worlds:
        if not (ROOT / "worlds" / w / "scenario.yaml").exists():
            ap.error(f"--worlds: no worlds/{w}/scenario.yaml")
    if args.repeat < 1 or args.jobs < 1:
        ap.error("--repeat and --jobs must be at least 1")
    tmp = ROOT / ".build" / "movebase_bench"
    tmp.mkdir(parents=True, exist_ok=True)
    why = plugin_available(ros_env(args.port, tmp / "probe_log"))
    if why:
        print(f"movebase_bench: skipped: {why}")
        return 0
    jobs = [{"world": w, "variant": v, "seed": s, "noise": args.noise, "rtf": args.realtime_factor, "tmp": tmp,
             "controller_frequency": 20.0} for w in worlds for s in range(args.seed, args.seed + args.repeat) for v in variants]
    print(f"movebase_bench: {len(jobs)} runs ({', '.join(worlds)} x {', '.join(variants)} x {args.repeat} seeds), "
          f"{args.jobs} at a time", flush=True)
    t0 = time.monotonic()
    results: list[dict] = []
    free_ports = list(range(args.port, args.port + args.jobs))

    def go(job: dict) -> dict:
        job["port"] = free_ports.pop()
        try:
            return run_one(job)
        finally:
            free_ports.append(job["port"])

    if args.from_json:
        old = json.loads(args.from_json.read_text())
        jobs, pool_jobs = [], []
        results = [r for r in old["runs"] if r["world"] in worlds and r["variant"] in variants]
    else:
        pool_jobs = jobs
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        for i, rec in enumerate(pool.map(go, pool_jobs), 1):
            results.append(rec)
            _, n = route_length(rec["world"])
            t = totals(rec)
            state = "ok" if clean(rec, n) else "NOT CLEAN: " + (rec["failure"] or "; ".join(
                f"{s['section']}: {s['reason']}" for s in rec["sections"] if s["reason"]) or "collision")
            cyc = rec["cycle"]
            print(f"[{i}/{len(jobs)}] {rec['world']} {rec['variant']} seed {rec['seed']}: {t['reached']}/{n} reached, "
                  f"{t['time_s']:.1f} s, {t['distance_m']:.1f} m, {t['energy_j']:.0f} J, {t['collisions']} collisions, "
                  f"cycle {cyc.get('median_ms', float('nan')):.1f}/{cyc.get('p99_ms', float('nan')):.1f} ms, "
                  f"{rec['wall_s']:.0f} s wall — {state}", flush=True)
    by_world = {w: [r for r in results if r["world"] == w] for w in worlds}
    args.out_dir.mkdir(parents=True, exist_ok=True)
    data = {}
    for w, recs in by_world.items():
        # mission_bench's format, so scripts/mission_report.py renders it too.
        runs = [{"variant": r["variant"], "energy_scale": r.get("energy_scale"), "predictor": r.get("predictor"),
                 "load": "estimated", "seed": r["seed"], "wall_s": r["wall_s"], "planner": r["planner"],
                 "cycle": r["cycle"], "missed_rate_warnings": r["missed_rate_warnings"],
                 "plugin_stages": r.get("plugin_stages"), "failure": r["failure"],
                 "sections": r["sections"]} for r in recs]
        data[w] = {"world": w, "repeat": args.repeat, "source": "movebase_bench (real move_base)", "runs": runs,
                   "power_model": next((r.get("power_model") for r in recs if r.get("power_model")), None)}
        (args.out_dir / f"movebase_{w}.json").write_text(json.dumps(data[w], indent=1))
    floors = {}
    for w in worlds:  # the free route's floor: move_base's global planner sees only the goals
        tool = WS / "devel" / "lib" / PKG / "energy_floor"
        print(f"movebase_bench: energy floor of {w} (free route)", flush=True)
        done = subprocess.run([str(tool), "--world", w, "--route", "free", "--out-dir", str(args.out_dir)],
                              capture_output=True, text=True)
        path = args.out_dir / f"floor_{w}_free.json"
        if done.returncode == 0 and path.exists():
            floors[w] = json.loads(path.read_text())
        else:
            print(f"movebase_bench: no floor for {w}: {done.stderr.strip()[-300:]}", file=sys.stderr)
    # A report rewritten from an earlier JSON keeps the machine, wall time and parallelism of its runs.
    measured_on = old["machine"] if args.from_json else machine()
    md, summary = markdown(by_world, args, measured_on, floors, data)
    wall = old["wall_s"] if args.from_json else time.monotonic() - t0
    jobs_at_once = old.get("jobs", "?") if args.from_json else args.jobs
    md += f"\n{len(results)} runs in {wall / 60:.1f} min wall ({jobs_at_once} at a time).\n"
    if args.from_json:
        md += f"(Report rewritten from {args.from_json.name} on {machine()}.)\n"
    (args.out_dir / "movebase.md").write_text(md)
    (args.out_dir / "movebase.json").write_text(json.dumps(
        {"worlds": worlds, "variants": variants, "repeat": args.repeat, "seed": args.seed, "noise": args.noise,
         "realtime_factor": args.realtime_factor, "machine": measured_on, "wall_s": wall, "jobs": jobs_at_once,
         "summary": summary, "runs": results}, indent=1))
    try:
        paths_figure(by_world, args.out_dir / "movebase_paths.png")
    except Exception as err:  # a figure must not lose the measured tables
        print(f"movebase_bench: no paths figure: {err}", file=sys.stderr)
    print(md)
    return 0


if __name__ == "__main__":
    sys.exit(main())
