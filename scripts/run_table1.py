#!/usr/bin/python3
"""Reproduce our Table 1 on both data sources: generate the datasets, train every model, install the defaults.

Sources (--sources, default both): `model`, the paper's way (eq. 6 with resistance and the ASMC
low-level controller, src/learning/model_source.cpp), and `sim`, the ODE simulator the planner
drives. Each source gets the same seed (so the same split by episode), the same noise types and the
same list of methods, models and feature sets.

Steps (each skipped when its output exists, unless --force):
  1. per source S: make_dataset --source S --samples N --noise 1,2,3,stress
     ->  OUT/data/S_noise<T>.{bin,json} (one set of clean episodes, one noise realisation per type)
  2. scripts/train.py for MLP and LSTM x model 1, 2 x paper, extended features x noise 1, 2, 3
     (MLP also at the stress level, model 2 with extended features + i_z as an extra row, and at
     noise 1 the same with the clean accelerations, a diagnostic no robot can measure)
     ->  OUT/runs/S/<method>_model<k>_<features>_noise<T>.json (+ _model.json for MLPs).
     The jobs are queued noise type 1 first (MLP, then LSTM, every source), then the other types.
  3. --install (needs `sim` among the sources): for each of the four default models (MLP, noise 1,
     `sim` source, models 1 and 2, paper and extended features) train --install-seeds more
     initialisations (seeds 2, 3, ...) on the same split as seed 1 (OUT/runs/sim/seeds/), and copy the
     one with the lowest validation loss into models/ (model{1,2}_{paper,extended}.json with its
     metrics) and its golden vectors into test/data/. The defaults are trained on `sim`: the planner
     and its estimator run against the simulator. Table 1 itself reports seed 1 throughout.
     Each installed metrics file gets the dataset's probe: make_dataset's same call (source, noise,
     seed) for only the first --probe-episodes episodes' samples  ->  OUT/probe/; its episodes,
     ground truth and clean signals must equal the dataset's first rows, else the install stops
     (the make_dataset of this tree no longer gives the training data: rerun with --force).
     test_mlp_model regenerates the probe and compares its SHA-256 (models/README.md).
  4. scripts/table1_report.py  ->  report/table1.{json,md,png}

Runs the training jobs of steps 2 and 3 in -j N processes at once (default: the core count), each
under `nice` with torch on one thread; every job has its own seed, data and output files, so the
results are those of a serial run (-j 1) whatever N. Their logs go to OUT/runs/<stem>.log.
"""
from __future__ import annotations

import argparse
import concurrent.futures
import json
import os
import pathlib
import shutil
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
PY = "/usr/bin/python3"


def log(message: str) -> None:
    print(f"run_table1.py: {message}", file=sys.stderr, flush=True)


def run(cmd: list[str], log_file: pathlib.Path | None = None) -> None:
    log("+ " + " ".join(cmd))
    if log_file:
        with open(log_file, "w") as f:
            proc = subprocess.Popen(["nice", "-n", "10"] + cmd, stdout=f, stderr=subprocess.STDOUT)
            proc.wait()
        if proc.returncode:
            sys.exit(f"failed ({proc.returncode}); see {log_file}")
    else:
        subprocess.run(["nice", "-n", "10"] + cmd, check=True)


# The columns of a probe that equal the full dataset's first rows: the noisy ones do not (the noise's
# sigma is a fraction of the standard deviation over the whole dataset), the simulator's output does.
PROBE_COLUMNS = ("t", "episode", "r_x", "r_y", "m", "i_z", "v_true", "omega_true", "v_dot_true", "omega_dot_true",
                 "tau_r_true", "tau_l_true")


