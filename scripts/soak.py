#!/usr/bin/python3
"""soak: the lab's six attempts back to back for SOAK_MIN minutes of sim time through the ROS stack
(issue 16, item 5), memory and CPU sampled, every goal and section accounted for.

ONE roslaunch of the rig movebase_bench uses (launch/move_base_sim.launch: sim_node with command
sync, estimator_node, the real move_base with this package's plugin at its shipped configuration,
variant E, noise 1, realtime factor 2, move_base's cycle-time debug lines on), and no mission_node
in it. Then, while the stack keeps running, one mission_node per lab mission (all six attempts,
its report in .build/soak/mission_<k>.json) until at least --minutes of sim time have passed since
the first mission began (whole missions only). Between missions the simulator is put back to the
first attempt (sgv/reset: the SGV already stands at the station, where every attempt starts and
ends; its clock carries on); move_base, its costmaps and the plugin are not touched.

Every --sample-s seconds of wall time it reads from /proc the RSS, VmHWM, threads and CPU time
(utime + stime) of every process of the launch (move_base, sim_node, estimator_node, rosmaster,
rosout, roslaunch itself, found by parent pid) and of the running mission_node, the machine's load
average and the simulator's clock (sgv/get_ground_truth). move_base's full control cycle comes from
its debug log line, per mission. A monitor node (rospy, in this process) records every goal move_base is
sent (/move_base/goal), every goal it lists (/move_base/status) and every result it gives
(/move_base/result), so each goal's end state (succeeded, aborted with its text, preempted) is
checked. The report, report/soak.{md,json} and report/soak.png, gives the checks (every goal ended,
every section sent recorded with its energy, no collision, no node died, the sim time reached),
per-mission energy and time (mean, sd, first vs last), per node the RSS of the first and the last
mission, its slope (kB per sim minute) and CPU per sim second, the sim/real ratio and the plugin's
cycle-profile lines over the run. It exits 1 when a check fails (the report is written first), 2
when move_base or the plugin is not built (no fallback: the soak is of the move_base stack).

  scripts/soak.py                       # 30 sim minutes on ROS master port 11900 (make soak)
  scripts/soak.py --minutes 5 --port 11910 --out-dir /tmp/soak
  scripts/soak.py --from-json report/soak.json   # the report and figure again, no new run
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
import threading
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))
import movebase_bench as mb  # noqa: E402  (ros_env, plugin_available, parse_stages, machine, ...)

PKG = mb.PKG
WORLD = "lab"
VARIANT = "E"
# The processes sampled, by node name (__name:=) or program; anything else of the launch is "other".
NODES = ("move_base", "sim_node", "estimator_node", "rosmaster", "rosout", "roslaunch", "mission_node")
# Nodes that live through the whole soak (mission_node is one process per mission).
LONG_LIVED = ("move_base", "sim_node", "estimator_node", "rosmaster", "rosout", "roslaunch")
# actionlib_msgs/GoalStatus
GOAL_STATES = {0: "PENDING", 1: "ACTIVE", 2: "PREEMPTED", 3: "SUCCEEDED", 4: "ABORTED", 5: "REJECTED",
               6: "PREEMPTING", 7: "RECALLING", 8: "RECALLED", 9: "LOST"}
TERMINAL = {"PREEMPTED", "SUCCEEDED", "ABORTED", "REJECTED", "RECALLED", "LOST"}
LOG_STAMP_RE = re.compile(r"\[\s*(\d+\.\d+),\s*(\d+\.\d+)\]")
CLK_TCK = os.sysconf("SC_CLK_TCK") if hasattr(os, "sysconf") else 100


# ----------------------------------------------------------------------------------------------
# /proc (pure: text in, numbers out)
# ----------------------------------------------------------------------------------------------
def parse_stat(text: str, clk_tck: int = CLK_TCK) -> dict:
    """/proc/PID/stat: parent pid, CPU time (utime + stime, s) and state. The command name (field 2)
    is in parentheses and may hold spaces or parentheses, so the fields are counted after the last ')'."""
    rest = text[text.rindex(")") + 2:].split()
    # rest[0] is field 3 (state); field n is rest[n - 3].
    return {"state": rest[0], "ppid": int(rest[1]), "cpu_s": (int(rest[11]) + int(rest[12])) / clk_tck}


def parse_status(text: str) -> dict:
    """/proc/PID/status: VmRSS and VmHWM (kB) and Threads; a zombie has no Vm lines (0)."""
    out = {"rss_kb": 0, "hwm_kb": 0, "threads": 0}
    keys = {"VmRSS": "rss_kb", "VmHWM": "hwm_kb", "Threads": "threads"}
    for line in text.splitlines():
        key, _, value = line.partition(":")
        if key in keys:
            out[keys[key]] = int(value.split()[0])
    return out


def parse_loadavg(text: str) -> float:
    """/proc/loadavg: the 1-minute load average (runnable processes on the whole machine)."""
    return float(text.split()[0])


def node_name(argv: list[str]) -> str | None:
    """The node a command line runs: its __name:= remapping, else rosmaster or roslaunch by program
    (both are Python scripts: /usr/bin/python3 /usr/bin/rosmaster ...)."""
    for a in argv:
        if a.startswith("__name:="):
            name = a.split(":=", 1)[1]
            return "mission_node" if name.startswith("mission_") else name
    for a in argv[:2]:
        base = os.path.basename(a)
        if base in ("rosmaster", "roslaunch"):
            return base
    return None


def snapshot(roots: set[int], proc: pathlib.Path = pathlib.Path("/proc"), clk_tck: int = CLK_TCK) -> dict:
    """The given processes and all their descendants (roslaunch starts each node in a session of its
    own, so the tree is followed by parent pid): {name: {pid, rss_kb, hwm_kb, threads, cpu_s}}. A
    process that ends while being read is left out of this sample."""
    stats: dict[int, dict] = {}
    for d in proc.iterdir():
        if d.name.isdigit():
            try:
                stats[int(d.name)] = parse_stat((d / "stat").read_text(), clk_tck)
            except (OSError, ValueError, IndexError):
                continue
    children: dict[int, list[int]] = {}
    for pid, st in stats.items():
        children.setdefault(st["ppid"], []).append(pid)
    todo, tree = [r for r in roots if r in stats], []
    while todo:
        pid = todo.pop()
        tree.append(pid)
        todo += children.get(pid, [])
    out: dict[str, dict] = {}
    for pid in sorted(tree):
        try:
            argv = (proc / str(pid) / "cmdline").read_bytes().decode(errors="replace").split("\0")
            status = parse_status((proc / str(pid) / "status").read_text())
        except (OSError, ValueError, IndexError):
            continue
        name = node_name(argv) or "other"
        if name in out:  # two of one name (should not be): keep both apart
            name = f"{name}#{pid}"
        out[name] = {"pid": pid, "cpu_s": stats[pid]["cpu_s"], **status}
    return out


# ----------------------------------------------------------------------------------------------
# Figures from samples (pure)
# ----------------------------------------------------------------------------------------------
def fit_slope(xs: list[float], ys: list[float]) -> float | None:
    """Least-squares slope of ys on xs; None with fewer than 3 points or no spread in xs."""
    if len(xs) < 3 or max(xs) - min(xs) <= 0:
        return None
    return statistics.linear_regression(xs, ys).slope


def mean_sd(values: list[float]) -> tuple[float | None, float | None]:
    if not values:
        return None, None
    return statistics.mean(values), (statistics.stdev(values) if len(values) > 1 else 0.0)


def node_series(samples: list[dict], node: str) -> list[dict]:
    """The samples in which `node` was alive: {wall_s, sim_s, mission, pid, rss_kb, hwm_kb, cpu_s, threads}."""
    return [{"wall_s": s["wall_s"], "sim_s": s["sim_s"], "mission": s["mission"], **s["nodes"][node]}
            for s in samples if node in s["nodes"] and s["sim_s"] is not None]


def cpu_percent(series: list[dict]) -> list[tuple[float, float]]:
    """(sim_s, CPU % of one core) over each sampling interval of one process (a new pid restarts it)."""
    out = []
    for a, b in zip(series, series[1:]):
        dw = b["wall_s"] - a["wall_s"]
        if a["pid"] == b["pid"] and dw > 0:
            out.append((b["sim_s"], 100.0 * (b["cpu_s"] - a["cpu_s"]) / dw))
    return out


def node_figures(samples: list[dict], missions: list[dict]) -> dict:
    """Per long-lived node: RSS at the first sample (launch), at the first mission's start and at the
    end, and as the median over the first and the last mission, VmHWM at the end, the RSS slope (kB
    per sim minute) over the missions and from the second mission on (after the warm-up), CPU time
    per sim second and mean CPU % over the missions, restarts (pids)."""
    out = {}
    last_k = max((m["index"] for m in missions), default=None)
    t_first = missions[0]["sim_start_s"] if missions else None
    for node in LONG_LIVED:
        launch_ser = node_series(samples, node)
        # From the first mission's start on: the start-up (move_base loading its maps and plugin) is
        # not growth; it is reported as the RSS at launch.
        ser = [p for p in launch_ser if t_first is None or p["sim_s"] >= t_first - 1e-9]
        if not ser:
            continue
        pids = sorted({p["pid"] for p in ser})
        first_m = [p["rss_kb"] for p in ser if p["mission"] == 1]
        last_m = [p["rss_kb"] for p in ser if p["mission"] == last_k]
        steady = [p for p in ser if p["mission"] is not None and p["mission"] >= 2]
        t_min = [p["sim_s"] / 60.0 for p in ser]
        d_sim = ser[-1]["sim_s"] - ser[0]["sim_s"]
        d_wall = ser[-1]["wall_s"] - ser[0]["wall_s"]
        d_cpu = ser[-1]["cpu_s"] - ser[0]["cpu_s"] if len(pids) == 1 else None
        out[node] = {
            "pids": pids, "rss_launch_kb": launch_ser[0]["rss_kb"],
            "rss_start_kb": ser[0]["rss_kb"], "rss_end_kb": ser[-1]["rss_kb"],
            "rss_first_mission_kb": statistics.median(first_m) if first_m else None,
            "rss_last_mission_kb": statistics.median(last_m) if last_m else None,
            "hwm_end_kb": ser[-1]["hwm_kb"], "threads_end": ser[-1]["threads"],
            "slope_kb_per_sim_min": fit_slope(t_min, [p["rss_kb"] for p in ser]),
            "slope_steady_kb_per_sim_min": fit_slope([p["sim_s"] / 60.0 for p in steady], [p["rss_kb"] for p in steady]),
            "cpu_s": d_cpu,
            "cpu_s_per_sim_s": d_cpu / d_sim if d_cpu is not None and d_sim > 0 else None,
            "cpu_percent_mean": 100.0 * d_cpu / d_wall if d_cpu is not None and d_wall > 0 else None,
        }
    return out


# ----------------------------------------------------------------------------------------------
# Goals, sections, missions (pure)
# ----------------------------------------------------------------------------------------------
def goal_audit(goals: dict[str, dict]) -> dict:
    """goals: {goal id: {"sent": bool, "listed": bool, "state": terminal state or None, "text": str,
    "mission": k}}. Every goal sent (seen on /move_base/goal) or listed by move_base must have a
    terminal state from /move_base/result."""
    by_state: dict[str, int] = {}
    unended, aborted = [], []
    for gid, g in goals.items():
        state = g.get("state")
        if state is None:
            unended.append(gid)
            continue
        by_state[state] = by_state.get(state, 0) + 1
        if state != "SUCCEEDED" and state != "PREEMPTED":
            aborted.append({"id": gid, "state": state, "text": g.get("text", ""), "mission": g.get("mission")})
    return {"goals": len(goals), "sent_seen": sum(1 for g in goals.values() if g.get("sent")),
            "result_only": sum(1 for g in goals.values() if not g.get("sent") and g.get("state")),
            "ended": len(goals) - len(unended), "by_state": dict(sorted(by_state.items())), "unended": unended,
            "not_succeeded_or_preempted": aborted}


def mission_record(index: int, report: dict | None, sections_sent: int, returncode: int | None, failure: str,
                   times: dict) -> dict:
    """One mission from mission_node's report (mission_bench's format): totals, and which sections
    sent have no record or no energy."""
    secs = report["runs"][0]["sections"] if report else []
    missing_energy = [s["section"] for s in secs
                      if not (isinstance(s.get("energy_j"), (int, float)) and math.isfinite(s["energy_j"]) and s["energy_j"] > 0)]
    rec = {"index": index, "sections_sent": sections_sent, "sections_recorded": len(secs),
           "sections_missing_energy": missing_energy, "returncode": returncode, "failure": failure, **times,
           "sections": [{k: s.get(k) for k in ("section", "time_s", "distance_m", "energy_j", "collisions",
                                                "success", "reason", "est_mass_kg", "total_mass_kg")} for s in secs]}
    rec.update(time_s=sum(s["time_s"] for s in secs), distance_m=sum(s["distance_m"] for s in secs),
               energy_j=sum(s["energy_j"] for s in secs), collisions=sum(s["collisions"] for s in secs),
               reached=sum(1 for s in secs if s["success"]))
    return rec


def profile_lines(log_text: str) -> list[dict]:
    """The plugin's cycle-profile lines of move_base's log (cumulative over the run), each with its
    wall and sim stamp: {wall, sim_s, cycles, plugin_median_ms, plugin_p99_ms, stages}."""
    out = []
    for line in log_text.splitlines():
        p = mb.parse_stages(line)
        if not p:
            continue
        m = LOG_STAMP_RE.search(line)
        plugin = next((s for s in p["stages"] if s["stage"] == "plugin cycle"), None)
        out.append({"wall": float(m.group(1)) if m else None, "sim_s": float(m.group(2)) if m else None,
                    "cycles": p["cycles"], "plugin_median_ms": plugin["median_ms"] if plugin else None,
                    "plugin_p99_ms": plugin["p99_ms"] if plugin else None, "stages": p["stages"]})
    return out


CYCLE_STAMPED_RE = re.compile(r"\[\s*\d+\.\d+,\s*(\d+\.\d+)\]: Full control cycle time: ([0-9.eE+-]+)")


def cycles_by_mission(log_text: str, missions: list[dict], period_s: float = 0.05) -> list[dict]:
    """move_base's full control cycle (wall clock) per mission, by the sim stamp of its log line:
    {mission, n, median_ms, p99_ms, max_ms, over_period_share}."""
    values = [(float(m.group(1)), float(m.group(2))) for m in CYCLE_STAMPED_RE.finditer(log_text)]
    return [{"mission": m["index"], **mb.cycle_stats([c for t, c in values if m["sim_start_s"] <= t <= m["sim_end_s"]],
                                                     period_s)} for m in missions]


def logs(log_dir: pathlib.Path, missions: list[dict]) -> dict:
    """What the run's logs give the report: the plugin's profile lines, move_base's cycle times over
    the run and per mission, its missed-rate warnings, and any node of the launch that died."""
    mb_log = "".join(f.read_text(errors="replace") for f in sorted(log_dir.rglob("move_base-*stdout.log")))
    launch = log_dir.parent / "launch.log"
    text = launch.read_text(errors="replace") if launch.exists() else ""
    return {"died": [f"{m.group(1)} died (exit code {m.group(2)})" for m in mb.DIED_RE.finditer(text)],
            "profile": profile_lines(mb_log),
            "cycle": mb.cycle_stats([float(m.group(1)) for m in mb.CYCLE_RE.finditer(mb_log)], 0.05),
            "cycle_per_mission": cycles_by_mission(mb_log, missions),
            "missed_rate_warnings": len(mb.MISSED_RE.findall(mb_log))}


def checks(data: dict) -> list[dict]:
    """The soak's pass/fail lines: what "nothing lost" means here."""
    missions, audit = data["missions"], data["goals"]
    sent = sum(m["sections_sent"] for m in missions)
    recorded = sum(m["sections_recorded"] for m in missions)
    no_energy = [f"mission {m['index']} {s}" for m in missions for s in m["sections_missing_energy"]]
    reached = sum(m["reached"] for m in missions)
    coll = sum(m["collisions"] for m in missions)
    mfail = [f"mission {m['index']}: {m['failure']}" for m in missions if m["failure"]]
    out = [
        {"check": "every goal sent has an end state", "ok": audit["goals"] > 0 and not audit["unended"],
         "detail": f"{audit['ended']}/{audit['goals']} ended ({', '.join(f'{v} {k.lower()}' for k, v in audit['by_state'].items())})"
                   + (f"; no end state: {', '.join(audit['unended'][:5])}" if audit["unended"] else "")},
        {"check": "every section sent is recorded with its energy", "ok": sent > 0 and recorded == sent and not no_energy,
         "detail": f"{recorded}/{sent} recorded" + (f"; no energy: {', '.join(no_energy)}" if no_energy else "")},
        {"check": "every section reached", "ok": reached == sent, "detail": f"{reached}/{sent}"},
        {"check": "no collision", "ok": coll == 0, "detail": f"{coll} collision(s)"},
        {"check": "every mission ran to its end and wrote its report", "ok": not mfail,
         "detail": "; ".join(mfail) if mfail else f"{len(missions)} missions"},
        {"check": "no node of the launch died", "ok": not data["died"],
         "detail": "; ".join(data["died"]) if data["died"] else "none died"},
        {"check": f"at least {data['minutes']:g} sim minutes", "ok": data["mission_sim_s"] >= 60.0 * data["minutes"],
         "detail": f"{data['mission_sim_s'] / 60.0:.1f} sim minutes from the first mission's start to the last one's end"},
    ]
    return out


