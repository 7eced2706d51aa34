#!/usr/bin/python3
"""Regenerate the windowed model 1 (`mlp_window`, models/model1_window.json) in one command.

  1. make_window_dataset in --shards parts of --shard-episodes episodes (-j at once): random loads
     (LoadSampler, seed --load-seed) through the standard start manoeuvre on the ODE simulator with
     the ASMC, noise types 1, 2, 3, stress cycled; the last --jitter-shards parts with the
     manoeuvre's timing jittered (--phase-jitter)  ->  OUT/data/partNN.{bin,json}
     (skipped when a part exists, unless --force)
  2. the probe: the first --probe-episodes episodes again  ->  OUT/probe.json; its rows must be
     the first rows of part 00 byte for byte (the generator is deterministic), and its SHA-256 is
     recorded so test_mlp_window_estimator can regenerate it and check the hash
  3. scripts/train_window.py for seeds 1..--seeds on the same split (-j at once)  ->  OUT/runs/seed<k>.*
  4. --install: the seed with the lowest validation loss into models/model1_window{,.metrics}.json
     and test/data/golden_model1_window.json

Default: 6 parts of 2000 episodes timed as estimator_bench does (the manoeuvre's clock starts at
the first moving sample) and 3 more with that clock at a random 0-0.3 s (as when a client starts
the manoeuvre before the estimator sees motion): 18000 windows, about 45 s of one free core per
part; training a few minutes per seed on a free core.
"""
from __future__ import annotations

import argparse
import concurrent.futures
import hashlib
import json
import pathlib
import shutil
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
PY = "/usr/bin/python3"


def log(message: str) -> None:
    print(f"make_window_model.py: {message}", file=sys.stderr, flush=True)


NICE = 10


