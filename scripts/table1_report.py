#!/usr/bin/python3
"""Our Table 1 on both data sources beside the paper's: report/table1.json, .md and .png.

Reads the metrics JSON files that scripts/train.py wrote (one per source x method x model x feature
set x noise type: RUNS/<source>/<method>_model<k>_<features>_noise<T>.json, as scripts/run_table1.py
names them; a file directly in RUNS counts for the source its metrics name) and the paper's numbers
from reference/paper_tables.json. Sources: `model` (eq. 6 and the low-level controller, the paper's
way of making its dataset) and `sim` (the ODE simulator). The PNG is in the style of the paper's
Fig. 7, one row of panels per source: test RMSE against the noise type, MLP in blue, LSTM in green,
the paper's values dotted. Every number in the report comes from those files.
"""
from __future__ import annotations

import argparse
import json
import pathlib
import re
import sys
from typing import Any

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402

import dataset_io  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
NOISES = ["1", "2", "3", "stress"]
NOISE_LABEL = {"1": "type 1", "2": "type 2\n(+10 %)", "3": "type 3\n(+20 %)", "stress": "stress\n(x4)"}
FEATURE_LABEL = {"paper": "paper", "extended": "extended (+v̇, ω̇, m)", "extended_iz": "extended + I_z",
                 "clean_accel_iz": "extended + I_z, clean v̇, ω̇ (diagnostic)"}
PAPER_KEYS = {"r_x": "rx", "r_y": "ry", "tau_r": "tau_r", "tau_l": "tau_l"}
SOURCES = ["model", "sim"]
SOURCE_LABEL = {"model": "model (eq. 6 + controller)", "sim": "sim (ODE simulator)"}
# A paper figure counts as reproduced when ours is at most this much above it.
REPRODUCED_WITHIN = 1.10
STEM = re.compile(r"^(mlp|lstm)_model([12])_(paper|extended_iz|extended|clean_accel_iz)_noise(1|2|3|stress)$")


def load_runs(runs: pathlib.Path) -> list[dict[str, Any]]:
    rows = []
    paths = sorted(runs.glob("*.json")) + [p for s in SOURCES for p in sorted((runs / s).glob("*.json"))]
    for path in paths:
        m = STEM.match(path.stem)
        if not m:
            continue
        metrics = json.loads(path.read_text())
        source = path.parent.name if path.parent != runs else metrics.get("source", "?")
        if source != metrics.get("source"):
            sys.exit(f"{path}: its metrics say source {metrics.get('source')!r}, its folder {source!r}")
        rows.append({"source": source, "method": m[1], "model": int(m[2]), "features": m[3], "noise": m[4],
                     "metrics": metrics})
    return rows


def expected_stems() -> list[str]:
    """Every run scripts/run_table1.py makes by default per source (the LSTM skips the stress level)."""
    stems = []
    for method in ("mlp", "lstm"):
        for model in ("1", "2"):
            for features in ("paper", "extended"):
                for noise in NOISES:
                    if not (method == "lstm" and noise == "stress"):
                        stems.append(f"{method}_model{model}_{features}_noise{noise}")
    return stems + [f"mlp_model2_extended_iz_noise{n}" for n in NOISES] + ["mlp_model2_clean_accel_iz_noise1"]


def skill(rmse: float, baseline: float | None) -> float | None:
    """1 - RMSE / RMSE of predicting the training mean: 0 = learned nothing, 1 = exact."""
    return None if not baseline else 1.0 - rmse / baseline


def paper_value(paper: dict, method: str, model: int, output: str, kind: str, noise: str) -> float | None:
    if noise not in ("1", "2", "3"):
        return None
    block = paper["table1_parameter_estimation"][method.upper()][f"model{model}"]
    return block[f"{PAPER_KEYS[output]}_{kind}"][int(noise) - 1]


def fmt(x: float | None, digits: int = 3) -> str:
    if x is None:
        return "–"
    return f"{x:.{digits}g}" if abs(x) < 1000 else f"{x:.0f}"


def build(rows: list[dict], paper: dict) -> dict[str, Any]:
    table = []
    for r in rows:
        m = r["metrics"]
        entry: dict[str, Any] = {"source": r["source"], "method": r["method"].upper(), "model": r["model"], "features": r["features"],
                                 "inputs": m["inputs"], "noise": r["noise"], "test_samples": m["samples"]["test"],
                                 "test_episodes": m["episodes"]["test"], "epochs": m["training"]["epochs"],
                                 "train_seconds": round(m["train_seconds"], 1), "outputs": {}}
        for o, v in m["test"].items():
            out = {"rmse": v["rmse"], "smape_pct": v["smape_pct"], "mae": v["mae"],
                   "rmse_predicting_train_mean": v["rmse_predicting_train_mean"],
                   "paper_rmse": paper_value(paper, r["method"], r["model"], o, "rmse", r["noise"]),
                   "paper_smape_pct": paper_value(paper, r["method"], r["model"], o, "smape", r["noise"])}
            if "vs_clean_target" in v:
                out["rmse_vs_clean"] = v["vs_clean_target"]["rmse"]
                out["smape_pct_vs_clean"] = v["vs_clean_target"]["smape_pct"]
                out["measurement_noise_rmse"] = v["measurement_noise_rmse"]
            if "abs_error_cm" in v:
                out["abs_error_cm"] = v["abs_error_cm"]
                out["episode_mean_estimate_abs_error_cm"] = v["episode_mean_estimate_abs_error_cm"]
            for k in ("excitation", "excitation_by_threshold"):
                if k in v:
                    out[k] = v[k]
            out["skill_vs_train_mean"] = skill(v["rmse"], v["rmse_predicting_train_mean"])
            if out["paper_rmse"] is not None:
                out["paper_rmse_reproduced"] = v["rmse"] <= REPRODUCED_WITHIN * out["paper_rmse"]
            entry["outputs"][o] = out
        if "excitation" in m:
            entry["excitation"] = m["excitation"]
        entry["run_settings"] = {k: m["training"].get(k) for k in ("epochs", "best_epoch", "stopped", "epoch_samples")}
        table.append(entry)
    order = {"MLP": 0, "LSTM": 1}
    table.sort(key=lambda e: (SOURCES.index(e["source"]) if e["source"] in SOURCES else 9, e["model"],
                              order[e["method"]], list(FEATURE_LABEL).index(e["features"]), NOISES.index(e["noise"])))
    return {"rows": table}


