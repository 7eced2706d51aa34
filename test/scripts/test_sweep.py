#!/usr/bin/python3
"""scripts/sweep.py: its selection rule on fixed numbers, a tiny sweep of the real tool on the
corridor world (mission_bench built), its input checks, and the shipped energy_scale in step with
report/sweep.json. Run by `make test` through rosunit (JUnit XML beside the gtests)."""
from __future__ import annotations

import json
import math
import pathlib
import subprocess
import sys
import tempfile
import unittest

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts"))
import sweep  # noqa: E402

WORLDS = ["warehouse", "lab"]


def entry(runs: dict[int, tuple[float, float]], unclean: int = 0) -> dict:
    """A summary entry of one point in one world from {seed: (energy J, time s)} of its clean runs."""
    e = [v[0] for v in runs.values()]
    t = [v[1] for v in runs.values()]
    em, esd = sweep.mean_sd(e)
    tm, tsd = sweep.mean_sd(t)
    return {"runs": len(runs) + unclean, "clean": len(runs), "seeds": {str(k): [v[0], v[1], 1.0] for k, v in runs.items()},
            "energy_j": em, "energy_sd": esd, "time_s": tm, "time_sd": tsd, "distance_m": 1.0}


def fixed_summary() -> dict:
    """E0 shipped: 1000 J / 100 s in the warehouse, 3000 J / 300 s in the lab (seeds 1, 2)."""
    ref = {"warehouse": entry({1: (1000, 100), 2: (1000, 100)}), "lab": entry({1: (3000, 300), 2: (3000, 300)})}

    def scaled(e: float, t: float, lab_e: float | None = None) -> dict:
        le = e if lab_e is None else lab_e
        return {"warehouse": entry({1: (1000 * e, 100 * t), 2: (1000 * e, 100 * t)}),
                "lab": entry({1: (3000 * le, 300 * t), 2: (3000 * le, 300 * t)})}

    return {sweep.REFERENCE: ref, "E δ=0": scaled(1.0, 1.0), "E δ=1": scaled(0.95, 0.97),
            "E δ=3": scaled(0.92, 0.96), "E δ=5": scaled(0.90, 0.99, lab_e=0.91),
            "E δ=8": scaled(0.85, 1.02)}  # δ=8: least energy but slower than E0


DELTAS = {"E δ=0": 0.0, "E δ=1": 1.0, "E δ=3": 3.0, "E δ=5": 5.0, "E δ=8": 8.0}


class SelectionRule(unittest.TestCase):
    def test_least_energy_among_those_no_slower_than_e0(self) -> None:
        c = sweep.select(fixed_summary(), DELTAS, WORLDS, tie_pct=0.3)
        self.assertEqual(c["pick"], "E δ=5")
        self.assertEqual(c["energy_scale"], 5.0)
        self.assertAlmostEqual(c["candidates"]["E δ=5"]["score"], (0.90 + 0.91) / 2)  # each world counts the same
        self.assertAlmostEqual(c["candidates"]["E δ=5"]["time_ratio"], 0.99)
        self.assertFalse(c["candidates"]["E δ=8"]["eligible"])
        self.assertIn("slower than E0 shipped", c["candidates"]["E δ=8"]["why"])
        self.assertTrue(c["candidates"]["E δ=0"]["eligible"])  # equal time is "no worse"

    def test_a_run_not_clean_makes_a_point_ineligible(self) -> None:
        s = fixed_summary()
        s["E δ=5"]["lab"] = entry({1: (2700, 290)}, unclean=1)
        c = sweep.select(s, DELTAS, WORLDS, tie_pct=0.3)
        self.assertFalse(c["candidates"]["E δ=5"]["eligible"])
        self.assertIn("lab: 1 of 2 runs not clean", c["candidates"]["E δ=5"]["why"])
        self.assertEqual(c["pick"], "E δ=3")

    def test_a_tie_goes_to_the_smallest_energy_scale(self) -> None:
        c = sweep.select(fixed_summary(), DELTAS, WORLDS, tie_pct=2.0)  # δ=3 (0.92) within 2 % of δ=5 (0.905), δ=1 not
        self.assertEqual(c["best"], "E δ=5")
        self.assertEqual(c["tied"], ["E δ=3", "E δ=5"])
        self.assertEqual(c["pick"], "E δ=3")
        self.assertEqual(sweep.select(fixed_summary(), DELTAS, WORLDS, tie_pct=0.0)["pick"], "E δ=5")

    def test_paired_by_seed(self) -> None:
        s = fixed_summary()
        # Seed 2 is the dear one for both: paired, the point is 10 % below E0 on each seed.
        s[sweep.REFERENCE]["warehouse"] = entry({1: (1000, 100), 2: (2000, 100)})
        s["E δ=1"]["warehouse"] = entry({1: (900, 97), 2: (1800, 97)})
        e, se = sweep.relative(s["E δ=1"], s[sweep.REFERENCE], "warehouse", 0)
        self.assertAlmostEqual(e, 0.9)
        self.assertAlmostEqual(se, 0.0)

    def test_nothing_eligible_picks_nothing(self) -> None:
        s = fixed_summary()
        for name in DELTAS:
            s[name]["warehouse"]["time_s"] = 150.0
        c = sweep.select(s, DELTAS, WORLDS)
        self.assertIsNone(c["pick"])
        self.assertIsNone(c["energy_scale"])

    def test_input_checks_name_the_option(self) -> None:
        with self.assertRaisesRegex(ValueError, "--energy-scales: '-1': expected a finite value >= 0"):
            sweep.parse_scales("0,-1")
        with self.assertRaisesRegex(ValueError, "--energy-scales: 'x' is not a number"):
            sweep.parse_scales("x")
        with self.assertRaisesRegex(ValueError, "no worlds/nowhere/scenario.yaml"):
            sweep.parse_worlds("nowhere:2")
        with self.assertRaisesRegex(ValueError, "expected at least 1 seed"):
            sweep.parse_worlds("corridor:0")
        with self.assertRaisesRegex(ValueError, "--e0: unknown setting 'fast'"):
            sweep.e0_point("fast")
        self.assertEqual(sweep.parse_worlds("warehouse:2,lab"), {"warehouse": 2, "lab": 1})


