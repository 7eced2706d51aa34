#!/usr/bin/python3
"""Train the windowed model 1 (`mlp_window`, issue 17 item 2): r_x, r_y and the mass m from one
window of the start manoeuvre.

Data: a make_window_dataset file (its .json sidecar; the .bin's SHA-256 is checked), one row per
episode: the per-bin means of v, omega, v_dot, omega_dot, tau_r, tau_l over the first samples of
motion (MotionWindow, the estimator's own code) and the truth. Rows (episodes) are split 70/15/15
(seeded). An MLP with tanh hidden layers (default [128, 128, 64]) on standardised inputs and
outputs, MSE, Adam with the rate halved on plateaus, early stopping on the validation loss.

Writes the model (format edwa_mlp version 2 with its window, models/README.md), its metrics
(test errors in cm and kg, overall and per noise type) and golden vectors for the C++ test.
"""
from __future__ import annotations

import argparse
import hashlib
import json
import math
import os
import pathlib
import sys
import time

import numpy as np
import torch
from torch import nn

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from train import export_mlp, f32, make_mlp, output_metrics  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
SIGNALS = ["v", "omega", "v_dot", "omega_dot", "tau_r", "tau_l"]
NOISE_NAMES = {1: "1", 2: "2", 3: "3", 4: "stress"}


def log(message: str) -> None:
    print(f"train_window.py: {message}", file=sys.stderr, flush=True)


def load_window_dataset(sidecars: list[pathlib.Path]) -> tuple[np.ndarray, list[str], list[dict]]:
    """Rows of one or more make_window_dataset parts (same columns and window), hashes checked."""
    mats, metas, columns = [], [], None
    for sidecar in sidecars:
        meta = json.loads(sidecar.read_text())
        if meta.get("format") != "edwa_window_dataset" or meta.get("version") != 1:
            raise SystemExit(f"{sidecar}: format {meta.get('format')!r} version {meta.get('version')!r}: "
                             "expected 'edwa_window_dataset' version 1")
        raw = (sidecar.parent / meta["data_file"]).read_bytes()
        digest = hashlib.sha256(raw).hexdigest()
        if digest != meta["sha256"]:
            raise SystemExit(f"{sidecar.parent / meta['data_file']}: SHA-256 {digest} differs from the sidecar's {meta['sha256']}")
        if columns is not None and (meta["columns"] != columns or meta["window"] != metas[0]["window"]):
            raise SystemExit(f"{sidecar}: columns or window differ from {sidecars[0]}")
        columns = meta["columns"]
        mats.append(np.frombuffer(raw, dtype="<f4").reshape(int(meta["rows"]), len(columns)))
        metas.append(meta)
    return np.concatenate(mats), columns, metas