def find(table: list[dict], source: str, method: str, model: int, features: str, noise: str) -> dict | None:
    for e in table:
        if (e["source"], e["method"], e["model"], e["features"], e["noise"]) == (source, method, model, features, noise):
            return e
    return None


def goals(table: list[dict]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for source in SOURCES:
        e = find(table, source, "MLP", 2, "extended", "1")
        if e:
            o = e["outputs"]
            out[f"{source}: model2_torque_rmse_under_0.22_noise1_extended"] = {
                "source": source, "target_nm": 0.22, "tau_r_rmse": o["tau_r"]["rmse"], "tau_l_rmse": o["tau_l"]["rmse"],
                "tau_r_rmse_vs_clean": o["tau_r"].get("rmse_vs_clean"), "tau_l_rmse_vs_clean": o["tau_l"].get("rmse_vs_clean"),
                "reached": max(o["tau_r"]["rmse"], o["tau_l"]["rmse"]) < 0.22}
        for features in ("paper", "extended"):
            e = find(table, source, "MLP", 1, features, "1")
            if e:
                o = e["outputs"]
                out[f"{source}: model1_com_rmse_under_0.08_0.06_noise1_{features}"] = {
                    "source": source, "features": features,
                    "target_m": [0.08, 0.06], "r_x_rmse": o["r_x"]["rmse"], "r_y_rmse": o["r_y"]["rmse"],
                    "r_x_rmse_predicting_train_mean": o["r_x"]["rmse_predicting_train_mean"],
                    "r_y_rmse_predicting_train_mean": o["r_y"]["rmse_predicting_train_mean"],
                    "reached": o["r_x"]["rmse"] < 0.08 and o["r_y"]["rmse"] < 0.06,
                    "caveat": "our CoM spread is narrower than the paper's +-0.25 m range: even predicting the "
                              "training mean gives an RMSE near or below the paper's numbers; compare with that baseline"}
    return out


def read_columns(sidecar: pathlib.Path, names: list[str]) -> dict[str, np.ndarray]:
    """Columns of a make_dataset file, as float64 (no hash check: train.py checked it when it trained on it)."""
    return {k: v.astype(np.float64) for k, v in dataset_io.read_dataset(sidecar, names)[0].items()}


def acceleration_noise(sidecar: pathlib.Path, wheel_radius_m: float, half_track_m: float) -> dict[str, Any] | None:
    """How well one sample knows its inertial torque: the RMS error of the derived accelerations
    against the clean ones, and the wheel-torque error it makes in eq. 6's inertial terms,
    (r/2) sqrt((m e_v̇)² + (I_z e_ω̇ / b)²), RMS over the samples."""
    if not sidecar.exists():
        return None
    c = read_columns(sidecar, ["v_dot", "v_dot_true", "omega_dot", "omega_dot_true", "m", "i_z"])
    e_v, e_w = c["v_dot"] - c["v_dot_true"], c["omega_dot"] - c["omega_dot_true"]
    torque = 0.5 * wheel_radius_m * np.sqrt((c["m"] * e_v) ** 2 + (c["i_z"] * e_w / half_track_m) ** 2)
    return {"v_dot_error_rms": float(np.sqrt(np.mean(e_v ** 2))), "omega_dot_error_rms": float(np.sqrt(np.mean(e_w ** 2))),
            "inertial_torque_error_rms_nm": float(np.sqrt(np.mean(torque ** 2))),
            "v_dot_true_std": float(np.std(c["v_dot_true"])), "omega_dot_true_std": float(np.std(c["omega_dot_true"]))}


def setup_info(rows: list[dict]) -> dict[str, Any]:
    info: dict[str, Any] = {"sources": {}}
    for r in rows:
        src = info["sources"].setdefault(r["source"], {})
        if r["method"] == "mlp" and r["model"] == 1 and r["features"] == "paper":
            m = r["metrics"]
            side_path = pathlib.Path(m["data"])
            side = json.loads(side_path.read_text()) if side_path.exists() else {}
            src[f"noise {r['noise']}"] = {
                "dataset": side_path.name, "data_hash": m["data_hash"], "samples": side.get("samples"),
                "episodes": side.get("episodes"), "definition": m["training"].get("noise_definition"),
                "sigma": side.get("noise", {}).get("sigma"), "signal_std": side.get("noise", {}).get("signal_std")}
            ex = m.get("excitation")
            if ex and side:
                src[f"noise {r['noise']}"]["acceleration_noise"] = acceleration_noise(
                    side_path, ex["wheel_radius_m"], ex["half_track_m"])
            if side and "description" not in src:
                src["description"] = side["source"]["description"]
                src["derivative_filter"] = side["derivative_filter"]["description"]
                src["loads"] = side["loads"]
                src["profiles"] = side["profiles"]["description"]
                src["generation"] = side["generation"]
        src["train_minutes_total"] = round(src.get("train_minutes_total", 0.0) + r["metrics"]["train_seconds"] / 60, 1)
    any_row = rows[0]["metrics"] if rows else {}
    info["split"] = any_row.get("training", {}).get("split")
    info["test_subset"] = any_row.get("test_subset")
    for method in ("mlp", "lstm"):
        rs = [r for r in rows if r["method"] == method]
        if rs:
            t = [r["metrics"]["training"] for r in rs]
            info[f"{method}_runs"] = {
                "rows": len(rs), "epochs_run": [min(x["epochs"] for x in t), max(x["epochs"] for x in t)],
                "rows_stopped_at_the_epoch_cap": sum(x["stopped"] == "max epochs" for x in t),
                "epoch_samples": sorted({x["epoch_samples"] for x in t}),
                "window_samples": t[0].get("window_samples")}
    return info


def both(o: dict, keys: list[str], field: str, digits: int = 3) -> str:
    return " / ".join(fmt(o[k].get(field), digits) for k in keys)


def markdown(doc: dict[str, Any]) -> str:
    table, setup = doc["rows"], doc["setup"]
    sources = [s for s in SOURCES if any(e["source"] == s for e in table)]
    lines = ["# Table 1: parameter estimation on both data sources, beside the paper's", "",
             "Generated by `scripts/table1_report.py` from the runs of `scripts/run_table1.py`; numbers in "
             "`report/table1.json`, figure `report/table1.png`. Paper values: `reference/paper_tables.json` "
             "(paper Table 1; the paper gives one feature set per model and no stress level).", ""]
    for s in sources:
        si = setup["sources"].get(s, {})
        n1 = si.get("noise 1", {})
        lines += [f"**Source `{s}`.** {si.get('description', '')}. {n1.get('samples', '?')} samples at 50 Hz in "
                  f"{n1.get('episodes', '?')} episodes; loads: CoM r_x {si.get('loads', {}).get('r_x_m_range', '?')} m, "
                  f"r_y {si.get('loads', {}).get('r_y_m_range', '?')} m, mass {si.get('loads', {}).get('mass_kg_range', '?')} kg. "
                  f"Noise-1 dataset `{n1.get('dataset', '?')}` ({n1.get('data_hash', '?')[:19]}…).", ""]
    any_src = setup["sources"].get(sources[0], {}) if sources else {}
    n1 = any_src.get("noise 1", {})
    lines += ["**Both sources** use the same generator seed (the same load sets and command profiles), the same "
              f"split by episode ({setup.get('split')}), and metrics on the {setup.get('test_subset', 'test episodes')}. "
              f"Noise: {n1.get('definition', '')}. Type 2 and 3 multiply σ by 1.1 and 1.2, stress by 4. "
              f"Accelerations: {any_src.get('derivative_filter', '')}", ""]
    run_lines = []
    for method in ("mlp", "lstm"):
        r = setup.get(f"{method}_runs")
        if r:
            run_lines.append(f"{method.upper()}: {r['rows']} rows, {r['epochs_run'][0]}-{r['epochs_run'][1]} epochs run "
                             f"of {', '.join(str(x) for x in r['epoch_samples'])} samples each, "
                             f"{r['rows_stopped_at_the_epoch_cap']} row(s) stopped by the epoch cap rather than by early "
                             "stopping")
    lines += ["**Runs.** " + "; ".join(run_lines) + ". " + doc.get("run_note", ""), ""]
    lines += ["RMSE in m (model 1) and N·m (model 2); SMAPE = 100 % · mean(|ŷ−y| / ((|y|+|ŷ|)/2)). Skill = 1 − "
              "RMSE / RMSE of predicting the training mean (0: learned nothing). A paper figure counts as "
              f"*reproduced* (✓) when our RMSE is at most {REPRODUCED_WITHIN:.2f} × the paper's; the paper's features "
              "only, noise types 1-3.", ""]
    if doc.get("not_run"):
        lines += ["**Not in this table** (not run for this report): " + ", ".join(f"`{x}`" for x in doc["not_run"]) +
                  ".", ""]

    keys = list(dict.fromkeys((e["method"], e["features"], e["noise"]) for e in table))

    def side_by_side(model: int, title: str, outs: list[str]) -> None:
        lines.append(f"## {title}: both sources beside the paper")
        lines.append("")
        head = ["method", "features", "noise"]
        for s in sources:
            head += [f"`{s}` RMSE ({' / '.join(outs)})", f"`{s}` SMAPE %"]
            head += [f"`{s}` skill"] if model == 1 else []
        head += ["paper RMSE", "paper SMAPE %"] + [f"reproduced `{s}`" for s in sources]
        lines.append("| " + " | ".join(head) + " |")
        lines.append("|" + "---|" * len(head))
        for method, feats, noise in keys:
            es = {s: find(table, s, method, model, feats, noise) for s in sources}
            if not any(es.values()):
                continue
            cells = [method, FEATURE_LABEL[feats], noise]
            paper_o = None
            for s in sources:
                e = es[s]
                if e is None:
                    cells += ["not run", ""] + ([""] if model == 1 else [])
                    continue
                o = e["outputs"]
                paper_o = paper_o or o
                cap = " (epoch cap)" if e["run_settings"]["stopped"] == "max epochs" else ""
                cells += [both(o, outs, "rmse") + cap, both(o, outs, "smape_pct")]
                if model == 1:
                    cells.append(both(o, outs, "skill_vs_train_mean", 2))
            if feats == "paper" and paper_o and paper_o[outs[0]]["paper_rmse"] is not None:
                cells += [both(paper_o, outs, "paper_rmse"), both(paper_o, outs, "paper_smape_pct")]
                for s in sources:
                    e = es[s]
                    cells.append("" if e is None else " ".join(
                        f"{k} {'✓' if e['outputs'][k]['paper_rmse_reproduced'] else '✗'}" for k in outs))
            else:
                cells += ["", ""] + [""] * len(sources)
            lines.append("| " + " | ".join(cells) + " |")
        lines.append("")

    side_by_side(1, "Model 1: CoM (r_x, r_y)", ["r_x", "r_y"])
    side_by_side(2, "Model 2: wheel torques (tau_r, tau_l)", ["tau_r", "tau_l"])

    # ---- excitation
    ex_rows = [e for e in table if e["model"] == 1 and "excitation" in e]
    if ex_rows:
        d = ex_rows[0]["excitation"]
        lines += ["## Model 1 on the samples that can show the CoM", "",
                  "Eq. 6 carries r_x only in its turning terms (−m r_x ω² in the force balance, m r_x ω v and the "
                  "r_x² in the yaw inertia) and r_y only in its acceleration terms (−m r_y ω̇, −m r_y v̇ and r_y²): "
                  "a sample that neither turns nor accelerates has the same torques whatever the CoM, and no "
                  "model of one sample can read the CoM from it. "
                  f"Definition ({pathlib.Path('scripts/excitation.py')}): {d['definition']}, with r = "
                  f"{d['wheel_radius_m']:g} m and b = {d['half_track_m']:g} m. The threshold is about the type-1 "
                  "torque noise σ. RMSE on each part beside what predicting the training mean scores on the same "
                  "samples; test samples of the row's source.", ""]
        head = ["source", "method", "features", "noise", "share exciting r_x / r_y / neither",
                "r_x RMSE exciting (mean predictor)", "r_x RMSE rest (mean predictor)",
                "r_y RMSE exciting (mean predictor)", "r_y RMSE rest (mean predictor)", "skill on exciting (x / y)"]
        lines.append("| " + " | ".join(head) + " |")
        lines.append("|" + "---|" * len(head))
        for e in ex_rows:
            if e["noise"] not in ("1", "stress"):
                continue
            o, x = e["outputs"], e["excitation"]
            cells = [e["source"], e["method"], FEATURE_LABEL[e["features"]], e["noise"],
                     f"{100 * o['r_x']['excitation']['share_exciting']:.0f} % / "
                     f"{100 * o['r_y']['excitation']['share_exciting']:.0f} % / {100 * x['share_exciting_neither']:.0f} %"]
            sk = []
            for k in ("r_x", "r_y"):
                ex = o[k]["excitation"]
                for part in ("exciting", "not_exciting"):
                    cells.append(f"{fmt(ex[part]['rmse'])} ({fmt(ex[part]['rmse_predicting_train_mean'])})")
                sk.append(fmt(skill(ex["exciting"]["rmse"], ex["exciting"]["rmse_predicting_train_mean"]), 2)
                          if ex["exciting"]["rmse"] is not None else "–")
            cells.append(" / ".join(sk))
            lines.append("| " + " | ".join(cells) + " |")
        lines.append("")
        graded = [e for e in ex_rows if e["noise"] == "1" and "excitation_by_threshold" in e["outputs"]["r_x"]]
        if graded:
            thresholds = [g["torque_nm"] for g in graded[0]["outputs"]["r_x"]["excitation_by_threshold"]]
            lines += [f"Stricter thresholds (noise 1; the torque change a {100 * d['shift_m']:g} cm CoM change must "
                      "make): share of test samples, RMSE on them (predicting the training mean on the same samples).",
                      ""]
            head = ["source", "method", "features", "output"] + [f"≥ {t:g} N·m" for t in thresholds]
            lines.append("| " + " | ".join(head) + " |")
            lines.append("|" + "---|" * len(head))
            for e in graded:
                for k in ("r_x", "r_y"):
                    cells = [e["source"], e["method"], FEATURE_LABEL[e["features"]], k]
                    for g in e["outputs"][k]["excitation_by_threshold"]:
                        ex = g["exciting"]
                        cells.append(f"{100 * g['share_exciting']:.1f} %: {fmt(ex['rmse'])} "
                                     f"({fmt(ex['rmse_predicting_train_mean'])})" if ex["samples"] else "no samples")
                    lines.append("| " + " | ".join(cells) + " |")
            lines.append("")
        noise_lines = []
        for s in sources:
            a = setup["sources"].get(s, {}).get("noise 1", {}).get("acceleration_noise")
            if a:
                noise_lines.append(
                    f"`{s}`: v̇ error {fmt(a['v_dot_error_rms'])} m/s² RMS (v̇ itself: std {fmt(a['v_dot_true_std'])}), "
                    f"ω̇ error {fmt(a['omega_dot_error_rms'])} rad/s² (std {fmt(a['omega_dot_true_std'])}), "
                    f"inertial wheel torque error {fmt(a['inertial_torque_error_rms_nm'])} N·m RMS")
        if noise_lines:
            lines += ["How well one sample knows its inertial torques (noise 1, the accelerations derived from the "
                      "noisy velocities against the clean ones, and (r/2)·√((m·e_v̇)² + (I_z·e_ω̇/b)²) per wheel): "
                      + "; ".join(noise_lines) + ". That error enters eq. 6 beside the CoM terms it is to be told "
                      "from.", ""]

    # ---- per source details
    def details(source: str, model: int, outs: list[str]) -> None:
        rows = [e for e in table if e["source"] == source and e["model"] == model]
        if not rows:
            return
        lines.append(f"### `{source}`, model {model}")
        lines.append("")
        head = ["method", "features", "noise", "epochs (best)"]
        if model == 1:
            head += ["mean abs error cm (x / y)", "RMSE if predicting the mean (x / y)",
                     "error of the per-episode mean, cm (x / y)"]
        else:
            head += ["RMSE (r / l)", "RMSE vs clean (r / l)", "noise in the measured torque, RMSE"]
        lines.append("| " + " | ".join(head) + " |")
        lines.append("|" + "---|" * len(head))
        for e in rows:
            o = e["outputs"]
            cells = [e["method"], FEATURE_LABEL[e["features"]], e["noise"],
                     f"{e['epochs']} ({e['run_settings']['best_epoch']})"]
            if model == 1:
                cells.append(" / ".join(fmt(o[k]["abs_error_cm"]["mean"], 2) for k in outs))
                cells.append(both(o, outs, "rmse_predicting_train_mean"))
                cells.append(" / ".join(fmt(o[k]["episode_mean_estimate_abs_error_cm"]["mean"], 2) for k in outs))
            else:
                cells += [both(o, outs, "rmse"), both(o, outs, "rmse_vs_clean"), both(o, outs, "measurement_noise_rmse")]
            lines.append("| " + " | ".join(cells) + " |")
        lines.append("")

    lines += ["## Details per source", "",
              "Torques are scored against the measured (noisy) torques, as a dataset's user can, and against the "
              "clean ones (\"vs clean\"); the measured torques carry noise of the RMSE in the last column, a floor "
              "for the first score.", ""]
    for s in sources:
        details(s, 1, ["r_x", "r_y"])
        details(s, 2, ["tau_r", "tau_l"])
    lines += ["## Goals", ""]
    for k, g in doc["goals"].items():
        if "model2" in k:
            lines.append(f"- `{g['source']}`, model 2, MLP, extended features, noise type 1: torque RMSE "
                         f"{fmt(g['tau_r_rmse'])} / {fmt(g['tau_l_rmse'])} N·m (τ_r / τ_l; vs clean torques "
                         f"{fmt(g['tau_r_rmse_vs_clean'])} / {fmt(g['tau_l_rmse_vs_clean'])}) against the paper's 0.22 N·m: "
                         f"**{'reached' if g['reached'] else 'not reached'}**.")
        else:
            lines.append(f"- `{g['source']}`, model 1, MLP, {g['features']} features, noise type 1: CoM RMSE "
                         f"{fmt(g['r_x_rmse'])} / {fmt(g['r_y_rmse'])} m against the paper's 0.08 / 0.06 m: "
                         f"**{'below' if g['reached'] else 'not below'}** — but predicting the training mean "
                         f"already gives {fmt(g['r_x_rmse_predicting_train_mean'])} / "
                         f"{fmt(g['r_y_rmse_predicting_train_mean'])} m on our load distribution.")
    lines += ["", "## Reading", ""] + [f"- {n}" for n in doc["notes"]] + ["",
              "![RMSE against noise type, one row per source](table1.png)", ""]
    return "\n".join(lines)


def figure(doc: dict[str, Any], path: pathlib.Path) -> None:
    table = doc["rows"]
    sources = [s for s in SOURCES if any(e["source"] == s for e in table)]
    fig, axes = plt.subplots(len(sources), 4, figsize=(22, 5.2 * len(sources) + 1.5), squeeze=False)
    panels = [(1, "r_x", "model 1: r_x", "RMSE (m)"), (1, "r_y", "model 1: r_y", "RMSE (m)"),
              (2, "tau_r", "model 2: τ_r", "RMSE (N·m)"), (2, "tau_l", "model 2: τ_l", "RMSE (N·m)")]
    style = {("MLP", "paper"): ("tab:blue", "-", "o"), ("MLP", "extended"): ("tab:blue", "--", "s"),
             ("LSTM", "paper"): ("tab:green", "-", "o"), ("LSTM", "extended"): ("tab:green", "--", "s"),
             ("MLP", "extended_iz"): ("tab:purple", "-.", "^"), ("MLP", "clean_accel_iz"): ("tab:red", "", "*")}
    x_of = {n: i for i, n in enumerate(NOISES)}
    letters = iter("abcdefghijklmnop")
    for row, source in zip(axes, sources):
        for ax, (model, out, title, ylabel) in zip(row, panels):
            for (method, feats), (color, ls, marker) in style.items():
                pts = sorted((x_of[e["noise"]], e["outputs"][out]["rmse"]) for e in table
                             if e["source"] == source and e["model"] == model and e["method"] == method
                             and e["features"] == feats)
                if pts:
                    ax.plot([p[0] for p in pts], [p[1] for p in pts], color=color, ls=ls, marker=marker, lw=2,
                            label=f"ours {method}, {FEATURE_LABEL[feats]}")
            paper = {"table1_parameter_estimation": doc["paper_table1"]}
            for method, color in (("MLP", "tab:blue"), ("LSTM", "tab:green")):
                ys = [paper_value(paper, method.lower(), model, out, "rmse", n) for n in ("1", "2", "3")]
                ax.plot(range(3), ys, color=color, ls=":", marker="x", ms=9, lw=1.5, alpha=0.8, label=f"paper {method}")
            base = sorted((x_of[e["noise"]], e["outputs"][out]["rmse_predicting_train_mean"]) for e in table
                          if e["source"] == source and e["model"] == model and e["method"] == "MLP"
                          and e["features"] == "paper")
            if base:
                ax.plot([b[0] for b in base], [b[1] for b in base], color="gray", ls="-.", lw=1.2, marker="_", ms=16,
                        label="predicting the training mean")
            if model == 2:
                ax.set_yscale("log")
                ticks = [0.1, 0.2, 0.3, 0.5, 0.7, 1, 2, 3, 5]
                ax.set_yticks(ticks)
                ax.set_yticklabels([f"{t:g}" for t in ticks])
                ax.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
                ax.set_ylim(0.1, 6)
            else:
                ax.set_ylim(0, None)
            ax.set_xticks(range(len(NOISES)))
            ax.set_xticklabels([NOISE_LABEL[n] for n in NOISES])
            ax.set_xlim(-0.3, len(NOISES) - 0.7)
            ax.set_title(f"({next(letters)}) {SOURCE_LABEL.get(source, source)}: {title}", fontsize=11)
            ax.set_ylabel(ylabel)
            ax.grid(True, which="both", alpha=0.3)
    handles, labels = [], []
    for ax in axes.flat:  # collect every series once for one legend
        for h, l in zip(*ax.get_legend_handles_labels()):
            if l not in labels:
                handles.append(h)
                labels.append(l)
    fig.legend(handles, labels, loc="lower center", ncol=4, fontsize=10, frameon=False)
    fig.suptitle("Test RMSE against noise type (paper Fig. 7 style), one row per data source: blue MLP, green LSTM, "
                 "dotted = paper", fontsize=13)
    fig.tight_layout(rect=(0, 0.09, 1, 0.96))
    fig.savefig(path, dpi=100)
    plt.close(fig)


def reproduced_list(table: list[dict], source: str) -> tuple[list[str], list[str]]:
    """The paper's figures (paper features, noise 1-3) reproduced and not, on one source."""
    yes, no = [], []
    for e in table:
        if e["source"] != source or e["features"] != "paper":
            continue
        for k, o in e["outputs"].items():
            if o.get("paper_rmse") is None:
                continue
            label = f"{e['method']} model {e['model']} {k} noise {e['noise']} ({fmt(o['rmse'])} vs {fmt(o['paper_rmse'])}"
            label += f", skill {fmt(o['skill_vs_train_mean'], 2)})" if e["model"] == 1 else ")"
            (yes if o["paper_rmse_reproduced"] else no).append(label)
    return yes, no


def notes(doc: dict[str, Any]) -> list[str]:
    t = doc["rows"]
    out = []
    sources = [s for s in SOURCES if any(e["source"] == s for e in t)]
    for s in sources:
        yes, no = reproduced_list(t, s)
        out.append(f"`{s}` source: the paper's figures reproduced (ours within {REPRODUCED_WITHIN:.2f} × theirs): "
                   f"{len(yes)} of {len(yes) + len(no)}" + (f" — {'; '.join(yes)}" if yes else "") +
                   f". Not reproduced: {'; '.join(no) if no else 'none'}.")
    weak = [e for e in t if e["model"] == 1 and e["features"] == "paper" and any(
        o.get("paper_rmse_reproduced") and (o["skill_vs_train_mean"] or 0) < 0.2 for o in e["outputs"].values())]
    if weak:
        worst = max(max(o["skill_vs_train_mean"] for o in e["outputs"].values()) for e in weak)
        out.append(f"Model 1's reproduced figures are numbers, not learning: in every such row (both sources) the "
                   f"network beats predicting the training mean by at most {100 * worst:.0f} % of its RMSE (skill "
                   f"≤ {fmt(worst, 2)}). Our RMSE is at or below the paper's because our CoM spread is narrow (the "
                   "mean predictor alone scores about as well), so these ✓ do not show that the paper's accuracy "
                   "is reached; the paper gives no baseline to compare its own figures with.")
    for s in sources:
        m1p, m1e = find(t, s, "MLP", 1, "paper", "1"), find(t, s, "MLP", 1, "extended", "1")
        if not m1p:
            continue
        o = m1p["outputs"]
        x = m1p.get("excitation", {})
        ox, oy = o["r_x"].get("excitation"), o["r_y"].get("excitation")
        text = (f"Model 1 on `{s}` (MLP, paper features, noise 1): CoM RMSE {fmt(o['r_x']['rmse'])} / "
                f"{fmt(o['r_y']['rmse'])} m against {fmt(o['r_x']['rmse_predicting_train_mean'])} / "
                f"{fmt(o['r_y']['rmse_predicting_train_mean'])} m for predicting the training mean (skill "
                f"{fmt(o['r_x']['skill_vs_train_mean'], 2)} / {fmt(o['r_y']['skill_vs_train_mean'], 2)}). ")
        if m1e:
            oe = m1e["outputs"]
            text += (f"With the extended features {fmt(oe['r_x']['rmse'])} / {fmt(oe['r_y']['rmse'])} m. ")
        if ox and oy:
            text += (f"Only {100 * ox['share_exciting']:.0f} % of the test samples excite r_x and "
                     f"{100 * oy['share_exciting']:.0f} % excite r_y ({100 * x['share_exciting_neither']:.0f} % "
                     f"neither); on the exciting ones the RMSE is {fmt(ox['exciting']['rmse'])} m for r_x (mean predictor "
                     f"{fmt(ox['exciting']['rmse_predicting_train_mean'])}) and {fmt(oy['exciting']['rmse'])} m for r_y "
                     f"({fmt(oy['exciting']['rmse_predicting_train_mean'])}); on the rest "
                     f"{fmt(ox['not_exciting']['rmse'])} ({fmt(ox['not_exciting']['rmse_predicting_train_mean'])}) and "
                     f"{fmt(oy['not_exciting']['rmse'])} ({fmt(oy['not_exciting']['rmse_predicting_train_mean'])}). ")
        out.append(text + "Where the torques carry no CoM information the model can only return its prior, "
                   "so the per-sample RMSE is bounded below by the CoM spread on those samples whatever the source.")
    acc = [(s, doc["setup"]["sources"].get(s, {}).get("noise 1", {}).get("acceleration_noise")) for s in sources]
    acc = [(s, a) for s, a in acc if a]
    ex = next((e["excitation"] for e in t if e["model"] == 1 and "excitation" in e), None)
    if acc and ex:
        ex_skill = ""
        row = next((find(t, s, "MLP", 1, "paper", "1") for s in reversed(sources) if find(t, s, "MLP", 1, "paper", "1")), None)
        if row:
            sk = {k: skill(row["outputs"][k]["excitation"]["exciting"]["rmse"],
                           row["outputs"][k]["excitation"]["exciting"]["rmse_predicting_train_mean"]) for k in ("r_x", "r_y")}
            ex_skill = (f" (MLP, paper features, noise 1, `{row['source']}`: skill {fmt(sk['r_x'], 2)} / "
                        f"{fmt(sk['r_y'], 2)} on the exciting samples against "
                        f"{fmt(row['outputs']['r_x']['skill_vs_train_mean'], 2)} / "
                        f"{fmt(row['outputs']['r_y']['skill_vs_train_mean'], 2)} on all)")
        out.append(
            "Why model 1 learns so little even where the CoM shows: with the paper's features (v, ω, τ_r, τ_l) one "
            "sample gives eq. 6's two equations but leaves the mass and both accelerations unknown besides r_x and "
            "r_y, so the CoM terms cannot be told from m·v̇ and I·ω̇" + ex_skill + ". With v̇, ω̇ and m given (extended) the equations are solvable on the exciting samples "
            "in principle, but the accelerations derived from the noisy velocities miss by "
            + ", ".join(f"{fmt(a['inertial_torque_error_rms_nm'])} N·m (`{s}`)" for s, a in acc) +
            f" of inertial wheel torque RMS, on top of the torque noise, against the ≥ {ex['torque_nm']:g} N·m that a "
            f"{100 * ex['shift_m']:g} cm CoM change makes on the samples called exciting: per sample the CoM's "
            "share of the torque is at or below the noise. The graded table shows how far stricter thresholds help.")
    out.append("Why model 1's RMSE sits near or below the paper's although it barely beats the mean: our loads "
               "(1-5 containers or 0-100 kg of boxes on the 82 kg vehicle, CoM_g within ±0.25 m) spread the CoM less "
               "than the paper's range, so predicting the mean already scores close to the paper's 0.08 / 0.06 m. "
               "Our SMAPE is large because r_x and r_y are often near zero; the paper's 13-19 % SMAPE with an RMSE of "
               "6-8 cm implies CoM values far from zero, i.e. another reference point or load distribution, which "
               "the paper does not give. Averaging over an episode (the per-episode mean column) or the least-squares "
               "estimator of DESIGN.md §4.2 is the tool for the CoM.")
    for s in sources:
        m2p, m2e = find(t, s, "MLP", 2, "paper", "1"), find(t, s, "MLP", 2, "extended", "1")
        if m2p and m2e:
            o, oe = m2p["outputs"], m2e["outputs"]
            out.append(
                f"Model 2 on `{s}` needs the accelerations: with the paper's features (v, ω, r_x, r_y) the MLP's torque "
                f"RMSE is {fmt(o['tau_r']['rmse'])} / {fmt(o['tau_l']['rmse'])} N·m, with v̇, ω̇, m added "
                f"{fmt(oe['tau_r']['rmse'])} / {fmt(oe['tau_l']['rmse'])} N·m (noise 1; paper 0.22 / 0.25 with the "
                "paper's features). The paper's figure with velocities and CoM only cannot hold on data that "
                "accelerates: m·v̇·r/2 alone is about 7 N·m per wheel at 1 m/s² for a 140 kg SGV, and the same "
                "(v, ω) is driven at many accelerations; its 0.22 N·m would need the torque to be nearly a function "
                "of the velocities, which neither source is.")
    for s in sources:
        iz, m2e = find(t, s, "MLP", 2, "extended_iz", "1"), find(t, s, "MLP", 2, "extended", "1")
        if iz and m2e:
            out.append(
                f"`{s}`: what limits model 2 with the extended features: the accelerations are estimated from noisy "
                "velocities (the controller changes torque in steps every 20 ms, which any smoothing derivative "
                f"blurs); the yaw inertia is not an input (adding I_z gives {fmt(iz['outputs']['tau_r']['rmse'])} / "
                f"{fmt(iz['outputs']['tau_l']['rmse'])} N·m); and the measured torques carry noise of "
                f"{fmt(m2e['outputs']['tau_r'].get('measurement_noise_rmse'))} / "
                f"{fmt(m2e['outputs']['tau_l'].get('measurement_noise_rmse'))} N·m RMS, a floor for the measured-target score.")
    for s in sources:
        cl, iz = find(t, s, "MLP", 2, "clean_accel_iz", "1"), find(t, s, "MLP", 2, "extended_iz", "1")
        if cl and iz:
            o = cl["outputs"]
            out.append(
                f"`{s}`, diagnostic: with the clean accelerations (the same derivative filter on the noise-free velocities) "
                f"in place of the derived ones (and I_z) the MLP "
                f"reaches {fmt(o['tau_r']['rmse'])} / {fmt(o['tau_l']['rmse'])} N·m against the measured torques "
                f"({fmt(o['tau_r'].get('rmse_vs_clean'))} / {fmt(o['tau_l'].get('rmse_vs_clean'))} against the clean "
                f"ones), against {fmt(iz['outputs']['tau_r']['rmse'])} / {fmt(iz['outputs']['tau_l']['rmse'])} with "
                "the derived accelerations: " + (
                    "the paper's 0.22 / 0.25 N·m is then within reach, so what keeps our model 2 above it is the "
                    "acceleration estimate from noisy velocities." if max(o['tau_r']['rmse'], o['tau_l']['rmse']) <= 0.25
                    else "even then the paper's 0.22 / 0.25 N·m is not reached on this source, so the noise is "
                         "not what keeps model 2 above it. Not measured here, the likely rest: the derivative filter "
                         "itself, whose 6 velocities span 5 of the controller's 20 ms torque holds, so v̇ at sample k "
                         "mixes the neighbouring torques even without noise.") +
                " The clean accelerations are not measurable on a robot; this row is not a Table 1 entry.")
    pairs = [(find(t, "model", "MLP", 2, "extended", "1"), find(t, "sim", "MLP", 2, "extended", "1"))]
    if all(pairs[0]):
        a, b = pairs[0]
        out.append(
            f"Source against source (MLP, model 2, extended, noise 1): `model` {fmt(a['outputs']['tau_r']['rmse'])} / "
            f"{fmt(a['outputs']['tau_l']['rmse'])} N·m, `sim` {fmt(b['outputs']['tau_r']['rmse'])} / "
            f"{fmt(b['outputs']['tau_l']['rmse'])} N·m: "
            f"{100 * (b['outputs']['tau_r']['rmse'] / a['outputs']['tau_r']['rmse'] - 1):+.0f} % from `model` to `sim`. The "
            "simulator's wheel-ground contact, casters and solver, which eq. 6 does not describe, are not what keeps "
            "model 2 from the paper's figure: the paper's own kind of data (eq. 6 with the controller) gives about "
            "the same error.")
    for s in sources:
        l2p, m2p = find(t, s, "LSTM", 2, "paper", "1"), find(t, s, "MLP", 2, "paper", "1")
        if l2p and m2p:
            out.append(
                f"LSTM vs MLP on `{s}`: the LSTM sees {doc['setup'].get('lstm_runs', {}).get('window_samples', '?')} "
                "samples of history and can form its own acceleration estimate, so with the paper's features it "
                f"scores {fmt(l2p['outputs']['tau_r']['rmse'])} / {fmt(l2p['outputs']['tau_l']['rmse'])} N·m against "
                f"the MLP's {fmt(m2p['outputs']['tau_r']['rmse'])} / {fmt(m2p['outputs']['tau_l']['rmse'])}. The "
                "planner uses the MLP (one sample, no history, as in the paper).")
    ran = sorted({e["noise"] for e in t}, key=NOISES.index)
    if len(ran) > 1:
        out.append("Noise types 1-3 differ by only 10 % and 20 % in σ, so the error grows little from type 1 to 3 "
                   "(as in the paper); the stress level (σ × 4) shows how the MLP degrades.")
    else:
        out.append(f"Only noise type {ran[0]} was run for this report, so it says nothing about the paper's growth "
                   "of the error from type 1 to 3 (σ × 1.1, × 1.2) or about the stress level.")
    return out


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--runs", type=pathlib.Path, default=ROOT / ".build/table1/runs",
                   help="folder with the metrics JSON files of train.py, one subfolder per source")
    p.add_argument("--paper", type=pathlib.Path, default=ROOT / "reference/paper_tables.json")
    p.add_argument("--out", type=pathlib.Path, default=ROOT / "report")
    p.add_argument("--run-note", default="", help="a sentence on how this run was made (e.g. a shortened run)")
    args = p.parse_args()
    rows = load_runs(args.runs)
    if not rows:
        sys.exit(f"no metrics files <source>/<method>_model<k>_<features>_noise<T>.json in {args.runs}")
    paper = json.loads(args.paper.read_text())
    doc = build(rows, paper)
    doc["setup"] = setup_info(rows)
    doc["run_note"] = args.run_note
    present = {f"{r['source']}/{r['method']}_model{r['model']}_{r['features']}_noise{r['noise']}" for r in rows}
    sources = [s for s in SOURCES if any(r["source"] == s for r in rows)]
    doc["not_run"] = [f"{s}/{x}" for s in SOURCES for x in expected_stems() if f"{s}/{x}" not in present]
    doc["paper_table1"] = paper["table1_parameter_estimation"]
    doc["goals"] = goals(doc["rows"])
    doc["notes"] = notes(doc)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "table1.json").write_text(json.dumps(doc, indent=1, ensure_ascii=False) + "\n")
    (args.out / "table1.md").write_text(markdown(doc))
    figure(doc, args.out / "table1.png")
    print(f"table1_report.py: {len(rows)} runs ({', '.join(sources)}) -> {args.out}/table1.json, table1.md, "
          "table1.png", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
