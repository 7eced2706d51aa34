#!/usr/bin/python3
"""Train the paper's model 1 (CoM: -> r_x, r_y) or model 2 (wheel torques: -> tau_r, tau_l).

Methods (paper Table 1): an MLP with hidden layers [20, 40, 40] and tanh, or a stacked LSTM
[20, 30, 40] over windows of consecutive samples; both trained with Adam on standardised inputs
and outputs (MSE), with early stopping on the validation loss. Feature sets: `paper` (model 1:
v, omega, tau_r, tau_l; model 2: v, omega, r_x, r_y) or `extended` (adds v_dot, omega_dot, m).

Data: a dataset written by make_dataset (its .json sidecar). Train, validation and test are split
by episode (70/15/15, seeded), so no episode contributes to two of them. Test metrics, in the
signals' units: RMSE, SMAPE (100 % mean |e| / ((|y| + |y_hat|)/2), DESIGN.md §6) and MAE per
output; torques also against the clean torques (*_true columns); CoM also as absolute error in cm
and as the error of the per-episode mean estimate. All methods are scored on the same test
samples: those with at least window-1 earlier samples in their episode.

Writes the metrics JSON (--out-metrics) and, for the MLP, the model file (--out-model, format
edwa_mlp v1, models/README.md) and optionally golden vectors for the C++ test (--golden).
"""
from __future__ import annotations

import argparse
import json
import math
import os
import pathlib
import sys
import time
from typing import Any

import numpy as np
import torch
from torch import nn

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import dataset_io  # noqa: E402
import excitation  # noqa: E402

FEATURE_SETS: dict[tuple[str, str], list[str]] = {
    ("com", "paper"): ["v", "omega", "tau_r", "tau_l"],
    ("com", "extended"): ["v", "omega", "v_dot", "omega_dot", "tau_r", "tau_l", "m"],
    ("torque", "paper"): ["v", "omega", "r_x", "r_y"],
    ("torque", "extended"): ["v", "omega", "v_dot", "omega_dot", "r_x", "r_y", "m"],
}
OUTPUTS: dict[str, list[str]] = {"com": ["r_x", "r_y"], "torque": ["tau_r", "tau_l"]}
ROOT = pathlib.Path(__file__).resolve().parent.parent
MLP_HIDDEN = [20, 40, 40]   # paper Table 1
LSTM_HIDDEN = [20, 30, 40]  # paper Table 1


def log(message: str) -> None:
    print(f"train.py: {message}", file=sys.stderr, flush=True)


# ------------------------------------------------------------------------------------------------
# Data
# ------------------------------------------------------------------------------------------------
def load_dataset(sidecar: pathlib.Path) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """Columns of a make_dataset file, after checking the .bin against the sidecar's SHA-256."""
    return dataset_io.read_dataset(sidecar, check_hash=True)


def split_by_episode(episode: np.ndarray, seed: int, fractions=(0.70, 0.15, 0.15)) -> dict[str, np.ndarray]:
    """Boolean masks train/val/test; every episode goes to exactly one of them."""
    ids = np.unique(episode)
    rng = np.random.default_rng(seed)
    rng.shuffle(ids)
    n_train = int(round(fractions[0] * len(ids)))
    n_val = max(1, int(round(fractions[1] * len(ids))))
    parts = {"train": ids[:n_train], "val": ids[n_train:n_train + n_val], "test": ids[n_train + n_val:]}
    if min(len(p) for p in parts.values()) == 0:
        raise SystemExit(f"only {len(ids)} episodes: too few to split 70/15/15 by episode")
    return {k: np.isin(episode, v) for k, v in parts.items()}


def position_in_episode(episode: np.ndarray) -> np.ndarray:
    """0, 1, 2 ... within each run of equal episode ids (episodes are stored contiguously)."""
    start = np.r_[True, episode[1:] != episode[:-1]]
    first = np.maximum.accumulate(np.where(start, np.arange(len(episode)), 0))
    return np.arange(len(episode)) - first


# ------------------------------------------------------------------------------------------------
# Models
# ------------------------------------------------------------------------------------------------
def make_mlp(n_in: int, n_out: int, hidden: list[int]) -> nn.Sequential:
    layers: list[nn.Module] = []
    width = n_in
    for h in hidden:
        layers += [nn.Linear(width, h), nn.Tanh()]
        width = h
    layers.append(nn.Linear(width, n_out))
    return nn.Sequential(*layers)


