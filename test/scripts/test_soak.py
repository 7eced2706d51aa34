#!/usr/bin/python3
"""scripts/soak.py's pure parts (issue 16, item 5): /proc parsing on a fake /proc tree, the node a
command line runs, the growth slope and CPU figures from samples, the goal audit, the checks that
say nothing was lost, the plugin's profile lines, and the report assembled from a recorded run
(and report/soak.md in step with report/soak.json). Needs no ROS navigation and no ROS master.
Run by `make test` through rosunit (JUnit XML beside the gtests)."""
from __future__ import annotations

import json
import pathlib
import sys
import tempfile
import unittest

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts"))
import soak  # noqa: E402

STAT = "4242 (move base (x)) S 100 4200 4200 0 -1 4194560 500 0 0 0 250 50 3 1 20 0 12 0 9000 100000 2000"
STATUS = "Name:\tmove_base\nState:\tS (sleeping)\nVmHWM:\t  61234 kB\nVmRSS:\t  60000 kB\nThreads:\t12\n"
PROFILE = ("\x1b[0m[ INFO] [1797712800.237032216, 60.730000000]: EnergyDWAPlannerROS: cycle stages over 1182 cycles "
           "(median/p99 ms): plugin cycle 4.168/13.217, costmap copy 0.446/2.067, critic obstacle 1.675/5.415\x1b[0m")


def recorded(missions: int = 3, grow_kb_per_min: float = 60.0, lost_section: bool = False, unended: bool = False) -> dict:
    """A soak run's record as run() returns it: samples every 10 s wall of 20 s sim (sim/real 2),
    move_base's RSS growing grow_kb_per_min per sim minute and using 0.5 s CPU per wall second,
    missions of 300 s sim, each of 2 sections of 1000 J."""
    samples, ms = [], []
    sim_per_mission = 300.0
    for k in range(1, missions + 1):
        s0 = 10.0 + (k - 1) * (sim_per_mission + 10.0)
        secs = [{"section": f"attempt{i}", "time_s": 150.0, "distance_m": 55.0, "energy_j": 1000.0 + k, "collisions": 0,
                 "success": True, "reason": "", "est_mass_kg": 150.0, "total_mass_kg": 151.0} for i in (1, 2)]
        if lost_section and k == missions:
            secs = secs[:1]
        report = {"runs": [{"sections": secs}]}
        ms.append(soak.mission_record(k, report, 2, 0, "", {"sim_start_s": s0, "sim_end_s": s0 + sim_per_mission,
                                                            "wall_start_s": s0 / 2, "wall_end_s": (s0 + sim_per_mission) / 2,
                                                            "wall_s": sim_per_mission / 2}))
    end_sim = ms[-1]["sim_end_s"] + 10.0
    t = 0.0
    while t <= end_sim:
        mission = next((m["index"] for m in ms if m["sim_start_s"] <= t <= m["sim_end_s"]), None)
        samples.append({"wall_s": t / 2, "epoch": 1e9 + t / 2, "sim_s": t, "mission": mission, "nodes": {
            "move_base": {"pid": 7, "rss_kb": 50000 + grow_kb_per_min * t / 60.0, "hwm_kb": 60000, "threads": 12,
                          "cpu_s": 0.5 * t / 2},
            "sim_node": {"pid": 8, "rss_kb": 30000, "hwm_kb": 30000, "threads": 5, "cpu_s": 0.25 * t / 2}}})
        t += 20.0
    goals = {"a": {"sent": True, "state": "PREEMPTED", "mission": 1}, "b": {"sent": True, "state": "SUCCEEDED", "mission": 1},
             "c": {"sent": False, "listed": True, "state": "SUCCEEDED", "mission": 2}}
    if unended:
        goals["d"] = {"sent": True, "state": None, "mission": 3}
    return {"world": "lab", "variant": "E", "seed": 1, "noise": "1", "realtime_factor": 2.0, "minutes": missions * 5.0,
            "sample_s": 10.0, "sections_per_mission": 2, "command": "make soak SOAK_MIN=15 SOAK_PORT=11900",
            "machine": "test cpu, 2 cores", "launch": "roslaunch ...", "note": "", "died": [], "missions": ms,
            "goals": soak.goal_audit(goals), "goal_records": goals, "samples": samples,
            "profile": soak.profile_lines(PROFILE), "cycle": {"n": 0}, "missed_rate_warnings": 0, "reference": ""}


