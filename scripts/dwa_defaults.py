#!/usr/bin/python3
"""Print dwa_local_planner's own parameter defaults as YAML, read from its sources.

Runs dwa_local_planner's cfg/DWAPlanner.cfg (which adds base_local_planner's generic limits,
local_planner_limits) with dynamic_reconfigure's real ParameterGenerator, but instead of
generating code collects every parameter's name and default. The result is what a user of
dwa_local_planner gets for every parameter they leave unset; test_dwa_params maps it onto this
planner. Nothing is copied: the values come from the sources at run time.

Exit status: 0 with YAML on stdout; 3 when the sources cannot be found (no ROS navigation here).
"""
from __future__ import annotations

import argparse
import os
import runpy
import shutil
import subprocess
import sys
import tempfile

import yaml


def rospack_find(package: str) -> str | None:
    try:
        out = subprocess.run(["rospack", "find", package], capture_output=True, text=True, check=False)
    except OSError:
        return None
    path = out.stdout.strip()
    return path if out.returncode == 0 and path else None


def collect(cfg: str, limits_dir: str) -> dict:
    from dynamic_reconfigure import parameter_generator_catkin as pgc

    found: dict = {}

    def grab(self, *args, **kwargs):  # replaces ParameterGenerator.generate
        def walk(group):
            for p in group.parameters:
                found[p["name"]] = p["default"]
            for g in group.groups:
                walk(g)

        walk(self.group)
        return 0

    pgc.ParameterGenerator.generate = grab
    sys.path.insert(0, limits_dir)
    saved_argv = sys.argv
    # ParameterGenerator wants the generator's four paths on the command line; nothing is written
    # (generate is replaced), so any will do.
    scratch = tempfile.mkdtemp(prefix="dwa_defaults_")
    sys.argv = [cfg, scratch, scratch, scratch, scratch]
    try:
        runpy.run_path(cfg, run_name="__main__")
    except SystemExit as done:
        if done.code not in (0, None):
            raise
    finally:
        sys.argv = saved_argv
        shutil.rmtree(scratch, ignore_errors=True)
    return found


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--cfg", help="dwa_local_planner's cfg/DWAPlanner.cfg (default: found with rospack)")
    parser.add_argument("--limits-dir", help="the folder holding base_local_planner's local_planner_limits "
                                             "module (default: <base_local_planner>/src, found with rospack)")
    parser.add_argument("--namespace", default="EnergyDWAPlannerROS",
                        help="put the parameters under this key ('' for a flat map)")
    args = parser.parse_args()
    cfg = args.cfg
    if not cfg:
        dwa = rospack_find("dwa_local_planner")
        cfg = os.path.join(dwa, "cfg", "DWAPlanner.cfg") if dwa else None
    limits = args.limits_dir
    if not limits:
        base = rospack_find("base_local_planner")
        limits = os.path.join(base, "src") if base else None
    if not cfg or not os.path.isfile(cfg) or not limits or not os.path.isdir(os.path.join(limits, "local_planner_limits")):
        print(f"dwa_defaults: dwa_local_planner's cfg ({cfg}) or base_local_planner's local_planner_limits "
              f"({limits}) not found", file=sys.stderr)
        return 3
    params = collect(cfg, limits)
    out = {args.namespace: params} if args.namespace else params
    sys.stdout.write(yaml.safe_dump(out, default_flow_style=False, sort_keys=True))
    return 0


if __name__ == "__main__":
    sys.exit(main())
