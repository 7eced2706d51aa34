#!/usr/bin/python3
"""The benchmarks' -j (issue 15, item 4): mission_bench and load_worth give the same JSON records
and trace with -j 1 and -j 2 (the wall times apart), and scripts/run_table1.py's job runner runs
every job, in parallel, reporting a failed one by name. Needs the tools built (no ROS navigation,
no master). Run by `make test` through rosunit (JUnit XML beside the gtests)."""
from __future__ import annotations

import json
import pathlib
import re
import subprocess
import sys
import tempfile
import time
import unittest

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = ROOT / ".build/ws/devel/lib/energy_dwa_local_planner"
sys.path.insert(0, str(ROOT / "scripts"))
import run_table1  # noqa: E402

# The fields that are measurements of this run's machine time, not of the runs' results.
TIMING = re.compile(r'^\s*"(wall_s|planner_cycle_median_ms|jobs|machine)": .*$\n', re.M)


def without_timing(text: str) -> str:
    return TIMING.sub("", text)


def tool(args: list[str]) -> subprocess.CompletedProcess:
    return subprocess.run(args, capture_output=True, text=True, timeout=900)


class MissionBenchJobs(unittest.TestCase):
    """The corridor, E0 and E, 2 repetitions: 4 runs, one child process each."""

    def test_the_same_report_with_one_and_two_jobs(self) -> None:
        with tempfile.TemporaryDirectory() as tmp:
            out = {}
            for jobs in (1, 2):
                d = pathlib.Path(tmp) / f"j{jobs}"
                d.mkdir()
                r = tool([str(BIN / "mission_bench"), "--world", "corridor", "--variants", "E0,E", "--repeat", "2",
                          "-j", str(jobs), "--out-dir", str(d)])
                self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
                out[jobs] = (d / "mission_corridor.json").read_text(), (d / "mission_corridor_trace.csv").read_text(), r
            (j1, t1, r1), (j2, t2, r2) = out[1], out[2]
            data = json.loads(j1)
            self.assertEqual([(x["variant"], x["seed"]) for x in data["runs"]], [("E0", 1), ("E0", 2), ("E", 1), ("E", 2)])
            self.assertTrue(all(s["success"] for x in data["runs"] for s in x["sections"]), j1)
            self.assertEqual((data["jobs"], json.loads(j2)["jobs"]), (1, 2))
            self.assertIn("hardware threads", data["machine"])
            self.assertEqual(without_timing(j1), without_timing(j2))  # byte for byte but the wall times
            self.assertNotEqual(without_timing(j1), j1)  # (the timing fields were there to drop)
            self.assertEqual(t1, t2)
            self.assertGreater(len(t1.splitlines()), 100)
            # The summary lines in the same order; the progress lines of -j 2 prefixed per run.
            summary = [re.sub(r"[\d.]+ s wall, planner [\d.]+ ms median", "", line) for line in r1.stdout.splitlines()[:-1]]
            self.assertEqual(summary, [re.sub(r"[\d.]+ s wall, planner [\d.]+ ms median", "", line)
                                       for line in r2.stdout.splitlines()[:-1]])
            self.assertEqual(len(summary), 4)
            self.assertIn("E0, repetition 1/2", r1.stderr.splitlines())
            self.assertIn("[E rep 2] E, repetition 2/2", r2.stderr.splitlines())


class LoadWorthJobs(unittest.TestCase):
    """Two small cases: a centred 50 kg box in the obstacle world and in the corridor, E, one seed."""

    def test_the_same_report_with_one_and_two_jobs(self) -> None:
        with tempfile.TemporaryDirectory() as tmp:
            text = {}
            for jobs in (1, 2):
                d = pathlib.Path(tmp) / f"j{jobs}"
                d.mkdir()
                r = tool([str(BIN / "load_worth"), "--families", "mass", "--masses", "50", "--variants", "E",
                          "--repeat", "1", "-j", str(jobs), "--out-dir", str(d), "--work-dir", str(d / "work")])
                self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
                text[jobs] = (d / "load_worth.json").read_text()
                if jobs == 2:
                    self.assertTrue(any(line.startswith("[mass_corridor_050kg] [case 2/2]") for line in r.stderr.splitlines()),
                                    r.stderr)
            data = json.loads(text[1])
            self.assertEqual([c["id"] for c in data["cases"]], ["mass_obstacle_050kg", "mass_corridor_050kg"])
            self.assertEqual([len(c["runs"]) for c in data["cases"]], [1, 1])
            self.assertEqual(without_timing(text[1]), without_timing(text[2]))