class Proc(unittest.TestCase):
    def test_stat_fields_after_a_command_name_with_spaces_and_parentheses(self) -> None:
        st = soak.parse_stat(STAT, clk_tck=100)
        self.assertEqual(st["state"], "S")
        self.assertEqual(st["ppid"], 100)
        self.assertAlmostEqual(st["cpu_s"], 3.0)  # (250 + 50) ticks

    def test_status_rss_hwm_threads_and_a_zombie(self) -> None:
        self.assertEqual(soak.parse_status(STATUS), {"rss_kb": 60000, "hwm_kb": 61234, "threads": 12})
        self.assertEqual(soak.parse_status("Name:\tx\nState:\tZ (zombie)\nThreads:\t1\n"),
                         {"rss_kb": 0, "hwm_kb": 0, "threads": 1})

    def test_loadavg(self) -> None:
        self.assertAlmostEqual(soak.parse_loadavg("3.32 5.17 4.74 6/154 22282\n"), 3.32)

    def test_node_name_from_the_command_line(self) -> None:
        self.assertEqual(soak.node_name(["/x/move_base", "__name:=move_base", "__log:=/l"]), "move_base")
        self.assertEqual(soak.node_name(["/x/mission_node", "__name:=mission_3", "_world:=lab"]), "mission_node")
        self.assertEqual(soak.node_name(["/usr/bin/python3", "/usr/bin/rosmaster", "--core", "-p", "11900"]), "rosmaster")
        self.assertEqual(soak.node_name(["/usr/bin/python3", "/usr/bin/roslaunch", "-p", "11900"]), "roslaunch")
        self.assertIsNone(soak.node_name(["/bin/sh", "-c", "true"]))

    def test_snapshot_of_a_fake_proc_takes_the_tree_under_the_roots(self) -> None:
        with tempfile.TemporaryDirectory() as d:
            root = pathlib.Path(d)
            for pid, ppid, argv in ((100, 1, ["/usr/bin/python3", "/usr/bin/roslaunch", "-p", "11900"]),
                                    (4242, 100, ["/x/move_base", "__name:=move_base"]),
                                    (4243, 100, ["/usr/bin/python3", "/usr/bin/rosmaster", "--core"]),
                                    (4250, 4243, ["/bin/sh", "-c", "x"]),  # a grandchild
                                    (5000, 1, ["/x/sim_node", "__name:=sim_node"])):  # not under the root
                p = root / str(pid)
                p.mkdir()
                (p / "stat").write_text(STAT.replace("S 100 ", f"S {ppid} ", 1))
                (p / "status").write_text(STATUS)
                (p / "cmdline").write_bytes("\0".join(argv).encode() + b"\0")
            (root / "self").mkdir()
            (root / "4244").mkdir()  # ended while read: no files
            snap = soak.snapshot({100}, root, clk_tck=100)
        self.assertEqual(sorted(snap), ["move_base", "other", "roslaunch", "rosmaster"])
        self.assertEqual(snap["other"]["pid"], 4250)
        self.assertEqual(snap["move_base"], {"pid": 4242, "cpu_s": 3.0, "rss_kb": 60000, "hwm_kb": 61234, "threads": 12})