def export(net: nn.Sequential, name: str, inputs: list[str], outputs: list[str], window: dict, residual_std: np.ndarray,
           x_norm, y_norm, training: dict, metrics: dict) -> dict:
    """train.py's model file, version 2: with the window the C++ MotionWindow rebuilds."""
    hidden = [m.out_features for m in net if isinstance(m, nn.Linear)][:-1]
    return export_mlp(
        net, name, "com", inputs, outputs, x_norm, y_norm, training, metrics,
        description="windowed model 1: r_x, r_y, m from per-bin means of v, omega, v_dot, omega_dot, tau_r, tau_l "
                    f"over the first {window['samples']} samples of the start manoeuvre; MLP "
                    f"{hidden}, tanh hidden layers, linear output",
        window={"samples": window["samples"], "bins": window["bins"], "period_s": window["period_s"],
                "derivative_half_window": window["derivative_half_window"],
                "derivative_order": window["derivative_order"], "residual_std": f32(residual_std)})


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--data", type=pathlib.Path, nargs="+", required=True, help="make_window_dataset sidecar(s) (.json)")
    p.add_argument("--name", default="model1_window")
    p.add_argument("--hidden", default="128,128,64", help="hidden layer widths (tanh)")
    p.add_argument("--outputs", default="r_x,r_y,m")
    p.add_argument("--out-model", type=pathlib.Path, required=True)
    p.add_argument("--out-metrics", type=pathlib.Path, required=True)
    p.add_argument("--golden", type=pathlib.Path)
    p.add_argument("--epochs", type=int, default=600)
    p.add_argument("--patience", type=int, default=40)
    p.add_argument("--batch-size", type=int, default=256)
    p.add_argument("--lr", type=float, default=1e-3)
    p.add_argument("--weight-decay", type=float, default=0.0)
    p.add_argument("--max-minutes", type=float, default=None)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--split-seed", type=int, default=1)
    p.add_argument("--threads", type=int, default=1)
    args = p.parse_args()

    torch.set_num_threads(args.threads)
    torch.manual_seed(args.seed)
    t_start = time.time()
    data, columns, metas = load_window_dataset(args.data)
    window = metas[0]["window"]
    inputs = [c for c in columns if c.split("[")[0] in SIGNALS and "[" in c]
    outputs = args.outputs.split(",")
    col = {c: i for i, c in enumerate(columns)}
    x_all = data[:, [col[c] for c in inputs]].astype(np.float32)
    y_all = data[:, [col[c] for c in outputs]].astype(np.float32)
    noise = data[:, col["noise"]].astype(int)
    jittered = np.concatenate([np.full(int(m["rows"]), m.get("phase_jitter_s", 0.0) > 0) for m in metas])
    n = len(data)
    order = np.random.default_rng(args.split_seed).permutation(n)
    n_train, n_val = int(round(0.70 * n)), int(round(0.15 * n))
    idx = {"train": order[:n_train], "val": order[n_train:n_train + n_val], "test": order[n_train + n_val:]}
    log(f"{n} windows ({', '.join(f'{k} {len(v)}' for k, v in idx.items())}); {len(inputs)} inputs -> {outputs}")

    x_mean, x_std = x_all[idx["train"]].mean(0), x_all[idx["train"]].std(0)
    x_std = np.where(x_std > 1e-6 * np.maximum(1.0, np.abs(x_mean)), x_std, 1.0).astype(np.float32)
    y_mean, y_std = y_all[idx["train"]].mean(0), y_all[idx["train"]].std(0).astype(np.float32)
    xn = torch.from_numpy((x_all - x_mean) / x_std)
    yn = torch.from_numpy((y_all - y_mean) / y_std)
    hidden = [int(h) for h in args.hidden.split(",")]
    net = make_mlp(len(inputs), len(outputs), hidden)
    opt = torch.optim.Adam(net.parameters(), lr=args.lr, weight_decay=args.weight_decay)
    sched = torch.optim.lr_scheduler.ReduceLROnPlateau(opt, factor=0.5, patience=max(2, args.patience // 4))
    loss_fn = nn.MSELoss()

    def predict(rows: np.ndarray) -> torch.Tensor:
        net.eval()
        with torch.no_grad():
            out = net(xn[torch.from_numpy(rows)])
        net.train()
        return out

    history, best_val, best_epoch, best_state, stopped = [], math.inf, 0, None, "max epochs"
    rng = np.random.default_rng(args.seed)
    for epoch in range(1, args.epochs + 1):
        t0 = time.time()
        perm = rng.permutation(idx["train"])
        total = 0.0
        for s in range(0, len(perm), args.batch_size):
            rows = torch.from_numpy(perm[s:s + args.batch_size])
            opt.zero_grad()
            loss = loss_fn(net(xn[rows]), yn[rows])
            loss.backward()
            opt.step()
            total += float(loss) * len(rows)
        train_loss = total / len(perm)
        val_loss = float(loss_fn(predict(idx["val"]), yn[torch.from_numpy(idx["val"])]))
        sched.step(val_loss)
        history.append({"epoch": epoch, "train_loss": train_loss, "val_loss": val_loss, "lr": opt.param_groups[0]["lr"]})
        if val_loss < best_val * (1 - 1e-4):
            best_val, best_epoch = val_loss, epoch
            best_state = {k: v.detach().clone() for k, v in net.state_dict().items()}
        if epoch % 10 == 0 or epoch == 1:
            log(f"epoch {epoch}: train {train_loss:.5f} val {val_loss:.5f} lr {opt.param_groups[0]['lr']:.2g} "
                f"best {best_val:.5f} (epoch {best_epoch}) {time.time() - t0:.2f} s/epoch")
        if epoch - best_epoch >= args.patience:
            stopped = f"early stopping: no validation improvement for {args.patience} epochs"
            break
        if opt.param_groups[0]["lr"] < args.lr * 1e-3:
            stopped = "learning rate below 1e-3 of the initial"
            break
        if args.max_minutes and time.time() - t_start > 60 * args.max_minutes:
            stopped = f"time limit of {args.max_minutes} min"
            break
    net.load_state_dict(best_state)
    log(f"stopped ({stopped}); best validation loss {best_val:.5f} at epoch {best_epoch}")

    y_hat = predict(idx["test"]).numpy() * y_std + y_mean
    y_true = y_all[idx["test"]]
    err = np.abs(y_hat - y_true)
    scale = {"r_x": 100.0, "r_y": 100.0, "m": 1.0}
    unit = {"r_x": "cm", "r_y": "cm", "m": "kg"}
    per_output, per_noise = {}, {}
    for j, o in enumerate(outputs):
        m = output_metrics(y_true[:, j], y_hat[:, j])
        m[f"abs_error_{unit[o]}"] = {"median": float(scale[o] * np.median(err[:, j])),
                                     "p95": float(scale[o] * np.percentile(err[:, j], 95))}
        per_output[o] = m
    for code, nm in NOISE_NAMES.items():
        sel = noise[idx["test"]] == code
        if sel.any():
            per_noise[nm] = {o: {"median": float(scale[o] * np.median(err[sel, j])),
                                 "p95": float(scale[o] * np.percentile(err[sel, j], 95)), "unit": unit[o]}
                             for j, o in enumerate(outputs)}
    for name, sel in (("timed_from_first_motion", ~jittered[idx["test"]]), ("phase_jittered", jittered[idx["test"]])):
        if sel.any():
            per_noise[name] = {o: {"median": float(scale[o] * np.median(err[sel, j])),
                                   "p95": float(scale[o] * np.percentile(err[sel, j], 95)), "unit": unit[o],
                                   "windows": int(sel.sum())} for j, o in enumerate(outputs)}
    residual_std = np.sqrt(np.mean((y_hat - y_true) ** 2, axis=0)).astype(np.float32)
    summary = ", ".join(f"{o} median {v[f'abs_error_{unit[o]}']['median']:.3g} {unit[o]}" for o, v in per_output.items())
    log(f"test ({len(idx['test'])} windows): {summary}")

    hashes = ["sha256:" + m["sha256"] for m in metas]
    training = {"data_hash": hashes[0] if len(hashes) == 1 else "sha256:" + hashlib.sha256("".join(hashes).encode()).hexdigest(),
                "data_hashes": hashes, "data_files": [d.name for d in args.data], "source": "sim",
                "noise": ",".join(metas[0]["noise"]), "feature_set": "window", "seed": args.seed,
                "split_seed": args.split_seed, "epochs": len(history), "best_epoch": best_epoch, "stopped": stopped,
                "optimizer": f"Adam lr {args.lr} (weight decay {args.weight_decay}), halved on plateaus",
                "loss": "MSE on standardised outputs", "batch_size": args.batch_size, "hidden": hidden,
                "split": f"by episode (row) 70/15/15 (seed {args.split_seed})", "best_val_loss": best_val,
                "framework": f"torch {torch.__version__}", "load_seed": [m["load_seed"] for m in metas],
                "phase_jitter_s": [m.get("phase_jitter_s", 0.0) for m in metas]}
    metrics = {"name": args.name, "inputs": len(inputs), "outputs": outputs, "window": window,
               "data_hash": training["data_hash"], "rows": {k: int(len(v)) for k, v in idx.items()},
               "test": per_output, "test_by_noise": per_noise, "residual_std": residual_std.tolist(),
               "training": training, "history": history, "train_seconds": time.time() - t_start}
    args.out_metrics.parent.mkdir(parents=True, exist_ok=True)
    args.out_metrics.write_text(json.dumps(metrics, indent=1) + "\n")
    brief = {o: {"rmse": v["rmse"], "smape_pct": v["smape_pct"]} for o, v in per_output.items()}
    doc = export(net, args.name, inputs, outputs, window, residual_std, (x_mean, x_std), (y_mean, y_std), training,
                 {"test": brief, "metrics_file": args.out_metrics.name, "test_windows": int(len(idx["test"]))})
    args.out_model.parent.mkdir(parents=True, exist_ok=True)
    args.out_model.write_text(json.dumps(doc, separators=(", ", ": ")) + "\n")
    log(f"wrote {args.out_model} and {args.out_metrics}")

    if args.golden:
        g_rng = np.random.default_rng(args.seed + 1)
        pick = g_rng.choice(idx["test"], size=min(1000, len(idx["test"])), replace=False)
        extra = x_mean + g_rng.uniform(-3, 3, size=(max(100, 1100 - len(pick)), len(inputs))) * x_std
        xg = np.asarray(f32(np.concatenate([x_all[pick], extra.astype(np.float32)])), dtype=np.float32)
        with torch.no_grad():
            z = (torch.from_numpy(xg) - torch.from_numpy(x_mean)) / torch.from_numpy(x_std)
            yg = (net(z) * torch.from_numpy(y_std) + torch.from_numpy(y_mean)).numpy()
        try:
            model_ref = os.path.relpath(args.out_model.resolve(), ROOT)
        except ValueError:
            model_ref = str(args.out_model)
        golden = {"model": model_ref, "torch": torch.__version__, "inputs_names": inputs, "outputs_names": outputs,
                  "data_hash": training["data_hash"],
                  "note": "outputs computed by PyTorch (float32) from the trained network; C++ must match 1e-5 relative",
                  "inputs": f32(xg), "outputs": f32(yg)}
        args.golden.parent.mkdir(parents=True, exist_ok=True)
        args.golden.write_text(json.dumps(golden, separators=(",", ":")) + "\n")
        log(f"wrote {len(xg)} golden vectors to {args.golden}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
