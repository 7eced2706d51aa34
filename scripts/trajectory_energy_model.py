#!/usr/bin/env python3
"""A trajectory-level energy model (the paper's "vectors of velocities") tried on
trajectory_energy_bench's replayed candidates (issue 17, item 3).

Each candidate's v/ω profile (ramp from (v0, ω0) to its sample, then held) is sampled at K points
over its window; ridge regression on features of that velocity vector and the load (mass, CoM)
predicts its mean battery power, times the window its energy. Fitted and scored with 5-fold
cross-validation grouped by planning cycle (a cycle's candidates are never split between fit and
test), so the figures are out of sample; scored with the same measures as the report, beside the
physics and mlp predictors' on the same records. Also fitted the same way: the physics predictor
plus a ridge correction of its mean power (the headroom a learned trajectory-level correction has). Prints a Markdown table; --json writes the figures.

usage: scripts/trajectory_energy_model.py [--report report/trajectory_energy.json] [--json OUT] [--md OUT]
"""
from __future__ import annotations

import argparse
import json
import sys
from typing import Dict, List

import numpy as np

K = 9  # points of the velocity vector over the window


def profile_points(r: Dict[str, float]) -> np.ndarray:
    """v and ω of the candidate at K points over its window (its ramps as the record gives them)."""
    T = r["duration_s"]
    t = (np.arange(K) + 0.5) / K * T
    out = []
    for u0, us, ramp in ((r["v0_mps"], r["v_sample_mps"], r["ramp_v_s"]), (r["w0_rps"], r["w_sample_rps"], r["ramp_w_s"])):
        out.append(u0 + (us - u0) * np.minimum(t, ramp) / ramp)
    return np.stack(out)  # 2 × K


def features(r: Dict[str, float]) -> np.ndarray:
    v, w = profile_points(r)
    T = r["duration_s"]
    dv = np.diff(np.concatenate([[r["v0_mps"]], v])) / (T / K)  # acceleration at each point
    dw = np.diff(np.concatenate([[r["w0_rps"]], w])) / (T / K)
    m, cx, cy = r["mass_kg"], r["com_x_m"], r["com_y_m"]
    per_point = [v, np.abs(w), v * v, w * w, np.abs(v * w), np.maximum(dv, 0) * v, np.maximum(dv, 0) ** 2,
                 np.abs(dw) * np.abs(w), dw * dw, np.abs(dv)]
    base = np.array([f.mean() for f in per_point])  # means over the window: the mean power's terms
    load = np.array([1.0, m / 100.0, cx * m / 100.0, cy * m / 100.0])
    return np.concatenate([np.outer(load, np.concatenate([[1.0], base])).ravel(), [1.0 / T]])


def spearman(a: np.ndarray, b: np.ndarray) -> float:
    def ranks(x: np.ndarray) -> np.ndarray:
        order = np.argsort(x, kind="stable")
        r = np.empty(len(x))
        i = 0
        xs = x[order]
        while i < len(x):
            j = i
            while j + 1 < len(x) and xs[j + 1] == xs[i]:
                j += 1
            r[order[i:j + 1]] = 0.5 * (i + j)
            i = j + 1
        return r
    ra, rb = ranks(a), ranks(b)
    ra -= ra.mean()
    rb -= rb.mean()
    d = np.sqrt((ra * ra).sum() * (rb * rb).sum())
    return float((ra * rb).sum() / d) if d > 0 else float("nan")


def p95(x: np.ndarray) -> float:
    """The 95th percentile as trajectory_energy_bench takes it: the sorted value at index ⌊0.95 n⌋."""
    xs = np.sort(x)
    return float(xs[min(len(xs) - 1, int(0.95 * len(xs)))])


