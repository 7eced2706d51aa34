"""Which samples can show the CoM at all: the excitation of eq. 6 (DESIGN.md §4.2).

Eq. 6 (include/energy_dwa_local_planner/dynamics/kinetic_model.hpp):
    m v̇ − m r_y ω̇ − m r_x ω²                      = (τ_r + τ_l)/r
   −m r_y v̇ + (I_G + m(r_x² + r_y²)) ω̇ + m r_x ω v = b(τ_r − τ_l)/r
so with τ_r,l = (r/2)(F ± T/b), F and T the left-hand sides, one sample's wheel torques change with
the CoM by
    ∂τ_r,l/∂r_x = (r m / 2)(−ω² ± (ω v + 2 r_x ω̇)/b)     (the turning terms)
    ∂τ_r,l/∂r_y = (r m / 2)(−ω̇ ± (2 r_y ω̇ − v̇)/b)       (the acceleration terms)
and the larger of the two wheels' sensitivities is |a| + |c| for a ± c. A sample driving straight at
constant speed (ω = ω̇ = v̇ = 0) has zero sensitivity to both: its torques are the same whatever the
CoM (up to the rolling-resistance split, which eq. 6 leaves out), so no per-sample model can read the
CoM from it. A sample is *exciting* for r_x (r_y) when a CoM change of `shift_m` changes the larger
wheel torque by at least `torque_nm` — by default 5 cm and 0.2 N·m, about the torque noise σ of
noise type 1 (0.05 × the torques' std of ~4 N·m).

Pure numpy, no torch: scripts/train.py uses it for model 1's masked metrics, test/scripts/
test_excitation.py tests it.
"""
from __future__ import annotations

import pathlib
from typing import Any

import numpy as np

DEFAULT_SHIFT_M = 0.05
DEFAULT_TORQUE_NM = 0.2
# Stricter thresholds, as multiples of the torque threshold, for the graded masked metrics.
GRADES = (1.0, 2.0, 3.0, 5.0)


def com_sensitivity(v: np.ndarray, omega: np.ndarray, v_dot: np.ndarray, omega_dot: np.ndarray,
                    r_x: np.ndarray, r_y: np.ndarray, m: np.ndarray, wheel_radius_m: float,
                    half_track_m: float) -> tuple[np.ndarray, np.ndarray]:
    """max over the two wheels of |∂τ/∂r_x| and |∂τ/∂r_y| from eq. 6, N·m per m of CoM offset."""
    v, omega, v_dot, omega_dot, r_x, r_y, m = (np.asarray(a, dtype=np.float64)
                                                for a in (v, omega, v_dot, omega_dot, r_x, r_y, m))
    half = 0.5 * wheel_radius_m * m
    s_x = half * (omega ** 2 + np.abs(omega * v + 2.0 * r_x * omega_dot) / half_track_m)
    s_y = half * (np.abs(omega_dot) + np.abs(v_dot - 2.0 * r_y * omega_dot) / half_track_m)
    return s_x, s_y


def exciting_masks(cols: dict[str, np.ndarray], wheel_radius_m: float, half_track_m: float,
                   shift_m: float = DEFAULT_SHIFT_M, torque_nm: float = DEFAULT_TORQUE_NM
                   ) -> dict[str, np.ndarray]:
    """Boolean masks {'r_x': ..., 'r_y': ...}: the samples whose torques a `shift_m` CoM change moves by
    at least `torque_nm`. Uses the clean signals (*_true columns) where the dataset has them: the
    excitation is a property of the motion, not of the noise on its measurement."""
    if shift_m <= 0 or torque_nm <= 0:
        raise ValueError(f"shift_m = {shift_m}, torque_nm = {torque_nm}: expected both > 0")

    def col(name: str) -> np.ndarray:
        return cols[f"{name}_true"] if f"{name}_true" in cols else cols[name]

    s_x, s_y = com_sensitivity(col("v"), col("omega"), col("v_dot"), col("omega_dot"), cols["r_x"], cols["r_y"],
                               cols["m"], wheel_radius_m, half_track_m)
    return {"r_x": s_x * shift_m >= torque_nm, "r_y": s_y * shift_m >= torque_nm}


def definition(shift_m: float, torque_nm: float) -> str:
    return (f"exciting for r_x (r_y): a {100 * shift_m:g} cm change of r_x (r_y) changes the larger wheel torque "
            f"by at least {torque_nm:g} N*m by eq. 6, on the clean signals: (r m/2)(w^2 + |w v + 2 r_x w_dot|/b) "
            f"* {shift_m:g} >= {torque_nm:g} for r_x (turning terms), (r m/2)(|w_dot| + |v_dot - 2 r_y w_dot|/b) "
            f"* {shift_m:g} >= {torque_nm:g} for r_y (acceleration terms)")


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


def drive_geometry(sidecar_meta: dict[str, Any], fallback_config: pathlib.Path) -> tuple[float, float, str]:
    """(wheel radius m, half track m, config path) of the dataset's vehicle, from the SGV config the
    sidecar names (config.sgv, config.vehicle), following `base:` presets; `fallback_config` when the
    sidecar's path does not exist here."""
    import yaml  # only needed here; the unit tests of the arithmetic do not need it

    cfg = sidecar_meta.get("config", {})
    path = pathlib.Path(cfg.get("sgv", ""))
    if not path.is_file():
        path = fallback_config
    doc = yaml.safe_load(path.read_text())
    name = cfg.get("vehicle") or doc["default_vehicle"]
    vehicles = doc["vehicles"]
    merged: dict[str, Any] = {}
    chain = []
    while name:
        if name not in vehicles or name in chain:
            raise SystemExit(f"{path}: vehicle {name!r}: not found (or a cycle of base: presets)")
        chain.append(name)
        merged = {**vehicles[name], **merged}
        name = vehicles[name].get("base")
    return float(merged["wheel_radius_m"]), float(merged["half_track_m"]), str(path)