class StackedLstm(nn.Module):
    """LSTM layers of different widths ([20, 30, 40]) and a linear head on the last time step."""

    def __init__(self, n_in: int, n_out: int, hidden: list[int]):
        super().__init__()
        widths = [n_in] + hidden
        self.lstms = nn.ModuleList(nn.LSTM(widths[i], widths[i + 1], batch_first=True) for i in range(len(hidden)))
        self.head = nn.Linear(hidden[-1], n_out)

    def forward(self, x: torch.Tensor) -> torch.Tensor:  # x: batch × window × features
        for lstm in self.lstms:
            x, _ = lstm(x)
        return self.head(x[:, -1, :])


# ------------------------------------------------------------------------------------------------
# Metrics
# ------------------------------------------------------------------------------------------------
def smape(y: np.ndarray, y_hat: np.ndarray) -> float:
    denom = (np.abs(y) + np.abs(y_hat)) / 2.0
    ratio = np.divide(np.abs(y_hat - y), denom, out=np.zeros_like(denom), where=denom > 0)
    return float(100.0 * ratio.mean())


def output_metrics(y: np.ndarray, y_hat: np.ndarray) -> dict[str, float]:
    e = y_hat - y
    return {"rmse": float(np.sqrt(np.mean(e ** 2))), "smape_pct": smape(y, y_hat), "mae": float(np.mean(np.abs(e)))}


# ------------------------------------------------------------------------------------------------
# Model file (edwa_mlp v1)
# ------------------------------------------------------------------------------------------------
UNITS = {"v": "m/s", "omega": "rad/s", "v_dot": "m/s^2", "omega_dot": "rad/s^2", "tau_r": "N*m", "tau_l": "N*m",
         "r_x": "m", "r_y": "m", "m": "kg", "i_z": "kg*m^2",
         # The clean signals, for diagnostic rows only (no robot measures them): --inputs v_dot_true,...
         "v_true": "m/s", "omega_true": "rad/s", "v_dot_true": "m/s^2", "omega_dot_true": "rad/s^2"}


def f32(values: np.ndarray) -> list:
    """float32 values as JSON numbers that parse back to the same float32 (9 significant digits)."""
    arr = np.asarray(values, dtype=np.float32)
    if arr.ndim == 0:
        return float(f"{float(arr):.9g}")
    return [f32(v) for v in arr]