def score(pred: np.ndarray, meas: np.ndarray, cycles: np.ndarray, gap: float) -> Dict[str, float]:
    rel = (pred - meas) / meas
    rho, right, pairs, right_gap, pairs_gap = [], 0, 0, 0, 0
    for c in np.unique(cycles):
        i = np.where(cycles == c)[0]
        if len(i) < 2:
            continue
        p, m = pred[i], meas[i]
        s = spearman(p, m)
        if np.isfinite(s):
            rho.append(s)
        g = gap * np.median(m)
        for a in range(len(i)):
            for b in range(a + 1, len(i)):
                dm = m[a] - m[b]
                if dm == 0:
                    continue
                ok = (p[a] - p[b]) * dm > 0
                pairs += 1
                right += ok
                if abs(dm) > g:
                    pairs_gap += 1
                    right_gap += ok
    return {"rel_median": float(np.median(np.abs(rel))), "rel_p95": p95(np.abs(rel)),
            "bias_mean": float(rel.mean()), "spearman_median": float(np.median(rho)), "spearman_mean": float(np.mean(rho)),
            "pairs_right": right / pairs, "pairs_right_beyond_gap": right_gap / pairs_gap}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--report", default="report/trajectory_energy.json")
    ap.add_argument("--json", default="", help="write the figures here")
    ap.add_argument("--md", default="", help="write the table and what it says here")
    ap.add_argument("--ridge", type=float, default=1e-3, help="ridge weight on the standardised features")
    ap.add_argument("--folds", type=int, default=5)
    args = ap.parse_args()
    rep = json.load(open(args.report))
    cols = rep["record_columns"]
    rows: List[Dict[str, float]] = [dict(zip(cols, r)) for r in rep["records"]]
    X = np.array([features(r) for r in rows])
    T = np.array([r["duration_s"] for r in rows])
    meas = np.array([r["measured_j"] for r in rows])
    cycle_ids = {}
    cycles = np.array([cycle_ids.setdefault((r["load_case"], r["cycle"]), len(cycle_ids)) for r in rows])
    rng = np.random.default_rng(1)
    fold_of_cycle = rng.permutation(len(cycle_ids)) % args.folds
    fold = fold_of_cycle[cycles]
    physics = np.array([r["physics_j"] for r in rows])
    pred = np.empty(len(rows))
    resid = np.empty(len(rows))  # physics plus a learned correction of its mean power
    for k in range(args.folds):
        fit, test = fold != k, fold == k
        mu, sd = X[fit].mean(0), X[fit].std(0)
        sd[sd == 0] = 1.0
        Z = (X - mu) / sd
        Z[:, sd == 1.0] = X[:, sd == 1.0]
        y = meas[fit] / T[fit]  # mean power
        A = Z[fit]
        coef = np.linalg.solve(A.T @ A + args.ridge * len(y) * np.eye(A.shape[1]), A.T @ y)
        pred[test] = (Z[test] @ coef) * T[test]
        y = (meas[fit] - physics[fit]) / T[fit]
        coef = np.linalg.solve(A.T @ A + args.ridge * len(y) * np.eye(A.shape[1]), A.T @ y)
        resid[test] = physics[test] + (Z[test] @ coef) * T[test]
        print(f"fold {k + 1}/{args.folds}: {test.sum()} candidates", file=sys.stderr)
    gap = rep.get("pair_gap_share", 0.02)
    out = {}
    for name, p in (("physics", physics), ("mlp", np.array([r["mlp_j"] for r in rows])),
                    ("trajectory ridge (CV)", pred), ("physics + trajectory ridge residual (CV)", resid)):
        out[name] = score(p, meas, cycles, gap)
    lines = [f"{len(rows)} candidates of {len(cycle_ids)} cycles ({args.report}, commit {rep.get('commit', '?')}), "
             f"{args.folds}-fold cross-validation grouped by cycle, {X.shape[1]} features, ridge {args.ridge}", "",
             "| predictor | rel. median | rel. p95 | bias | ρ median | ρ mean | pairs right | beyond gap |",
             "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for name, s in out.items():
        lines.append(f"| {name} | {100 * s['rel_median']:.1f} % | {100 * s['rel_p95']:.1f} % | {100 * s['bias_mean']:+.1f} % | "
                     f"{s['spearman_median']:.3f} | {s['spearman_mean']:.3f} | {100 * s['pairs_right']:.1f} % | "
                     f"{100 * s['pairs_right_beyond_gap']:.1f} % |")
    print("\n".join(lines))
    if args.md:
        best = max(("physics", "mlp"), key=lambda n: out[n]["pairs_right"])
        beats = [n for n in out if n not in ("physics", "mlp") and
                 all(out[n][k] > max(out["physics"][k], out["mlp"][k]) for k in ("spearman_mean", "pairs_right", "pairs_right_beyond_gap"))]
        verdict = (f"Beats both predictors on every ranking measure: {', '.join(beats)}." if beats else
                   f"No trajectory-level model here beats both predictors on the ranking measures (ρ mean, pairs right, "
                   f"beyond the gap); the best of the two is `{best}`. Nothing is shipped as a predictor.")
        with open(args.md, "w") as f:
            f.write("# A trajectory-level energy model, tried\n\nGenerated by `scripts/trajectory_energy_model.py --report "
                    f"{args.report}` (`make bench`). {__doc__.split(chr(10) + chr(10))[1].replace(chr(10), ' ')}\n\n")
            f.write("\n".join(lines) + "\n\n" + verdict + "\n")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"candidates": len(rows), "cycles": len(cycle_ids), "folds": args.folds, "features": int(X.shape[1]),
                       "ridge": args.ridge, "scores": out}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