def make_probe(tool: pathlib.Path, sidecar: pathlib.Path, episodes: int, out: pathlib.Path) -> dict:
    """Regenerates the first `episodes` episodes of the dataset `sidecar` with `tool` (make_dataset,
    its same source, noise and seed), checks them against the dataset's first rows and returns the
    record installed in the metrics files (the probe the C++ test regenerates)."""
    import numpy as np

    import dataset_io  # (numpy: imported only when a probe is made)
    full, meta = dataset_io.read_dataset(sidecar, PROBE_COLUMNS)
    ids = full["episode"]
    starts = np.flatnonzero(np.r_[True, ids[1:] != ids[:-1]])
    if episodes < 1 or episodes >= len(starts):
        sys.exit(f"--probe-episodes {episodes}: expected 1 to {len(starts) - 1} (the dataset has {len(starts)} episodes)")
    samples = int(starts[episodes])
    source, noise, seed = meta["source"]["name"], meta["noise"]["type"], int(meta["seed"])
    out.mkdir(parents=True, exist_ok=True)
    args = ["--source", source, "--samples", str(samples), "--noise", noise, "--seed", str(seed)]
    run([str(tool), *args, "-j", "1", "--quiet", "--out", str(out / "probe")], out / "probe.log")
    probe, probe_meta = dataset_io.read_dataset(out / f"probe_noise{noise}.json", PROBE_COLUMNS)
    differ = [c for c in PROBE_COLUMNS if probe[c].tobytes() != full[c][:samples].tobytes()]
    if probe_meta["samples"] != samples or differ:
        sys.exit(f"{tool} no longer generates the first {episodes} episodes of {sidecar} ({meta['sha256']}): "
                 f"columns {differ} differ; regenerate the dataset (--force) before installing")
    log(f"probe: the first {episodes} episodes ({samples} samples) of {sidecar.name} regenerate: {probe_meta['sha256']}")
    # Every float column's mean and RMS: what the test compares when the SHA-256 differs, so that a
    # build that rounds differently in the last bit (EDWA_NATIVE_ARCH=ON: fused multiply-adds) passes
    # and a changed simulator does not.
    every, _ = dataset_io.read_dataset(out / f"probe_noise{noise}.json", [c["name"] for c in probe_meta["columns"]])
    fingerprint = {name: [float(np.mean(col.astype(np.float64))), float(np.sqrt(np.mean(col.astype(np.float64) ** 2)))]
                   for name, col in every.items() if col.dtype == np.float32}
    return {"source": source, "noise": noise, "seed": seed, "samples": samples, "episodes": episodes,
            "sha256": probe_meta["sha256"], "dataset_sha256": meta["sha256"],
            "columns_mean_rms": fingerprint,
            "command": "make_dataset " + " ".join(args),
            "checked": "at install: its episode ids, times, ground truth and clean signals (" + ", ".join(PROBE_COLUMNS) +
                       ") equal the dataset's first rows; its noisy columns differ (the noise's sigma is a fraction "
                       "of the whole dataset's standard deviation) but are as deterministic"}