def fmt(v: float | None, digits: int = 0) -> str:
    return "–" if v is None or (isinstance(v, float) and not math.isfinite(v)) else f"{v:.{digits}f}"


def markdown(data: dict) -> str:
    """report/soak.md from the run's record (soak.json)."""
    missions = data["missions"]
    nodes = data["nodes"]
    cks = checks(data)
    wall = data["wall_s"]
    lines = ["# Soak: the lab's six attempts back to back through the ROS stack", "",
             f"Measured on {data['machine']} with `{data['command']}` (issue 16, item 5; not part of `make test`). "
             f"One roslaunch of `launch/move_base_sim.launch` (sim_node with command sync, estimator_node, the real "
             f"move_base with `energy_dwa_local_planner/EnergyDWAPlannerROS` at its shipped configuration, variant "
             f"{data['variant']}, noise {data['noise']}, seed {data['seed']}, realtime factor cap {data['realtime_factor']:g}); "
             f"one mission_node per lab mission (attempts 1-6) into the running stack, the simulator put back to "
             f"attempt 1 between missions (sgv/reset; the SGV already stands at the station). Processes sampled from "
             f"/proc every {data['sample_s']:g} s of wall time ({len(data['samples'])} samples).", "",
             f"{len(missions)} missions, {data['mission_sim_s'] / 60:.1f} sim minutes "
             f"({data['mission_sim_s']:.0f} s) in {wall / 60:.1f} wall minutes of the missions: sim/real "
             f"{data['sim_real_ratio']:.2f}." + (f" {data['note']}" if data.get("note") else ""), "",
             "## Nothing lost", "", "| check | result | detail |", "|---|---|---|"]
    lines += [f"| {c['check']} | {'ok' if c['ok'] else '**FAILED**'} | {c['detail']} |" for c in cks]
    ab = data["goals"]["not_succeeded_or_preempted"]
    if ab:
        lines += ["", "Goals that ended other than succeeded or preempted:", ""]
        lines += [f"- mission {a['mission']}: {a['state']} {a['text']}" for a in ab]
    lines += ["", f"Goals: {data['goals']['goals']} sent to move_base, {data['goals']['ended']} with an end state "
              "(a via leg's goal is preempted by the next leg's: mission_node hands over within 1.5 m of the via "
              "point; each attempt's last leg succeeds).", ""]
    lines += ["## Missions", "",
              "Per mission also move_base's full control cycle (wall clock, its debug line; median/p99 ms) and the "
              "machine's 1-minute load average over the mission's samples (– where a run did not sample it):", "",
              "| mission | reached | time (s) | distance (m) | energy (J) | collisions | wall (s) | sections recorded "
              "| cycle median/p99 (ms) | machine load |", "|---|---|---|---|---|---|---|---|---|---|"]
    cyc_of = {c["mission"]: c for c in data.get("cycle_per_mission", [])}
    for m in missions:
        c = cyc_of.get(m["index"], {})
        cell = f"{c['median_ms']:.1f}/{c['p99_ms']:.1f}" if c.get("n") else "–"
        lines.append(f"| {m['index']} | {m['reached']}/{m['sections_sent']} | {m['time_s']:.1f} | {m['distance_m']:.1f} "
                     f"| {m['energy_j']:.0f} | {m['collisions']} | {m['wall_s']:.0f} | {m['sections_recorded']}/{m['sections_sent']} "
                     f"| {cell} | {fmt(data['load_per_mission'].get(str(m['index'])), 2)} |")
    rep = data["repetition"]
    if rep["n"]:
        lines += ["", f"Over the {rep['n']} missions: energy {fmt(rep['energy_mean'])} ± {fmt(rep['energy_sd'])} J "
                  f"(sd {fmt(rep['energy_cv_pct'], 1)} % of the mean), time {fmt(rep['time_mean'], 1)} ± {fmt(rep['time_sd'], 1)} s; "
                  f"first vs last mission: energy {fmt(rep['energy_first'])} → {fmt(rep['energy_last'])} J "
                  f"({fmt(rep['energy_last_vs_first_pct'], 1)} %), time {fmt(rep['time_first'], 1)} → {fmt(rep['time_last'], 1)} s "
                  f"({fmt(rep['time_last_vs_first_pct'], 1)} %)."]
        if rep.get("reference"):
            lines.append(f"For scale, {rep['reference']}")
    lines += ["", "## Memory and CPU per node", "",
              "RSS in MB: at launch (the first sample), at the first mission's start, the median over the samples of "
              "the first and of the last mission, at the end; the RSS slope by least squares in kB per sim minute over "
              "the missions and from mission 2 on (after the warm-up); VmHWM at the end; CPU time per sim second (s/s; "
              "1 = one core busy for each simulated second) and mean CPU % of one core over the missions.", "",
              "| node | RSS launch | RSS start | RSS first mission | RSS last mission | RSS end | VmHWM end "
              "| slope (kB/sim min) | slope from mission 2 | CPU s per sim s | CPU % | threads |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    mbf = lambda kb: fmt(kb / 1024.0, 1) if kb is not None else "–"  # noqa: E731
    for name, n in nodes.items():
        lines.append(f"| {name}{' (restarted)' if len(n['pids']) > 1 else ''} | {mbf(n['rss_launch_kb'])} "
                     f"| {mbf(n['rss_start_kb'])} | {mbf(n['rss_first_mission_kb'])} "
                     f"| {mbf(n['rss_last_mission_kb'])} | {mbf(n['rss_end_kb'])} | {mbf(n['hwm_end_kb'])} "
                     f"| {fmt(n['slope_kb_per_sim_min'], 1)} | {fmt(n['slope_steady_kb_per_sim_min'], 1)} "
                     f"| {fmt(n['cpu_s_per_sim_s'], 3)} | {fmt(n['cpu_percent_mean'], 1)} | {n['threads_end']} |")
    lines += ["", data.get("memory_reading", ""), "", "![RSS and CPU per node](soak.png)", ""]
    prof = data["profile"]
    lines += ["## The plugin's cycle profile over the run", "",
              f"{len(prof)} profile lines in move_base's log (cumulative over the run; logged at each goal reached and "
              f"every 30 s); largest gap between two {fmt(data['profile_max_gap_wall_s'], 0)} s of wall time. At each "
              "mission's end (the last line before it) and the run's last line, median/p99 ms:", ""]
    if prof:
        big = sorted(prof[-1]["stages"], key=lambda s: -s["median_ms"])
        shown = [s["stage"] for s in big[:5]]
        lines += ["| at | sim s | cycles | " + " | ".join(shown) + " |", "|---|---|---|" + "---|" * len(shown)]
        for label, p in data["profile_at"]:
            by = {s["stage"]: s for s in p["stages"]}
            cells = [f"{by[n]['median_ms']:.3f}/{by[n]['p99_ms']:.3f}" if n in by else "–" for n in shown]
            lines.append(f"| {label} | {fmt(p['sim_s'], 0)} | {p['cycles']} | " + " | ".join(cells) + " |")
    cyc = data.get("cycle", {})
    if cyc.get("n"):
        lines += ["", f"move_base's full control cycle over the run: {cyc['n']} cycles, median {cyc['median_ms']:.1f} ms, "
                  f"p99 {cyc['p99_ms']:.1f} ms, max {cyc['max_ms']:.0f} ms, {100 * cyc['over_period_share']:.1f} % over the "
                  f"50 ms period; {data['missed_rate_warnings']} 'Control loop missed its desired rate' warnings."]
    lines += ["", f"Regenerate: `{data['command']}` (about {wall / 60:.0f} min wall here); the report alone from the "
              "record: `scripts/soak.py --from-json report/soak.json`.", ""]
    return "\n".join(lines)


def repetition(missions: list[dict], reference: str = "") -> dict:
    """Per-mission energy and time across the repetitions: mean, sd, first vs last (clean missions:
    every section reached, no collision)."""
    ok = [m for m in missions if m["reached"] == m["sections_sent"] == m["sections_recorded"] and m["collisions"] == 0
          and not m["sections_missing_energy"]]
    e = [m["energy_j"] for m in ok]
    t = [m["time_s"] for m in ok]
    em, esd = mean_sd(e)
    tm, tsd = mean_sd(t)
    pct = lambda a, b: 100.0 * (b - a) / a if a else None  # noqa: E731
    return {"n": len(ok), "energy_mean": em, "energy_sd": esd, "time_mean": tm, "time_sd": tsd,
            "energy_cv_pct": 100.0 * esd / em if em else None,
            "energy_first": e[0] if e else None, "energy_last": e[-1] if e else None,
            "time_first": t[0] if t else None, "time_last": t[-1] if t else None,
            "energy_last_vs_first_pct": pct(e[0], e[-1]) if e else None,
            "time_last_vs_first_pct": pct(t[0], t[-1]) if t else None, "reference": reference}


def memory_reading(nodes: dict, sim_min: float) -> str:
    """One sentence per node whose RSS grew from the first to the last mission, with the figures."""
    parts = []
    for name, n in nodes.items():
        a, b, s = n["rss_first_mission_kb"], n["rss_last_mission_kb"], n["slope_steady_kb_per_sim_min"]
        if a is None or b is None:
            continue
        parts.append(f"{name} {b - a:+.0f} kB ({100.0 * (b - a) / a:+.1f} %)" + (f", {s:+.1f} kB/sim min from mission 2 on"
                                                                                   if s is not None else ""))
    if not parts:
        return ""
    return ("RSS from the first mission's median to the last's (over " + f"{sim_min:.1f} sim minutes): " + "; ".join(parts) + ".")


def assemble(raw: dict) -> dict:
    """The report's record from what a run collected (samples, missions, goals, logs): adds the
    per-node figures, the repetition statistics, the profile table and the readings."""
    data = dict(raw)
    missions = data["missions"]
    data["nodes"] = node_figures(data["samples"], missions)
    loads: dict[str, float] = {}
    for m in missions:
        ls = [s["load1"] for s in data["samples"] if s["mission"] == m["index"] and s.get("load1") is not None]
        if ls:
            loads[str(m["index"])] = statistics.mean(ls)
    data["load_per_mission"] = loads
    data["repetition"] = repetition(missions, data.get("reference", ""))
    if missions:
        data["mission_sim_s"] = missions[-1]["sim_end_s"] - missions[0]["sim_start_s"]
        wall = missions[-1]["wall_end_s"] - missions[0]["wall_start_s"]
        data["sim_real_ratio"] = data["mission_sim_s"] / wall if wall > 0 else None
        data.setdefault("wall_s", wall)
    else:
        data.update(mission_sim_s=0.0, sim_real_ratio=None)
        data.setdefault("wall_s", 0.0)
    prof = data.get("profile", [])
    walls = [p["wall"] for p in prof if p["wall"] is not None]
    data["profile_max_gap_wall_s"] = max((b - a for a, b in zip(walls, walls[1:])), default=None)
    at = []
    for m in missions:
        before = [p for p in prof if p["sim_s"] is not None and p["sim_s"] <= m["sim_end_s"] + 1.0]
        if before:
            at.append((f"mission {m['index']} end", before[-1]))
    if prof:
        at.append(("run's last line", prof[-1]))
    data["profile_at"] = at
    data["memory_reading"] = memory_reading(data["nodes"], data["mission_sim_s"] / 60.0)
    data["checks"] = checks(data)
    return data


def figure(data: dict, out: pathlib.Path) -> None:
    """Per node against sim time: RSS (MB), its change from the end of the first mission on (kB,
    where growth after the warm-up shows) and CPU % of one core; the missions' starts marked."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_m, ax_d, ax_c) = plt.subplots(3, 1, figsize=(10, 10), sharex=True)
    t0 = data["missions"][0]["sim_start_s"] if data["missions"] else 0.0
    for node in LONG_LIVED:
        ser = node_series(data["samples"], node)
        if not ser:
            continue
        x = [(p["sim_s"] - t0) / 60.0 for p in ser]
        line, = ax_m.plot(x, [p["rss_kb"] / 1024.0 for p in ser], label=node, lw=1.2)
        m1 = [p for p in ser if p["mission"] == 1]
        if m1:  # after the warm-up: from the first mission's last sample on
            after = [p for p in ser if p["sim_s"] >= m1[-1]["sim_s"]]
            ax_d.plot([(p["sim_s"] - t0) / 60.0 for p in after], [p["rss_kb"] - m1[-1]["rss_kb"] for p in after],
                      label=node, lw=1.2, color=line.get_color())
        cp = cpu_percent(ser)
        ax_c.plot([(c[0] - t0) / 60.0 for c in cp], [c[1] for c in cp], label=node, lw=0.9, color=line.get_color())
    for m in data["missions"]:
        for ax in (ax_m, ax_d, ax_c):
            ax.axvline((m["sim_start_s"] - t0) / 60.0, color="0.8", lw=0.8, zorder=0)
    ax_m.set_ylabel("RSS (MB)")
    ax_m.set_title(f"soak: {len(data['missions'])} lab missions through move_base ({data['machine']})", fontsize=9)
    ax_m.legend(fontsize=8, ncol=3)
    ax_d.set_ylabel("RSS − its value at mission 1's end (kB)")
    ax_c.set_ylabel(f"CPU % of one core (per {data['sample_s']:g} s wall)")
    ax_c.set_xlabel("sim time since the first mission's start (min); grey: a mission starts")
    for ax in (ax_m, ax_d, ax_c):
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def reference_line() -> str:
    """movebase_bench's lab E energy and time, for the scale of the mission-to-mission spread."""
    path = ROOT / "report" / "movebase.json"
    try:
        runs = [r for r in json.loads(path.read_text())["runs"] if r["world"] == WORLD and r["variant"] == VARIANT]
    except (OSError, ValueError, KeyError):
        return ""
    tot = [mb.totals(r) for r in runs if r["sections"]]
    if not tot:
        return ""
    return ("report/movebase.md's lab " + VARIANT + " runs (one launch per mission, noise seeds "
            + ", ".join(str(r["seed"]) for r in runs) + "): "
            + ", ".join(f"{t['energy_j']:.0f} J / {t['time_s']:.1f} s" for t in tot) + ".")


# ----------------------------------------------------------------------------------------------
# The run (ROS)
# ----------------------------------------------------------------------------------------------
class Monitor:
    """The goals move_base is sent, lists and ends, and the simulator's clock on request."""

    def __init__(self, env: dict[str, str]) -> None:
        os.environ.update(env)
        for p in reversed(env.get("PYTHONPATH", "").split(":")):
            if p and p not in sys.path:
                sys.path.insert(0, p)
        import rospy
        from actionlib_msgs.msg import GoalStatusArray
        from move_base_msgs.msg import MoveBaseActionGoal, MoveBaseActionResult

        self.rospy = rospy
        self.lock = threading.Lock()
        self.goals: dict[str, dict] = {}
        self.mission: int | None = None
        # No /clock subscription (disable_rostime): rospy would take every tick (200 Hz of sim time)
        # in Python; the sim time of a sample comes from sgv/get_ground_truth instead.
        rospy.init_node("soak_monitor", anonymous=True, disable_signals=True, disable_rostime=True)
        rospy.Subscriber("/move_base/goal", MoveBaseActionGoal, self._goal, queue_size=50)
        rospy.Subscriber("/move_base/result", MoveBaseActionResult, self._result, queue_size=50)
        rospy.Subscriber("/move_base/status", GoalStatusArray, self._status, queue_size=10)
        from energy_dwa_local_planner.srv import GetGroundTruth
        from std_srvs.srv import Trigger

        self.truth = rospy.ServiceProxy("/sgv/get_ground_truth", GetGroundTruth, persistent=False)
        self.reset = rospy.ServiceProxy("/sgv/reset", Trigger)

    def _entry(self, gid: str) -> dict:
        return self.goals.setdefault(gid, {"sent": False, "listed": False, "state": None, "text": "",
                                           "mission": self.mission})

    def _goal(self, msg) -> None:
        with self.lock:
            g = self._entry(msg.goal_id.id)
            g["sent"] = True
            g["sent_sim_s"] = msg.header.stamp.to_sec()

    def _result(self, msg) -> None:
        with self.lock:
            g = self._entry(msg.status.goal_id.id)
            g["state"] = GOAL_STATES.get(msg.status.status, str(msg.status.status))
            g["text"] = msg.status.text
            g["end_sim_s"] = msg.header.stamp.to_sec()

    def _status(self, msg) -> None:
        with self.lock:
            for st in msg.status_list:
                self._entry(st.goal_id.id)["listed"] = True

    def sim_time(self, tries: int = 3) -> float | None:
        for _ in range(tries):
            try:
                return float(self.truth(reset_peaks=False).sim_time_s)
            except Exception:  # the simulator busy or gone: try again, else the sample has no sim time
                time.sleep(0.2)
        return None

    def wait_truth(self, timeout_s: float) -> bool:
        try:
            self.rospy.wait_for_service("/sgv/get_ground_truth", timeout=timeout_s)
            return True
        except Exception:
            return False


class Sampler(threading.Thread):
    def __init__(self, monitor: Monitor, roots: set[int], period_s: float) -> None:
        super().__init__(daemon=True)
        self.monitor, self.roots, self.period_s = monitor, roots, period_s
        self.samples: list[dict] = []
        self.t0 = time.monotonic()
        self.stop = threading.Event()

    def run(self) -> None:
        while not self.stop.is_set():
            self.take()
            self.stop.wait(self.period_s)

    def take(self) -> None:
        nodes = snapshot(self.roots)
        sim = self.monitor.sim_time()
        try:
            load1 = parse_loadavg(pathlib.Path("/proc/loadavg").read_text())
        except (OSError, ValueError, IndexError):
            load1 = None
        self.samples.append({"wall_s": time.monotonic() - self.t0, "epoch": time.time(), "sim_s": sim,
                             "mission": self.monitor.mission, "load1": load1, "nodes": nodes})


def run(args: argparse.Namespace) -> dict | None:
    tmp = ROOT / ".build" / "soak"
    subprocess.run(["rm", "-rf", str(tmp)], check=False)
    (tmp / "log").mkdir(parents=True)
    env = mb.ros_env(args.port, tmp / "log")
    why = mb.plugin_available(env)
    if why:
        print(f"soak: cannot run: {why}. The soak is of the move_base stack; build against ROS navigation "
              "(make build finds the upstream snapshot or Debian's navigation) and try again.", file=sys.stderr)
        return None
    overrides = tmp / "overrides.yaml"
    mb.write_overrides(overrides, mb.VARIANTS[VARIANT]["overrides"])
    logcfg = tmp / "rosconsole.config"
    logcfg.write_text("log4j.logger.ros=INFO\nlog4j.logger.ros.move_base.move_base=DEBUG\n")
    cmd = ["roslaunch", "-p", str(args.port), PKG, "move_base_sim.launch", f"world:={WORLD}", "planner:=energy",
           "mission:=false", f"seed:={args.seed}", f"noise:={args.noise}", f"realtime_factor:={args.realtime_factor}",
           f"planner_overrides:={overrides}", f"move_base_log_level:={logcfg}"]
    length, n_sections = mb.route_length(WORLD)
    sections = args.sections or n_sections
    # As movebase_bench: mission_node's own section timeouts, at half real time, plus start-up.
    mission_timeout = (4.0 * length / 0.5 + 20.0 * n_sections) / 0.5 + 120.0
    launch_log = open(tmp / "launch.log", "w")
    print(f"soak: {' '.join(cmd)}", flush=True)
    launch = subprocess.Popen(cmd, env=env, stdout=launch_log, stderr=subprocess.STDOUT, start_new_session=True)
    roots = {launch.pid}
    missions: list[dict] = []
    note = ""
    sampler = None
    try:
        import rosgraph

        os.environ.update(env)
        master = rosgraph.Master("/soak")
        until = time.monotonic() + 60
        while not master.is_online() and time.monotonic() < until and launch.poll() is None:
            time.sleep(0.2)
        monitor = Monitor(env)
        if not monitor.wait_truth(60.0):
            print("soak: the simulator's sgv/get_ground_truth never came up (see .build/soak/launch.log)", file=sys.stderr)
            return None
        sampler = Sampler(monitor, roots, args.sample_s)
        sampler.start()
        mission_bin = mb.WS / "devel" / "lib" / PKG / "mission_node"
        sim0 = None
        k = 0
        while launch.poll() is None:
            k += 1
            if k > 1:
                try:
                    ok = monitor.reset()
                    why = "" if ok.success else ok.message
                except Exception as err:  # the simulator gone
                    why = str(err)
                if why:
                    note = f"sgv/reset failed before mission {k}: {why}"
                    break
            stem = tmp / f"mission_{k}"
            mcmd = [str(mission_bin), f"__name:=mission_{k}", f"_world:={WORLD}", f"_variant:={VARIANT}",
                    f"_sections:={args.sections}", f"_report_stem:={stem}",
                    "_planner_namespace:=/move_base/EnergyDWAPlannerROS"]
            start_sim = monitor.sim_time()
            sim0 = start_sim if sim0 is None else sim0
            t_start = time.monotonic()
            monitor.mission = k
            with open(tmp / f"mission_{k}.log", "w") as mlog:
                mp = subprocess.Popen(mcmd, env=env, stdout=mlog, stderr=subprocess.STDOUT, start_new_session=True)
                sampler.roots = roots | {mp.pid}  # a new set: the sampler thread reads it
                failure = ""
                while mp.poll() is None:
                    if launch.poll() is not None or time.monotonic() - t_start > mission_timeout:
                        failure = ("the launch ended during the mission" if launch.poll() is not None
                                   else f"timeout after {mission_timeout:.0f} s of wall time")
                        mb.stop_group(mp, 20)
                        break
                    time.sleep(0.5)
            time.sleep(1.0)  # the last results reach the monitor
            monitor.mission = None
            sampler.roots = roots
            end_sim = monitor.sim_time()
            report_path = pathlib.Path(str(stem) + ".json")
            report = json.loads(report_path.read_text()) if report_path.exists() else None
            if report is None:
                failure = failure or f"mission_node exited with {mp.returncode} and wrote no report"
            rec = mission_record(k, report, sections, mp.returncode, failure,
                                 {"sim_start_s": start_sim, "sim_end_s": end_sim, "wall_start_s": t_start - sampler.t0,
                                  "wall_end_s": time.monotonic() - sampler.t0, "wall_s": time.monotonic() - t_start})
            if rec["sections_recorded"] < sections and not rec["failure"]:
                rec["failure"] = f"only {rec['sections_recorded']} of {sections} sections reported"
            missions.append(rec)
            elapsed = (end_sim or 0.0) - (sim0 or 0.0)
            print(f"soak: mission {k}: {rec['reached']}/{sections} reached, {rec['time_s']:.1f} s, {rec['energy_j']:.0f} J, "
                  f"{rec['collisions']} collisions, {rec['wall_s']:.0f} s wall; {elapsed / 60:.1f} sim min so far"
                  + (f" — {rec['failure']}" if rec["failure"] else ""), flush=True)
            if start_sim is None or end_sim is None:
                note = "the simulator's clock could not be read; stopped."
                break
            if elapsed >= 60.0 * args.minutes:
                break
        else:
            note = f"roslaunch ended (code {launch.returncode}) during the soak."
        time.sleep(2.0)
        sampler.take()  # the last sample, the stack still up
        with monitor.lock:
            goals = {gid: dict(g) for gid, g in monitor.goals.items()}
    finally:
        if sampler:
            sampler.stop.set()
        mb.stop_group(launch, 30)
        launch_log.close()
    return {"world": WORLD, "variant": VARIANT, "seed": args.seed, "noise": args.noise,
            "realtime_factor": args.realtime_factor, "minutes": args.minutes, "sample_s": args.sample_s,
            "sections_per_mission": sections, "command": args.command, "machine": mb.machine(),
            "launch": " ".join(cmd), "note": note, "missions": missions,
            "goals": goal_audit(goals), "goal_records": goals, "samples": sampler.samples if sampler else [],
            "reference": reference_line(), **logs(tmp / "log", missions)}


def write(data: dict, out_dir: pathlib.Path) -> None:
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "soak.json").write_text(json.dumps(data, indent=1))
    (out_dir / "soak.md").write_text(markdown(data))
    try:
        figure(data, out_dir / "soak.png")
    except Exception as err:  # a figure must not lose the measured tables
        print(f"soak: no figure: {err}", file=sys.stderr)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--minutes", type=float, default=float(os.environ.get("SOAK_MIN", "30")),
                    help="sim minutes at least, whole missions (default 30, or $SOAK_MIN)")
    ap.add_argument("--port", type=int, default=int(os.environ.get("SOAK_PORT", "11900")),
                    help="the ROS master port (default 11900, or $SOAK_PORT)")
    ap.add_argument("--sample-s", type=float, default=5.0, help="wall seconds between samples (default 5)")
    ap.add_argument("--seed", type=int, default=1, help="the simulator's noise seed (default 1)")
    ap.add_argument("--noise", default="1", help="sensor noise type as movebase_bench: none, 1, 2, 3, stress (default 1)")
    ap.add_argument("--realtime-factor", type=float, default=2.0, help="cap on the simulation speed (default 2, as movebase_bench)")
    ap.add_argument("--sections", type=int, default=0, help="the first N attempts of each mission (default 0 = all six; "
                    "fewer only for a quick try, not a soak)")
    ap.add_argument("--out-dir", type=pathlib.Path, default=ROOT / "report")
    ap.add_argument("--from-json", type=pathlib.Path, default=None, help="write the report again from a soak.json")
    ap.add_argument("--log-dir", type=pathlib.Path, default=None,
                    help="with --from-json: read the run's logs again from here (its .build/soak/log, while it is there)")
    args = ap.parse_args(argv)
    if args.from_json:
        raw = json.loads(args.from_json.read_text())
        if args.log_dir:
            if not args.log_dir.is_dir():
                ap.error(f"--log-dir = {args.log_dir}: expected the directory of the run's ROS logs (.build/soak/log)")
            raw.update(logs(args.log_dir, raw["missions"]))
        data = assemble(raw)
        write(data, args.out_dir)
        print(markdown(data))
        return 0 if all(c["ok"] for c in data["checks"]) else 1
    if not (args.minutes > 0 and math.isfinite(args.minutes)):
        ap.error(f"--minutes = {args.minutes}: expected a finite number of sim minutes > 0")
    if not (args.sample_s > 0 and math.isfinite(args.sample_s)):
        ap.error(f"--sample-s = {args.sample_s}: expected a finite number of seconds > 0")
    _, n_sections = mb.route_length(WORLD)
    if not 0 <= args.sections <= n_sections:
        ap.error(f"--sections = {args.sections}: expected 0 (all) .. {n_sections}")
    args.command = (f"make soak SOAK_MIN={args.minutes:g} SOAK_PORT={args.port}" if os.environ.get("SOAK_FROM_MAKE")
                    else "scripts/soak.py " + " ".join(sys.argv[1:] if argv is None else argv)).strip()
    t0 = time.monotonic()
    raw = run(args)
    if raw is None:
        return 2
    raw["total_wall_s"] = time.monotonic() - t0
    data = assemble(raw)
    write(data, args.out_dir)
    print(markdown(data))
    return 0 if all(c["ok"] for c in data["checks"]) else 1


if __name__ == "__main__":
    sys.exit(main())
