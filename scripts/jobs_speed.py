#!/usr/bin/python3
"""What -j buys (issue 15, item 4): the same mission_bench runs with -j 1 and with -j N, one after
the other, their wall times, the machine and its load, and whether the two reports are the same
(the JSON but its timing fields, and the trace). Writes OUT.json and OUT.md (make bench:
report/jobs_speed.*). Usage: jobs_speed.py [--jobs N] [--world warehouse] [--variants E0,E]
[--repeat 2] [--out report/jobs_speed]
"""
from __future__ import annotations

import argparse
import json
import os
import pathlib
import re
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent
BENCH = ROOT / ".build/ws/devel/lib/energy_dwa_local_planner/mission_bench"
# The fields that measure this run's machine time, not the runs' results.
TIMING = re.compile(r'^\s*"(wall_s|planner_cycle_median_ms|jobs|machine)": .*$\n', re.M)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="the parallel run's -j (default: the core count)")
    ap.add_argument("--world", default="warehouse")
    ap.add_argument("--variants", default="E0,E")
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--out", type=pathlib.Path, default=ROOT / "report" / "jobs_speed")
    a = ap.parse_args()
    if a.jobs < 1 or a.repeat < 1:
        ap.error("--jobs and --repeat must be at least 1")
    runs = {}
    with tempfile.TemporaryDirectory() as tmp:
        for jobs in (1, a.jobs):
            d = pathlib.Path(tmp) / f"j{jobs}"
            d.mkdir(exist_ok=True)
            print(f"jobs_speed.py: mission_bench -j {jobs} --world {a.world} --variants {a.variants} --repeat {a.repeat}",
                  file=sys.stderr, flush=True)
            done = subprocess.run([str(BENCH), "-j", str(jobs), "--world", a.world, "--variants", a.variants,
                                   "--repeat", str(a.repeat), "--out-dir", str(d)], capture_output=True, text=True)
            if done.returncode != 0:
                print(done.stdout + done.stderr, file=sys.stderr)
                return 1
            stem = "mission" if a.world == "warehouse" else f"mission_{a.world}"
            text = (d / f"{stem}.json").read_text()
            runs[jobs] = {"data": json.loads(text), "json": TIMING.sub("", text), "trace": (d / f"{stem}_trace.csv").read_text()}
    one, par = runs[1], runs[a.jobs]
    same = one["json"] == par["json"] and one["trace"] == par["trace"]
    doc = {"world": a.world, "variants": a.variants.split(","), "repeat": a.repeat,
           "serial": {"jobs": 1, "wall_s": one["data"]["wall_s"], "machine": one["data"]["machine"]},
           "parallel": {"jobs": a.jobs, "wall_s": par["data"]["wall_s"], "machine": par["data"]["machine"]},
           "speedup": one["data"]["wall_s"] / par["data"]["wall_s"], "same_results": same}
    a.out.parent.mkdir(parents=True, exist_ok=True)
    a.out.with_suffix(".json").write_text(json.dumps(doc, indent=1) + "\n")
    md = ["# What -j buys", "",
          f"`mission_bench --world {a.world} --variants {a.variants} --repeat {a.repeat}` "
          f"({len(doc['variants']) * a.repeat} runs), run with `-j 1` and then with `-j {a.jobs}` "
          "(`scripts/jobs_speed.py`, `make bench`). The machine may be shared: its load at each start is given.", "",
          "| -j | wall s | machine at the start |", "|---:|---:|---|",
          f"| 1 | {one['data']['wall_s']:.1f} | {one['data']['machine']} |",
          f"| {a.jobs} | {par['data']['wall_s']:.1f} | {par['data']['machine']} |", "",
          f"Speed-up {doc['speedup']:.2f}×. The two reports are "
          + ("the same: the JSON byte for byte but its timing fields (wall_s, planner_cycle_median_ms, jobs, machine), "
             "and the trace." if same else "**not** the same (a bug: -j must not change results)."), ""]
    a.out.with_suffix(".md").write_text("\n".join(md))
    print("\n".join(md))
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