class RunTable1Jobs(unittest.TestCase):
    """run_table1.run_parallel: every job runs, its output in its log, several at once."""

    def jobs(self, d: pathlib.Path, fail: int | None = None) -> list[tuple[str, list[str], pathlib.Path]]:
        out = []
        for i in range(4):
            script = f"import time; time.sleep(1.0); print('job {i}'); open('{d}/out{i}', 'w').write('{i * i}')"
            if i == fail:
                script = "import sys; sys.exit(3)"
            out.append((f"job{i}", [sys.executable, "-c", script], d / f"job{i}.log"))
        return out

    def test_the_same_files_with_one_and_four_workers(self) -> None:
        with tempfile.TemporaryDirectory() as tmp:
            files = {}
            for workers in (1, 4):
                d = pathlib.Path(tmp) / str(workers)
                d.mkdir()
                t0 = time.time()
                run_table1.run_parallel(self.jobs(d), workers, t0)
                files[workers] = {p.name: p.read_text() for p in sorted(d.iterdir())}
                if workers == 4:
                    self.assertLess(time.time() - t0, 3.5)  # four 1 s sleeps at once, not one after another (4 s)
            self.assertEqual(files[1], files[4])
            self.assertEqual(files[1]["out3"], "9")
            self.assertEqual(files[1]["job2.log"], "job 2\n")

    def test_a_failed_job_is_named_and_the_others_still_run(self) -> None:
        with tempfile.TemporaryDirectory() as tmp:
            d = pathlib.Path(tmp)
            with self.assertRaises(SystemExit) as e:
                run_table1.run_parallel(self.jobs(d, fail=1), 2, time.time())
            self.assertIn("1 of 4 job(s) failed: job1 (3;", str(e.exception.code))
            self.assertEqual(sorted(p.name for p in d.glob("out*")), ["out0", "out2", "out3"])


class RunTable1Probe(unittest.TestCase):
    """run_table1.make_probe, the install's dataset probe (models/README.md): the first episodes of a
    dataset regenerated by make_dataset with the dataset's source, noise and seed, checked against
    the dataset's first rows; data the tool does not regenerate stops the install."""

    def make(self, out: pathlib.Path, samples: int, *extra: str) -> pathlib.Path:
        r = tool([str(BIN / "make_dataset"), "--source", "sim", "--samples", str(samples), "--noise", "1", "--seed", "3",
                  "-j", "1", "--quiet", "--out", str(out), *extra])
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        return out.parent / f"{out.name}_noise1.json"

    def test_the_first_episodes_regenerate_and_other_data_is_refused(self) -> None:
        with tempfile.TemporaryDirectory() as tmp:
            d = pathlib.Path(tmp)
            sidecar = self.make(d / "data", 4000)  # episodes of 10-30 s at 50 Hz: at least 3
            meta = json.loads(sidecar.read_text())
            record = run_table1.make_probe(BIN / "make_dataset", sidecar, 2, d / "probe")
            self.assertEqual(record["dataset_sha256"], meta["sha256"])
            self.assertEqual(record["episodes"], 2)
            self.assertLess(record["samples"], meta["samples"])
            self.assertEqual(record["command"], f"make_dataset --source sim --samples {record['samples']} --noise 1 --seed 3")
            probe = json.loads((d / "probe" / "probe_noise1.json").read_text())
            self.assertEqual((probe["sha256"], probe["episodes"]), (record["sha256"], 2))
            # Data make_dataset's call does not give (here: Table 2's vehicle, not the default one, as
            # a changed simulator gives other signals): the install stops, naming the columns.
            other = self.make(d / "other", 1500, "--vehicle", "table2_sgv")
            with self.assertRaises(SystemExit) as e:
                run_table1.make_probe(BIN / "make_dataset", other, 1, d / "probe2")
            self.assertIn("no longer generates the first 1 episodes", str(e.exception.code))


if __name__ == "__main__":
    import rosunit

    # Every TestCase of this file; JUnit XML where --gtest_output=xml:PATH says (CMakeLists.txt).
    rosunit.unitrun("energy_dwa_local_planner", "test_parallel_tools", "__main__", sysargs=sys.argv)