def export_mlp(net: nn.Sequential, name: str, task: str, inputs: list[str], outputs: list[str],
               x_norm: tuple[np.ndarray, np.ndarray], y_norm: tuple[np.ndarray, np.ndarray],
               training: dict[str, Any], metrics: dict[str, Any], description: str | None = None,
               window: dict[str, Any] | None = None) -> dict[str, Any]:
    """The model file (models/README.md): version 1, or version 2 with a `window` object (the
    windowed model 1 of scripts/train_window.py, whose inputs are named like tau_r[3])."""
    linears = [m for m in net if isinstance(m, nn.Linear)]
    doc = {
        "format": "edwa_mlp",
        "version": 1 if window is None else 2,
        "name": name,
        "task": task,
        "description": description or (f"{'model 1 (CoM)' if task == 'com' else 'model 2 (wheel torques)'}: "
                                        f"MLP {[l.out_features for l in linears[:-1]]}, tanh hidden layers, linear "
                                        "output; y = out_mean + out_std * net((x - in_mean) / in_std)"),
        "activation": "tanh",
        **({} if window is None else {"window": window}),
        "inputs": [{"name": n, "unit": UNITS[n.split("[")[0]]} for n in inputs],
        "outputs": [{"name": n, "unit": UNITS[n]} for n in outputs],
        "input_normalization": {"mean": f32(x_norm[0]), "std": f32(x_norm[1])},
        "output_normalization": {"mean": f32(y_norm[0]), "std": f32(y_norm[1])},
        "layers": [{"weights": f32(l.weight.detach().numpy()), "biases": f32(l.bias.detach().numpy())}
                   for l in linears],
        "training": training,
        "metrics": metrics,
    }
    # The text must give back exactly the trained float32 weights.
    back = json.loads(json.dumps(doc))
    for l, saved in zip(linears, back["layers"]):
        if not np.array_equal(np.asarray(saved["weights"], dtype=np.float32), l.weight.detach().numpy()):
            raise RuntimeError("model file weights do not round-trip to float32")
    return doc


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--data", type=pathlib.Path, required=True, help="dataset sidecar (.json) from make_dataset")
    p.add_argument("--model", choices=["1", "2"], required=True, help="1: CoM (r_x, r_y); 2: torques (tau_r, tau_l)")
    p.add_argument("--features", choices=["paper", "extended"], default="paper")
    p.add_argument("--inputs", default=None,
                   help="comma-separated input features overriding --features (for experiments, e.g. adding i_z)")
    p.add_argument("--method", choices=["mlp", "lstm"], default="mlp")
    p.add_argument("--name", default=None, help="model name (default model<N>_<features>)")
    p.add_argument("--out-model", type=pathlib.Path, help="model file to write (MLP only)")
    p.add_argument("--out-metrics", type=pathlib.Path, required=True, help="metrics JSON to write")
    p.add_argument("--golden", type=pathlib.Path, help="also write >= 1000 inputs and PyTorch outputs (MLP only)")
    p.add_argument("--epochs", type=int, default=None, help="maximum epochs (default 300 MLP, 60 LSTM)")
    p.add_argument("--patience", type=int, default=None, help="early stopping patience (default 20 MLP, 8 LSTM)")
    p.add_argument("--batch-size", type=int, default=None, help="default 512 MLP, 256 LSTM")
    p.add_argument("--lr", type=float, default=2e-3, help="Adam learning rate (halved on plateaus)")
    p.add_argument("--epoch-samples", type=int, default=None,
                   help="training samples drawn (without replacement) per epoch; default all (LSTM: 60000)")
    p.add_argument("--window", type=int, default=10, help="LSTM window, samples (10 = 0.2 s at 50 Hz)")
    p.add_argument("--max-minutes", type=float, default=None, help="stop training after this wall time")
    p.add_argument("--seed", type=int, default=1, help="seed of the weights' initialisation and the batch order")
    p.add_argument("--split-seed", type=int, default=None,
                   help="seed of the split by episode (default: --seed); fix it to compare seeds on one validation set")
    p.add_argument("--threads", type=int, default=1, help="torch threads (default 1: the machine is shared)")
    p.add_argument("--excite-shift-m", type=float, default=excitation.DEFAULT_SHIFT_M,
                   help="model 1's masked metrics: CoM change, m, whose torque effect decides if a sample is "
                        "exciting (default %(default)s; scripts/excitation.py)")
    p.add_argument("--excitation-tool", type=pathlib.Path, default=excitation.DEFAULT_TOOL,
                   help="dataset_excitation, the C++ tool that gives each sample's CoM sensitivity (default: the build's)")
    p.add_argument("--excite-torque-nm", type=float, default=excitation.DEFAULT_TORQUE_NM,
                   help="... and the wheel-torque change, N*m, it must reach (default %(default)s)")
    args = p.parse_args()

    torch.set_num_threads(args.threads)
    try:
        torch.set_num_interop_threads(args.threads)
    except RuntimeError:  # already set in this process
        pass
    torch.manual_seed(args.seed)
    np.random.seed(args.seed)
    task = "com" if args.model == "1" else "torque"
    inputs, outputs = FEATURE_SETS[(task, args.features)], OUTPUTS[task]
    if args.inputs:
        inputs = args.inputs.split(",")
        unknown = [c for c in inputs if c not in UNITS]
        if unknown:
            raise SystemExit(f"--inputs: unknown feature(s) {unknown}; known: {sorted(UNITS)}")
    lstm = args.method == "lstm"
    epochs = args.epochs or (60 if lstm else 300)
    patience = args.patience or (8 if lstm else 20)
    batch = args.batch_size or (256 if lstm else 512)
    epoch_samples = args.epoch_samples or (60000 if lstm else None)
    name = args.name or f"model{args.model}_{args.features}"
    if lstm and (args.out_model or args.golden):
        raise SystemExit("--out-model and --golden are for the MLP (the C++ side evaluates MLPs only)")

    t_start = time.time()
    log(f"loading {args.data}")
    cols, meta = load_dataset(args.data)
    episode = cols["episode"]
    missing = [c for c in inputs + outputs if c not in cols]
    if missing:
        raise SystemExit(f"{args.data}: no column(s) {missing}")
    x_all = np.stack([cols[c] for c in inputs], axis=1).astype(np.float32)
    y_all = np.stack([cols[c] for c in outputs], axis=1).astype(np.float32)
    split_seed = args.seed if args.split_seed is None else args.split_seed
    masks = split_by_episode(episode, split_seed)
    window = args.window if lstm else 1
    pos = position_in_episode(episode)
    scored = pos >= args.window - 1  # common test subset for MLP and LSTM (same --window)
    idx = {k: np.flatnonzero(m & (pos >= window - 1)) for k, m in masks.items()}
    test_idx = np.flatnonzero(masks["test"] & scored)
    log(f"{len(episode)} samples in {len(np.unique(episode))} episodes; train/val/test episodes "
        f"{len(np.unique(episode[masks['train']]))}/{len(np.unique(episode[masks['val']]))}/"
        f"{len(np.unique(episode[masks['test']]))}; {args.method} model {args.model} ({task}) "
        f"features {inputs} -> {outputs}")

    x_mean, x_std = x_all[masks["train"]].mean(0), x_all[masks["train"]].std(0)
    y_mean, y_std = y_all[masks["train"]].mean(0), y_all[masks["train"]].std(0)
    x_std = np.where(x_std > 1e-6 * np.maximum(1.0, np.abs(x_mean)), x_std, 1.0).astype(np.float32)
    y_std = np.where(y_std > 1e-9, y_std, 1.0).astype(np.float32)
    xn = torch.from_numpy((x_all - x_mean) / x_std)
    yn = torch.from_numpy((y_all - y_mean) / y_std)
    offsets = torch.arange(-window + 1, 1)

    def gather(rows: np.ndarray) -> torch.Tensor:
        r = torch.from_numpy(rows)
        return xn[r.unsqueeze(1) + offsets] if lstm else xn[r]

    net: nn.Module = StackedLstm(len(inputs), len(outputs), LSTM_HIDDEN) if lstm else \
        make_mlp(len(inputs), len(outputs), MLP_HIDDEN)
    opt = torch.optim.Adam(net.parameters(), lr=args.lr)
    sched = torch.optim.lr_scheduler.ReduceLROnPlateau(opt, factor=0.5, patience=max(2, patience // 4))
    loss_fn = nn.MSELoss()

    def predict_norm(rows: np.ndarray) -> torch.Tensor:
        net.eval()
        out = []
        with torch.no_grad():
            for s in range(0, len(rows), 8192):
                out.append(net(gather(rows[s:s + 8192])))
        net.train()
        return torch.cat(out) if out else torch.zeros(0, len(outputs))

    history: list[dict[str, float]] = []
    best_val, best_epoch, best_state = math.inf, 0, None
    rng = np.random.default_rng(args.seed)
    stopped = "max epochs"
    for epoch in range(1, epochs + 1):
        t0 = time.time()
        order = rng.permutation(idx["train"])
        if epoch_samples and epoch_samples < len(order):
            order = order[:epoch_samples]
        total, count = 0.0, 0
        for s in range(0, len(order), batch):
            rows = order[s:s + batch]
            xb, yb = gather(rows), yn[torch.from_numpy(rows)]
            opt.zero_grad()
            loss = loss_fn(net(xb), yb)
            loss.backward()
            opt.step()
            total += float(loss) * len(rows)
            count += len(rows)
        train_loss = total / max(count, 1)
        val_loss = float(loss_fn(predict_norm(idx["val"]), yn[torch.from_numpy(idx["val"])]))
        sched.step(val_loss)
        history.append({"epoch": epoch, "train_loss": train_loss, "val_loss": val_loss,
                        "lr": opt.param_groups[0]["lr"], "seconds": time.time() - t0})
        improved = val_loss < best_val * (1 - 1e-4)
        if improved:
            best_val, best_epoch = val_loss, epoch
            best_state = {k: v.detach().clone() for k, v in net.state_dict().items()}
        log(f"{name} {args.method} epoch {epoch}/{epochs}: train {train_loss:.5f} val {val_loss:.5f} "
            f"lr {opt.param_groups[0]['lr']:.2g} best {best_val:.5f} (epoch {best_epoch}) {time.time() - t0:.1f} s")
        if epoch - best_epoch >= patience:
            stopped = f"early stopping: no validation improvement for {patience} epochs"
            break
        if args.max_minutes and time.time() - t_start > 60 * args.max_minutes:
            stopped = f"time limit of {args.max_minutes} min"
            break
    if best_state is not None:
        net.load_state_dict(best_state)
    log(f"{name}: stopped ({stopped}); best validation loss {best_val:.5f} at epoch {best_epoch}")

    # ---- test metrics in physical units
    y_hat = predict_norm(test_idx).numpy() * y_std + y_mean
    y_true = y_all[test_idx]
    per_output: dict[str, Any] = {}
    for j, o in enumerate(outputs):
        m = output_metrics(y_true[:, j], y_hat[:, j])
        const = output_metrics(y_true[:, j], np.full_like(y_true[:, j], y_mean[j]))
        m["rmse_predicting_train_mean"] = const["rmse"]
        if task == "torque" and f"{o}_true" in cols:
            clean = cols[f"{o}_true"][test_idx]
            m["vs_clean_target"] = output_metrics(clean, y_hat[:, j])
            m["measurement_noise_rmse"] = float(np.sqrt(np.mean((y_true[:, j] - clean) ** 2)))
        if task == "com":
            m["abs_error_cm"] = {"mean": 100 * m["mae"], "rmse": 100 * m["rmse"],
                                 "p95": float(100 * np.percentile(np.abs(y_hat[:, j] - y_true[:, j]), 95))}
            ep = episode[test_idx]
            ids = np.unique(ep)
            mean_err = [abs(float(y_hat[ep == i, j].mean() - y_true[ep == i, j][0])) for i in ids]
            m["episode_mean_estimate_abs_error_cm"] = {"mean": 100 * float(np.mean(mean_err)),
                                                        "max": 100 * float(np.max(mean_err))}
        per_output[o] = m
    excitation_info: dict[str, Any] | None = None
    if task == "com":
        # The CoM shows in one sample's torques only through eq. 6's turning (r_x) and acceleration
        # (r_y) terms: score the model on the samples where those terms are large enough to see.
        s_rx, s_ry, ex_meta = excitation.sensitivities(args.data, args.excitation_tool)
        s_rx, s_ry = s_rx[test_idx], s_ry[test_idx]
        masks_ex = excitation.exciting_masks(s_rx, s_ry, args.excite_shift_m, args.excite_torque_nm)
        graded = {t: excitation.exciting_masks(s_rx, s_ry, args.excite_shift_m, t)
                  for t in (args.excite_torque_nm * f for f in excitation.GRADES)}
        wheel_r, half_b, sgv_path = ex_meta["wheel_radius_m"], ex_meta["half_track_m"], ex_meta["sgv_config"]
        for j, o in enumerate(outputs):
            per_output[o]["excitation"] = excitation.masked_rmse(y_true[:, j], y_hat[:, j], float(y_mean[j]),
                                                                 masks_ex[o])
            # The same at stricter thresholds: does the model learn more where the CoM shows more?
            per_output[o]["excitation_by_threshold"] = [
                {"torque_nm": t, **excitation.masked_rmse(y_true[:, j], y_hat[:, j], float(y_mean[j]), mk[o])}
                for t, mk in graded.items()]
        excitation_info = {
            "definition": excitation.definition(args.excite_shift_m, args.excite_torque_nm),
            "shift_m": args.excite_shift_m, "torque_nm": args.excite_torque_nm, "wheel_radius_m": wheel_r,
            "half_track_m": half_b, "sgv_config": sgv_path,
            "share_exciting_neither": float(np.mean(~masks_ex["r_x"] & ~masks_ex["r_y"])),
            "share_exciting_both": float(np.mean(masks_ex["r_x"] & masks_ex["r_y"]))}

    src = meta.get("source", {}).get("name", "?")
    noise = meta.get("noise", {}).get("type", "?")
    training = {"data_hash": "sha256:" + meta["sha256"], "data_file": str(args.data.name), "source": src,
                "noise": noise, "noise_definition": meta.get("noise", {}).get("definition", ""),
                "feature_set": args.features, "method": args.method, "seed": args.seed, "split_seed": split_seed,
                "epochs": len(history),
                "best_epoch": best_epoch, "stopped": stopped, "optimizer": f"Adam lr {args.lr}, halved on plateaus",
                "loss": "MSE on standardised outputs", "batch_size": batch,
                "epoch_samples": int(epoch_samples or len(idx["train"])),
                "split": f"by episode 70/15/15 (seed {split_seed})", "best_val_loss": best_val, "framework": f"torch {torch.__version__}"}
    if lstm:
        training["window_samples"] = args.window
    metrics = {
        "name": name, "method": args.method, "model": int(args.model), "task": task, "feature_set": args.features,
        "inputs": inputs, "outputs": outputs, "hidden": LSTM_HIDDEN if lstm else MLP_HIDDEN,
        "source": src, "noise": noise, "data": str(args.data), "data_hash": training["data_hash"],
        "samples": {"train": int(len(idx["train"])), "val": int(len(idx["val"])), "test": int(len(test_idx))},
        "episodes": {k: int(len(np.unique(episode[m]))) for k, m in masks.items()},
        "test_subset": f"test episodes, samples with at least {args.window - 1} earlier samples in their episode",
        "test": per_output, "training": training, "history": history,
        "train_seconds": time.time() - t_start,
    }
    if excitation_info:
        metrics["excitation"] = excitation_info
    args.out_metrics.parent.mkdir(parents=True, exist_ok=True)
    args.out_metrics.write_text(json.dumps(metrics, indent=1) + "\n")
    summary = ", ".join(f"{o} RMSE {m['rmse']:.4g} SMAPE {m['smape_pct']:.3g} %" for o, m in per_output.items())
    log(f"{name} {args.method} test: {summary}; wrote {args.out_metrics}")

    if not lstm and args.out_model:
        brief = {o: {"rmse": m["rmse"], "smape_pct": m["smape_pct"]} for o, m in per_output.items()}
        doc = export_mlp(net, name, task, inputs, outputs, (x_mean, x_std), (y_mean, y_std), training,
                         {"test": brief, "metrics_file": args.out_metrics.name, "test_samples": int(len(test_idx))})
        args.out_model.parent.mkdir(parents=True, exist_ok=True)
        args.out_model.write_text(json.dumps(doc, separators=(", ", ": ")) + "\n")
        log(f"wrote model file {args.out_model}")
    if not lstm and args.golden:
        # 1000 test samples and 100 drawn over mean ± 3 std, through the trained network in float32.
        g_rng = np.random.default_rng(args.seed + 1)
        pick = g_rng.choice(test_idx, size=min(1000, len(test_idx)), replace=False)
        extra = (x_mean + g_rng.uniform(-3, 3, size=(max(100, 1100 - len(pick)), len(inputs))) * x_std)
        xg = np.concatenate([x_all[pick], extra.astype(np.float32)]).astype(np.float32)
        xg = np.asarray(f32(xg), dtype=np.float32)  # exactly the values the file will hold
        with torch.no_grad():
            z = (torch.from_numpy(xg) - torch.from_numpy(x_mean)) / torch.from_numpy(x_std)
            yg = (net(z) * torch.from_numpy(y_std) + torch.from_numpy(y_mean)).numpy()
        model_ref = str(args.out_model) if args.out_model else ""
        try:
            model_ref = os.path.relpath(args.out_model, pathlib.Path(__file__).resolve().parent.parent)
        except (TypeError, ValueError):
            pass
        golden = {"model": model_ref, "torch": torch.__version__, "inputs_names": inputs, "outputs_names": outputs,
                  "note": "outputs computed by PyTorch (float32) from the trained network; C++ must match 1e-5 relative",
                  "inputs": f32(xg), "outputs": f32(yg)}
        args.golden.parent.mkdir(parents=True, exist_ok=True)
        args.golden.write_text(json.dumps(golden, separators=(",", ":")) + "\n")
        log(f"wrote {len(xg)} golden vectors to {args.golden}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