class Figures(unittest.TestCase):
    def test_slope(self) -> None:
        self.assertAlmostEqual(soak.fit_slope([0, 1, 2, 3], [10, 12, 14, 16]), 2.0)
        self.assertIsNone(soak.fit_slope([0, 1], [0, 1]))
        self.assertIsNone(soak.fit_slope([1, 1, 1], [0, 1, 2]))

    def test_node_figures_find_the_growth_and_the_cpu(self) -> None:
        data = soak.assemble(recorded(grow_kb_per_min=60.0))
        mb, sim = data["nodes"]["move_base"], data["nodes"]["sim_node"]
        self.assertAlmostEqual(mb["slope_kb_per_sim_min"], 60.0, places=6)
        self.assertAlmostEqual(mb["slope_steady_kb_per_sim_min"], 60.0, places=6)
        self.assertGreater(mb["rss_last_mission_kb"], mb["rss_first_mission_kb"])
        self.assertAlmostEqual(mb["cpu_s_per_sim_s"], 0.25)  # 0.5 s CPU per wall s at sim/real 2
        self.assertAlmostEqual(mb["cpu_percent_mean"], 50.0)
        self.assertAlmostEqual(sim["slope_kb_per_sim_min"], 0.0)
        self.assertEqual(mb["pids"], [7])
        self.assertAlmostEqual(data["sim_real_ratio"], 2.0)
        self.assertIn("move_base +", data["memory_reading"])
        cp = soak.cpu_percent(soak.node_series(data["samples"], "move_base"))
        self.assertTrue(all(abs(c - 50.0) < 1e-9 for _, c in cp))

    def test_a_restarted_node_has_no_cpu_figure_across_pids(self) -> None:
        raw = recorded()
        for s in raw["samples"][len(raw["samples"]) // 2:]:
            s["nodes"]["sim_node"]["pid"] = 9
        n = soak.assemble(raw)["nodes"]["sim_node"]
        self.assertEqual(n["pids"], [8, 9])
        self.assertIsNone(n["cpu_s_per_sim_s"])


class NothingLost(unittest.TestCase):
    def test_a_clean_run_passes_every_check(self) -> None:
        data = soak.assemble(recorded())
        self.assertTrue(all(c["ok"] for c in data["checks"]), data["checks"])
        self.assertEqual(data["goals"]["goals"], 3)
        self.assertEqual(data["goals"]["result_only"], 1)
        self.assertEqual(data["goals"]["by_state"], {"PREEMPTED": 1, "SUCCEEDED": 2})
        rep = data["repetition"]
        self.assertEqual(rep["n"], 3)
        self.assertAlmostEqual(rep["energy_mean"], 2004.0)
        self.assertAlmostEqual(rep["energy_first"], 2002.0)
        self.assertAlmostEqual(rep["energy_last"], 2006.0)
        self.assertAlmostEqual(rep["energy_sd"], 2.0)

    def test_a_goal_without_an_end_state_fails(self) -> None:
        data = soak.assemble(recorded(unended=True))
        c = next(c for c in data["checks"] if c["check"] == "every goal sent has an end state")
        self.assertFalse(c["ok"])
        self.assertIn("3/4 ended", c["detail"])
        self.assertIn("no end state: d", c["detail"])

    def test_a_section_missing_from_the_report_fails(self) -> None:
        data = soak.assemble(recorded(lost_section=True))
        c = next(c for c in data["checks"] if c["check"] == "every section sent is recorded with its energy")
        self.assertFalse(c["ok"])
        self.assertEqual(c["detail"], "5/6 recorded")
        self.assertEqual(data["repetition"]["n"], 2)  # the short mission is not a clean repetition

    def test_a_section_without_energy_fails(self) -> None:
        raw = recorded()
        raw["missions"][1] = soak.mission_record(2, {"runs": [{"sections": [
            dict(s, energy_j=float("nan") if s["section"] == "attempt2" else s["energy_j"])
            for s in raw["missions"][1]["sections"]]}]}, 2, 0, "", {k: raw["missions"][1][k] for k in
                                                                     ("sim_start_s", "sim_end_s", "wall_start_s", "wall_end_s", "wall_s")})
        c = next(c for c in soak.assemble(raw)["checks"] if c["check"].startswith("every section sent"))
        self.assertFalse(c["ok"])
        self.assertIn("no energy: mission 2 attempt2", c["detail"])

    def test_too_few_sim_minutes_and_a_dead_node_fail(self) -> None:
        raw = recorded()
        raw["minutes"] = 30.0
        raw["died"] = ["move_base died (exit code -11)"]
        bad = {c["check"] for c in soak.assemble(raw)["checks"] if not c["ok"]}
        self.assertEqual(bad, {"at least 30 sim minutes", "no node of the launch died"})


class Report(unittest.TestCase):
    def test_profile_line_with_its_stamps(self) -> None:
        p = soak.profile_lines("noise\n" + PROFILE + "\n")
        self.assertEqual(len(p), 1)
        self.assertEqual(p[0]["cycles"], 1182)
        self.assertAlmostEqual(p[0]["sim_s"], 60.73)
        self.assertAlmostEqual(p[0]["plugin_median_ms"], 4.168)
        self.assertAlmostEqual(p[0]["plugin_p99_ms"], 13.217)
        self.assertEqual([s["stage"] for s in p[0]["stages"]], ["plugin cycle", "costmap copy", "critic obstacle"])

    def test_cycle_times_per_mission_by_their_sim_stamps(self) -> None:
        log = "\n".join(f"\x1b[32m[DEBUG] [1797712770.5, {t:.6f}]: Full control cycle time: {c}\x1b[0m"
                        for t, c in ((5.0, 0.001), (12.0, 0.004), (15.0, 0.006), (20.0, 0.100), (31.0, 0.002)))
        per = soak.cycles_by_mission(log, [{"index": 1, "sim_start_s": 10.0, "sim_end_s": 20.0},
                                           {"index": 2, "sim_start_s": 30.0, "sim_end_s": 40.0}])
        self.assertEqual([p["n"] for p in per], [3, 1])
        self.assertAlmostEqual(per[0]["median_ms"], 6.0)
        self.assertAlmostEqual(per[0]["max_ms"], 100.0)
        self.assertAlmostEqual(per[0]["over_period_share"], 1 / 3)

    def test_machine_load_per_mission_in_the_missions_table(self) -> None:
        raw = recorded()
        for smp in raw["samples"]:
            smp["load1"] = 1.5 if smp["mission"] == 2 else None
        data = soak.assemble(raw)
        self.assertEqual(data["load_per_mission"], {"2": 1.5})
        md = soak.markdown(data)
        self.assertIn("| 6.0/6.0 | – |", soak.markdown(dict(data, cycle_per_mission=[
            {"mission": 1, "n": 1, "median_ms": 6.0, "p99_ms": 6.0}])))
        self.assertIn("| 2/2 | – | 1.50 |", md)

    def test_report_from_a_recorded_run_round_trips_through_from_json(self) -> None:
        data = soak.assemble(recorded())
        md = soak.markdown(data)
        for text in ("| every goal sent has an end state | ok | 3/3 ended (1 preempted, 2 succeeded) |",
                     "| every section sent is recorded with its energy | ok | 6/6 recorded |",
                     "| move_base | 48.8 |", "make soak SOAK_MIN=15 SOAK_PORT=11900", "sim/real 2.00"):
            self.assertIn(text, md)
        with tempfile.TemporaryDirectory() as d:
            rec = pathlib.Path(d) / "rec.json"
            rec.write_text(json.dumps(recorded()))
            self.assertEqual(soak.main(["--from-json", str(rec), "--out-dir", d]), 0)
            self.assertEqual((pathlib.Path(d) / "soak.md").read_text(), md)
            self.assertGreater((pathlib.Path(d) / "soak.png").stat().st_size, 10000)

    def test_a_failed_check_makes_the_exit_code_1(self) -> None:
        with tempfile.TemporaryDirectory() as d:
            rec = pathlib.Path(d) / "rec.json"
            rec.write_text(json.dumps(recorded(unended=True)))
            self.assertEqual(soak.main(["--from-json", str(rec), "--out-dir", d]), 1)
            self.assertIn("**FAILED**", (pathlib.Path(d) / "soak.md").read_text())

    def test_bad_arguments_are_refused_naming_them(self) -> None:
        for argv in (["--minutes", "0"], ["--minutes", "nan"], ["--sample-s", "-1"], ["--sections", "7"]):
            with self.assertRaises(SystemExit) as cm:
                soak.main(argv)
            self.assertEqual(cm.exception.code, 2, argv)

    def test_the_committed_report_is_its_record_rendered(self) -> None:
        path = ROOT / "report" / "soak.json"
        if not path.exists():
            self.skipTest("no report/soak.json yet (make soak writes it)")
        data = soak.assemble(json.loads(path.read_text()))
        self.assertEqual(soak.markdown(data), (ROOT / "report" / "soak.md").read_text())


if __name__ == "__main__":
    import rosunit

    # Every TestCase of this file; JUnit XML where --gtest_output=xml:PATH says (CMakeLists.txt).
    rosunit.unitrun("energy_dwa_local_planner", "test_soak", "__main__", sysargs=sys.argv)