def run(cmd: list[str], log_file: pathlib.Path) -> None:
    log("+ " + " ".join(cmd) + f"  (log {log_file})")
    with open(log_file, "w") as f:
        rc = subprocess.run(["nice", "-n", str(NICE)] + cmd, stdout=f, stderr=subprocess.STDOUT).returncode
    if rc:
        sys.exit(f"failed ({rc}); see {log_file}")


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out-dir", type=pathlib.Path, default=ROOT / ".build" / "window_model")
    p.add_argument("--tool", type=pathlib.Path,
                   default=ROOT / ".build/ws/devel/lib/energy_dwa_local_planner/make_window_dataset")
    p.add_argument("--shards", type=int, default=6, help="parts with the manoeuvre timed from the first moving sample")
    p.add_argument("--jitter-shards", type=int, default=3,
                   help="more parts with the manoeuvre's time at the first moving sample uniform in [0, --phase-jitter]")
    p.add_argument("--phase-jitter", type=float, default=0.3)
    p.add_argument("--shard-episodes", type=int, default=2000)
    p.add_argument("--load-seed", type=int, default=17)
    p.add_argument("--probe-episodes", type=int, default=20)
    p.add_argument("--seeds", type=int, default=3, help="initialisations trained; the lowest validation loss is kept")
    p.add_argument("--hidden", default="128,128,64")
    p.add_argument("-j", "--jobs", type=int, default=2, help="dataset parts, then training seeds, at once")
    p.add_argument("--max-minutes", type=float, default=None, help="wall-time limit of each training run")
    p.add_argument("--nice", type=int, default=10, help="niceness of the jobs (default 10)")
    p.add_argument("--install", action="store_true", help="copy the best model, its metrics and golden vectors into the tree")
    p.add_argument("--force", action="store_true", help="regenerate parts that exist")
    args = p.parse_args()
    global NICE
    NICE = args.nice
    if not args.tool.exists():
        sys.exit(f"{args.tool}: not built (make build)")
    t0 = time.time()
    data, runs = args.out_dir / "data", args.out_dir / "runs"
    data.mkdir(parents=True, exist_ok=True)
    runs.mkdir(parents=True, exist_ok=True)

    # 1. the dataset parts
    def part(k: int) -> pathlib.Path:
        prefix = data / f"part{k:02d}"
        jitter = ["--phase-jitter", str(args.phase_jitter)] if k >= args.shards else []
        if args.force or not prefix.with_suffix(".json").exists():
            run([str(args.tool), "--episodes", str(args.shard_episodes), "--first", str(k * args.shard_episodes),
                 "--seed", str(args.load_seed), *jitter, "--out", str(prefix)], data / f"part{k:02d}.log")
        return prefix.with_suffix(".json")
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        parts = list(pool.map(part, range(args.shards + args.jitter_shards)))
    log(f"{len(parts)} parts ready ({(time.time() - t0) / 60:.1f} min)")

    # 2. the probe
    probe = args.out_dir / "probe"
    run([str(args.tool), "--episodes", str(args.probe_episodes), "--first", "0", "--seed", str(args.load_seed),
         "--out", str(probe)], args.out_dir / "probe.log")
    probe_meta = json.loads(probe.with_suffix(".json").read_text())
    first = json.loads(parts[0].read_text())
    probe_bytes = (args.out_dir / probe_meta["data_file"]).read_bytes()
    part_bytes = (data / first["data_file"]).read_bytes()[:len(probe_bytes)]
    if probe_bytes != part_bytes or probe_meta["rows"] != args.probe_episodes:
        sys.exit("the probe's rows differ from the first rows of part 00: the generator is not deterministic")
    probe_record = {"episodes": args.probe_episodes, "first": 0, "load_seed": args.load_seed,
                    "sha256": probe_meta["sha256"],
                    "command": f"make_window_dataset --episodes {args.probe_episodes} --first 0 --seed {args.load_seed}"}

    # 3. training, seeds 1..N on one split
    def train(seed: int) -> tuple[int, float]:
        stem = runs / f"seed{seed}"
        extra = ["--max-minutes", str(args.max_minutes)] if args.max_minutes else []
        run([PY, str(ROOT / "scripts/train_window.py"), "--data", *map(str, parts), "--seed", str(seed),
             "--split-seed", "1", "--hidden", args.hidden, "--out-model", f"{stem}_model.json",
             "--out-metrics", f"{stem}.json", "--golden", f"{stem}_golden.json", *extra], pathlib.Path(f"{stem}.log"))
        m = json.loads(pathlib.Path(f"{stem}.json").read_text())
        log(f"seed {seed}: validation loss {m['training']['best_val_loss']:.5f}; test r_x median "
            f"{m['test']['r_x']['abs_error_cm']['median']:.3f} cm, r_y {m['test']['r_y']['abs_error_cm']['median']:.3f} cm")
        return seed, m["training"]["best_val_loss"]
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        results = list(pool.map(train, range(1, args.seeds + 1)))
    best = min(results, key=lambda r: r[1])
    log(f"best: seed {best[0]} ({(time.time() - t0) / 60:.1f} min in all)")

    if args.install:
        stem = runs / f"seed{best[0]}"
        metrics = json.loads(pathlib.Path(f"{stem}.json").read_text())
        metrics["probe"] = probe_record
        metrics["selection"] = {"seeds": list(range(1, args.seeds + 1)), "kept": best[0],
                                "val_losses": [json.loads((runs / f"seed{s}.json").read_text())["training"]["best_val_loss"]
                                               for s in range(1, args.seeds + 1)]}
        metrics["parts"] = [{"file": pp.name, "sha256": json.loads(pp.read_text())["sha256"],
                             "rows": json.loads(pp.read_text())["rows"]} for pp in parts]
        model = json.loads(pathlib.Path(f"{stem}_model.json").read_text())
        model["metrics"]["metrics_file"] = "model1_window.metrics.json"
        (ROOT / "models/model1_window.json").write_text(json.dumps(model, separators=(", ", ": ")) + "\n")
        (ROOT / "models/model1_window.metrics.json").write_text(json.dumps(metrics, indent=1) + "\n")
        golden = json.loads(pathlib.Path(f"{stem}_golden.json").read_text())
        golden["model"] = "models/model1_window.json"
        (ROOT / "test/data/golden_model1_window.json").write_text(json.dumps(golden, separators=(",", ":")) + "\n")
        log("installed models/model1_window.json, its metrics and test/data/golden_model1_window.json")
    return 0


if __name__ == "__main__":
    sys.exit(main())