class TinySweep(unittest.TestCase):
    """The real tool: E at δ 0 and 3 and E0 at the shipped weights and path_distance_bias 16 on the
    corridor (one 14 m section), one seed."""

    @classmethod
    def setUpClass(cls) -> None:
        cls.tmp = tempfile.TemporaryDirectory(prefix="test_sweep_")
        out = pathlib.Path(cls.tmp.name)
        cls.done = subprocess.run(
            [sys.executable, str(ROOT / "scripts" / "sweep.py"), "--worlds", "corridor:1", "--energy-scales", "0,3",
             "--e0", "shipped,pdist16", "--run-zero", "-j", "1", "--out-dir", str(out), "--work-dir", str(out / "work")],
            capture_output=True, text=True, timeout=600)
        cls.out = out
        path = out / "sweep.json"
        cls.data = json.loads(path.read_text()) if path.exists() else None

    @classmethod
    def tearDownClass(cls) -> None:
        cls.tmp.cleanup()

    def test_it_ran_every_point_and_wrote_the_report(self) -> None:
        self.assertEqual(self.done.returncode, 0, self.done.stderr[-2000:])
        self.assertIsNotNone(self.data)
        self.assertEqual(len(self.data["records"]), 4)
        self.assertIn("[4/4] corridor", self.done.stdout)  # progress lines
        md = (self.out / "sweep.md").read_text()
        self.assertIn("## The rule", md)
        self.assertGreater((self.out / "sweep_energy_time.png").stat().st_size, 10_000)

    def test_every_run_drives_the_corridor_clean(self) -> None:
        for r in self.data["records"]:
            self.assertTrue(sweep.clean(r), r)
            self.assertGreater(sweep.total(r, "energy_j"), 500.0)

    def test_the_e0_weight_reaches_mission_bench_and_changes_the_run(self) -> None:
        by = {r["point"]: r for r in self.data["records"]}
        self.assertEqual(by["E0 pdist16"]["planner_overrides"], ["path_distance_bias=16"])
        self.assertEqual(by["E0 shipped"]["planner_overrides"], [])
        self.assertNotEqual(sweep.total(by["E0 pdist16"], "energy_j"), sweep.total(by["E0 shipped"], "energy_j"))

    def test_energy_scale_zero_is_the_general_dwa_run_for_run(self) -> None:
        s = self.data["summary"]
        self.assertEqual(s["E δ=0"]["corridor"]["seeds"], s["E0 shipped"]["corridor"]["seeds"])

    def test_the_pick_follows_the_rule_on_the_reported_numbers(self) -> None:
        again = sweep.select(self.data["summary"], {"E δ=0": 0.0, "E δ=3": 3.0}, ["corridor"])
        self.assertEqual(self.data["choice"]["pick"], again["pick"])
        self.assertTrue(math.isfinite(again["candidates"]["E δ=3"]["score"]))

    def test_mission_bench_refuses_a_bad_param_naming_it(self) -> None:
        for arg, text in (("path_bias=3", "--param: path_bias = unknown field"),
                          ("path_distance_bias=-2", "--param: path_distance_bias = -2: expected a finite value >= 0"),
                          ("energy_scale=2", "--param = 'energy_scale=2': expected a parameter other than energy_scale")):
            done = subprocess.run([str(sweep.MISSION_BENCH), "--world", "corridor", "--param", arg, "--out-dir", self.tmp.name],
                                  capture_output=True, text=True, timeout=60)
            self.assertNotEqual(done.returncode, 0, arg)
            self.assertIn(text, done.stderr + done.stdout)


class ShippedDefault(unittest.TestCase):
    def test_config_ships_the_energy_scale_report_sweep_picked(self) -> None:
        data = json.loads((ROOT / "report" / "sweep.json").read_text())
        picked = data["choice"]["energy_scale"]
        self.assertIsNotNone(picked, "report/sweep.json picked nothing")
        self.assertEqual(sweep.shipped_energy_scale(), picked)
        for path, text in (("config/planner.yaml", "Chosen by scripts/sweep.py (report/sweep.md)"),
                           ("config/move_base_energy_dwa.yaml", "chosen by scripts/sweep.py (report/sweep.md)"),
                           ("README.md", "Chosen by `scripts/sweep.py` (`report/sweep.md`)")):
            self.assertTrue(text in (ROOT / path).read_text(), f"{path} does not say '{text}'")


if __name__ == "__main__":
    import rosunit

    # Every TestCase of this file; JUnit XML where --gtest_output=xml:PATH says (CMakeLists.txt).
    rosunit.unitrun("energy_dwa_local_planner", "test_sweep", "__main__", sysargs=sys.argv)