def run_parallel(jobs: list[tuple[str, list[str], pathlib.Path]], workers: int, t0: float) -> None:
    """Runs (name, command, log file) jobs, up to `workers` at once, each logged to its file. A
    failed job is reported with its exit status and its log; the others still run; then exits
    with the failures named."""
    def one(i: int, name: str, cmd: list[str], log_file: pathlib.Path) -> int:
        log(f"job {i}/{len(jobs)}: {name} ({(time.time() - t0) / 60:.1f} min so far)")
        log("+ " + " ".join(cmd))
        with open(log_file, "w") as f:
            code = subprocess.run(["nice", "-n", "10"] + cmd, stdout=f, stderr=subprocess.STDOUT).returncode
        log(f"job {i}/{len(jobs)}: {name} " + ("done" if code == 0 else f"FAILED ({code}); see {log_file}") +
            f" ({(time.time() - t0) / 60:.1f} min so far)")
        return code

    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, workers)) as pool:
        futures = [pool.submit(one, i, *job) for i, job in enumerate(jobs, 1)]
        codes = [f.result() for f in futures]
    failed = [f"{name} ({code}; {log_file})" for (name, _, log_file), code in zip(jobs, codes) if code]
    if failed:
        sys.exit(f"{len(failed)} of {len(jobs)} job(s) failed: " + ", ".join(failed))


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", type=pathlib.Path, default=ROOT / ".build" / "table1")
    p.add_argument("--samples", type=int, default=400000)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--make-dataset", type=pathlib.Path,
                   default=ROOT / ".build/ws/devel/lib/energy_dwa_local_planner/make_dataset")
    p.add_argument("--sources", default="model,sim", help="data sources, comma-separated (default %(default)s)")
    p.add_argument("--methods", default="mlp,lstm")
    p.add_argument("--noises", default="1,2,3,stress")
    p.add_argument("--lstm-noises", default="1,2,3",
                   help="noise types the LSTM is trained on (default %(default)s; the stress level is MLP only)")
    p.add_argument("--mlp-epochs", type=int, default=150)
    p.add_argument("--lstm-epochs", type=int, default=25)
    p.add_argument("--lstm-epoch-samples", type=int, default=50000)
    p.add_argument("--force", action="store_true", help="redo steps whose outputs exist")
    p.add_argument("--install", action="store_true", help="install the MLP noise-1 models as the defaults")
    p.add_argument("--install-seeds", type=int, default=3,
                   help="initialisations tried per default model; the lowest validation loss is installed")
    p.add_argument("--probe-episodes", type=int, default=3,
                   help="episodes of the dataset probe recorded with the installed models (default %(default)s)")
    p.add_argument("--no-report", action="store_true")
    p.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1,
                   help="training jobs at once (default: the core count, here %(default)s)")
    args = p.parse_args()
    if args.jobs < 1:
        p.error(f"-j {args.jobs}: expected at least 1")

    data = args.out / "data"
    runs = args.out / "runs"
    data.mkdir(parents=True, exist_ok=True)
    runs.mkdir(parents=True, exist_ok=True)
    noises = args.noises.split(",")
    sources = args.sources.split(",")
    bad = [s for s in sources if s not in ("model", "sim")]
    if bad or not sources:
        p.error(f"--sources {args.sources}: unknown source(s) {bad}; expected model and/or sim")
    if args.install and "sim" not in sources:
        p.error("--install trains the defaults on the sim source: add sim to --sources")
    lstm_noises = [n for n in args.lstm_noises.split(",") if n in noises]
    t0 = time.time()

    for source in sources:
        if args.force or not all((data / f"{source}_noise{n}.json").exists() for n in noises):
            run([str(args.make_dataset), "--source", source, "--samples", str(args.samples), "--noise",
                 ",".join(noises), "--seed", str(args.seed), "-j", str(args.jobs), "--out", str(data / source)],
                data / f"make_dataset_{source}.log")

    jobs = []
    for method in args.methods.split(","):
        for model in ("1", "2"):
            for features in ("paper", "extended"):
                for noise in noises:
                    if method == "lstm" and noise not in lstm_noises:
                        continue  # the stress level shows where the MLP breaks; LSTM time is spent on 1-3
                    jobs.append((method, model, features, noise, None))
        if method == "mlp":
            for noise in noises:
                jobs.append((method, "2", "extended_iz", noise, "v,omega,v_dot,omega_dot,r_x,r_y,m,i_z"))
            if "1" in noises:
                # Diagnostic: the same with the clean accelerations (not measurable), noise type 1 only:
                # how much of model 2's error is the accelerations' estimate.
                jobs.append((method, "2", "clean_accel_iz", "1", "v,omega,v_dot_true,omega_dot_true,r_x,r_y,m,i_z"))
    # Noise type 1 first (every method and source), so a run cut short still has the paper's main column.
    jobs = [(source,) + j for j in jobs for source in sources]
    jobs.sort(key=lambda j: (j[4] != "1", j[1] != "mlp"))
    todo = []
    for source, method, model, features, noise, inputs in jobs:
        stem = f"{method}_model{model}_{features}_noise{noise}"
        (runs / source).mkdir(exist_ok=True)
        metrics = runs / source / f"{stem}.json"
        if metrics.exists() and not args.force:
            continue
        cmd = [PY, str(ROOT / "scripts/train.py"), "--data", str(data / f"{source}_noise{noise}.json"), "--model", model,
               "--features", "extended" if features.startswith("extended") or inputs else features, "--method", method,
               "--seed", str(args.seed), "--name", f"model{model}_{features}", "--out-metrics", str(metrics)]
        if inputs:
            cmd += ["--inputs", inputs]
        if method == "mlp":
            cmd += ["--epochs", str(args.mlp_epochs), "--patience", "15",
                    "--out-model", str(runs / source / f"{stem}_model.json")]
            if noise == "1" and not inputs:
                cmd += ["--golden", str(runs / source / f"{stem}_golden.json")]
        else:
            cmd += ["--epochs", str(args.lstm_epochs), "--epoch-samples", str(args.lstm_epoch_samples)]
        todo.append((f"{source}/{stem}", cmd, runs / source / f"{stem}.log"))
    run_parallel(todo, args.jobs, t0)

    if args.install:
        runs = runs / "sim"  # the defaults: the sim source
        seeds_dir = runs / "seeds"
        seeds_dir.mkdir(exist_ok=True)
        candidates_of: dict[str, list[tuple[pathlib.Path, pathlib.Path, pathlib.Path]]] = {}
        todo = []
        for model in ("1", "2"):
            for features in ("paper", "extended"):
                stem = f"mlp_model{model}_{features}_noise1"
                name = f"model{model}_{features}"
                # Candidates: seed 1 from Table 1, then more initialisations on seed 1's split, so that
                # their validation losses are measured on the same episodes.
                candidates = [(runs / f"{stem}.json", runs / f"{stem}_model.json", runs / f"{stem}_golden.json")]
                for seed in range(2, args.install_seeds + 1):
                    base = seeds_dir / f"{stem}_seed{seed}"
                    files = (base.with_suffix(".json"), pathlib.Path(f"{base}_model.json"), pathlib.Path(f"{base}_golden.json"))
                    if args.force or not files[0].exists():
                        todo.append((f"{stem}_seed{seed}",
                                     [PY, str(ROOT / "scripts/train.py"), "--data", str(data / "sim_noise1.json"), "--model",
                                      model, "--features", features, "--method", "mlp", "--seed", str(seed), "--split-seed",
                                      str(args.seed), "--name", name, "--epochs", str(args.mlp_epochs), "--patience", "15",
                                      "--out-metrics", str(files[0]), "--out-model", str(files[1]), "--golden", str(files[2])],
                                     pathlib.Path(f"{base}.log")))
                    candidates.append(files)
                candidates_of[stem] = candidates
        run_parallel(todo, args.jobs, t0)
        probe = make_probe(args.make_dataset, data / "sim_noise1.json", args.probe_episodes, args.out / "probe")
        for model in ("1", "2"):
            for features in ("paper", "extended"):
                stem = f"mlp_model{model}_{features}_noise1"
                name = f"model{model}_{features}"
                candidates = candidates_of[stem]
                losses = [min(e["val_loss"] for e in json.loads(c[0].read_text())["history"]) for c in candidates]
                best = min(range(len(candidates)), key=lambda i: losses[i])
                log(f"{name}: validation losses " + ", ".join(f"seed {i + 1} {l:.5f}" for i, l in enumerate(losses)) +
                    f": installing seed {best + 1}")
                metrics_path, model_path, golden_path = candidates[best]
                doc = json.loads(model_path.read_text())
                doc["metrics"]["metrics_file"] = f"{name}.metrics.json"
                (ROOT / "models" / f"{name}.json").write_text(json.dumps(doc, separators=(", ", ": ")) + "\n")
                metrics = json.loads(metrics_path.read_text())
                metrics["data"] = f".build/table1/data/{pathlib.Path(metrics['data']).name}"
                if f"sha256:{probe['dataset_sha256']}" != metrics["data_hash"]:
                    sys.exit(f"{metrics_path}: trained on {metrics['data_hash']}, not on the dataset of the probe "
                             f"(sha256:{probe['dataset_sha256']}): retrain (--force)")
                metrics["probe"] = probe
                metrics["selection"] = {"validation_losses_by_seed": {str(i + 1): l for i, l in enumerate(losses)},
                                        "installed_seed": best + 1,
                                        "rule": "lowest validation loss among the seeds, all on the split of seed 1"}
                (ROOT / "models" / f"{name}.metrics.json").write_text(json.dumps(metrics, indent=1) + "\n")
                golden = json.loads(golden_path.read_text())
                golden["model"] = f"models/{name}.json"
                golden["data_hash"] = doc["training"]["data_hash"]
                (ROOT / "test" / "data" / f"golden_{name}.json").write_text(json.dumps(golden, separators=(",", ":")) + "\n")
                log(f"installed models/{name}.json, its metrics and test/data/golden_{name}.json")

    if not args.no_report:
        run([PY, str(ROOT / "scripts/table1_report.py"), "--runs", str(args.out / "runs"), "--out", str(ROOT / "report")])
    log(f"done in {(time.time() - t0) / 60:.1f} min")
    return 0


if __name__ == "__main__":
    sys.exit(main())
