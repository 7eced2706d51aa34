"""Which samples can show the CoM at all: the excitation of eq. 6 (DESIGN.md §4.2).

One sample's wheel torques change with the CoM only through eq. 6's turning terms (r_x) and its
acceleration terms (r_y); a sample driving straight at constant speed has the same torques whatever
the CoM, so no per-sample model can read the CoM from it. The physics is C++'s
(`comTorqueSensitivity`, include/energy_dwa_local_planner/dynamics/regressor.hpp, from eq. 6's
regressor): the tool `dataset_excitation` writes, beside a dataset, each sample's sensitivities s_rx
and s_ry (the larger wheel's |∂τ/∂r_x|, |∂τ/∂r_y|, N·m per m, on the clean signals and the true load).
This module reads them and applies the thresholds: a sample is *exciting* for r_x (r_y) when a CoM
change of `shift_m` changes the larger wheel torque by at least `torque_nm`, by default 5 cm and
0.2 N·m, about the torque noise σ of noise type 1 (0.05 × the torques' std of ~4 N·m).

numpy only, no torch: scripts/train.py uses it for model 1's masked metrics, test/scripts/
test_excitation.py tests it.
"""
from __future__ import annotations

import json
import pathlib
import subprocess
from typing import Any

import numpy as np

import dataset_io

DEFAULT_SHIFT_M = 0.05
DEFAULT_TORQUE_NM = 0.2
# Stricter thresholds, as multiples of the torque threshold, for the graded masked metrics.
GRADES = (1.0, 2.0, 3.0, 5.0)
ROOT = pathlib.Path(__file__).resolve().parent.parent
DEFAULT_TOOL = ROOT / ".build" / "ws" / "devel" / "lib" / "energy_dwa_local_planner" / "dataset_excitation"


def sensitivities(dataset: pathlib.Path, tool: pathlib.Path = DEFAULT_TOOL) -> tuple[np.ndarray, np.ndarray, dict]:
    """(s_rx, s_ry, its sidecar) of the dataset whose sidecar is `dataset`: read from
    <stem>_excitation.{bin,json} beside it, made (or remade, when it belongs to other data) by
    `tool` first."""
    dataset = pathlib.Path(dataset)
    side = dataset.with_name(dataset.stem + "_excitation.json")
    of = json.loads(dataset.read_text())["sha256"]
    if not side.exists() or json.loads(side.read_text()).get("of") != of:
        if not pathlib.Path(tool).exists():
            raise SystemExit(f"{tool}: not built (make build); it computes {side.name} for {dataset}")
        subprocess.run([str(tool), "--data", str(dataset), "--out", str(side.with_suffix(""))], check=True)
    cols, meta = dataset_io.read_dataset(side, ("s_rx", "s_ry"))
    cols = {k: v.astype(np.float64) for k, v in cols.items()}
    return cols["s_rx"], cols["s_ry"], meta


def exciting_masks(s_rx: np.ndarray, s_ry: np.ndarray, shift_m: float = DEFAULT_SHIFT_M,
                   torque_nm: float = DEFAULT_TORQUE_NM) -> dict[str, np.ndarray]:
    """Boolean masks {'r_x': ..., 'r_y': ...}: the samples whose torques a `shift_m` CoM change moves
    by at least `torque_nm`, from their sensitivities (N·m per m)."""
    if shift_m <= 0 or torque_nm <= 0:
        raise ValueError(f"shift_m = {shift_m}, torque_nm = {torque_nm}: expected both > 0")
    return {"r_x": np.asarray(s_rx) * shift_m >= torque_nm, "r_y": np.asarray(s_ry) * shift_m >= torque_nm}


def definition(shift_m: float, torque_nm: float) -> str:
    return (f"exciting for r_x (r_y): a {100 * shift_m:g} cm change of r_x (r_y) changes the larger wheel torque "
            f"by at least {torque_nm:g} N*m by eq. 6 (comTorqueSensitivity, regressor.hpp), on the clean signals: "
            f"(r m/2)(w^2 + |w v + 2 r_x w_dot|/b) * {shift_m:g} >= {torque_nm:g} for r_x (turning terms), "
            f"(r m/2)(|w_dot| + |v_dot - 2 r_y w_dot|/b) * {shift_m:g} >= {torque_nm:g} for r_y (acceleration terms)")


def masked_rmse(y: np.ndarray, y_hat: np.ndarray, baseline: float, mask: np.ndarray) -> dict[str, Any]:
    """RMSE of y_hat and of the constant `baseline` on the masked samples and on the rest."""
    y, y_hat, mask = np.asarray(y, dtype=np.float64), np.asarray(y_hat, dtype=np.float64), np.asarray(mask, bool)
    if y.shape != y_hat.shape or y.shape != mask.shape:
        raise ValueError(f"shapes y {y.shape}, y_hat {y_hat.shape}, mask {mask.shape}: expected equal")

    def part(sel: np.ndarray) -> dict[str, Any]:
        n = int(sel.sum())
        if n == 0:
            return {"samples": 0, "rmse": None, "rmse_predicting_train_mean": None}
        return {"samples": n, "rmse": float(np.sqrt(np.mean((y_hat[sel] - y[sel]) ** 2))),
                "rmse_predicting_train_mean": float(np.sqrt(np.mean((baseline - y[sel]) ** 2)))}

    return {"share_exciting": float(mask.mean()) if mask.size else 0.0, "exciting": part(mask),
            "not_exciting": part(~mask)}
