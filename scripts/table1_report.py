#!/usr/bin/python3
"""Our Table 1 beside the paper's: report/table1.json, report/table1.md and report/table1.png.

Reads the metrics JSON files that scripts/train.py wrote (one per method x model x feature set x
noise type, named <method>_model<k>_<features>_noise<T>.json, as scripts/run_table1.py names them)
and the paper's numbers from reference/paper_tables.json. The PNG is in the style of the paper's
Fig. 7: test RMSE against the noise type, MLP in blue, LSTM in green, the paper's values dotted.
"""
from __future__ import annotations

import argparse
import json
import pathlib
import re
import sys
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
NOISES = ["1", "2", "3", "stress"]
NOISE_LABEL = {"1": "type 1", "2": "type 2\n(+10 %)", "3": "type 3\n(+20 %)", "stress": "stress\n(x4)"}
FEATURE_LABEL = {"paper": "paper", "extended": "extended (+v̇, ω̇, m)", "extended_iz": "extended + I_z"}
PAPER_KEYS = {"r_x": "rx", "r_y": "ry", "tau_r": "tau_r", "tau_l": "tau_l"}
STEM = re.compile(r"^(mlp|lstm)_model([12])_(paper|extended_iz|extended)_noise(1|2|3|stress)$")


def load_runs(runs: pathlib.Path) -> list[dict[str, Any]]:
    rows = []
    for path in sorted(runs.glob("*.json")):
        m = STEM.match(path.stem)
        if not m:
            continue
        metrics = json.loads(path.read_text())
        rows.append({"method": m[1], "model": int(m[2]), "features": m[3], "noise": m[4], "metrics": metrics})
    return rows


def expected_stems() -> list[str]:
    """Every run scripts/run_table1.py makes by default (the LSTM skips the stress level)."""
    stems = []
    for method in ("mlp", "lstm"):
        for model in ("1", "2"):
            for features in ("paper", "extended"):
                for noise in NOISES:
                    if not (method == "lstm" and noise == "stress"):
                        stems.append(f"{method}_model{model}_{features}_noise{noise}")
    return stems + [f"mlp_model2_extended_iz_noise{n}" for n in NOISES]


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
        entry: dict[str, Any] = {"method": r["method"].upper(), "model": r["model"], "features": r["features"],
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
            entry["outputs"][o] = out
        table.append(entry)
    order = {"MLP": 0, "LSTM": 1}
    table.sort(key=lambda e: (e["model"], order[e["method"]], list(FEATURE_LABEL).index(e["features"]),
                              NOISES.index(e["noise"])))
    return {"rows": table}


def find(table: list[dict], method: str, model: int, features: str, noise: str) -> dict | None:
    for e in table:
        if (e["method"], e["model"], e["features"], e["noise"]) == (method, model, features, noise):
            return e
    return None


def goals(table: list[dict]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    e = find(table, "MLP", 2, "extended", "1")
    if e:
        o = e["outputs"]
        out["model2_torque_rmse_under_0.22_noise1_extended"] = {
            "target_nm": 0.22, "tau_r_rmse": o["tau_r"]["rmse"], "tau_l_rmse": o["tau_l"]["rmse"],
            "tau_r_rmse_vs_clean": o["tau_r"].get("rmse_vs_clean"), "tau_l_rmse_vs_clean": o["tau_l"].get("rmse_vs_clean"),
            "reached": max(o["tau_r"]["rmse"], o["tau_l"]["rmse"]) < 0.22}
    for features in ("paper", "extended"):
        e = find(table, "MLP", 1, features, "1")
        if e:
            o = e["outputs"]
            out[f"model1_com_rmse_under_0.08_0.06_noise1_{features}"] = {
                "target_m": [0.08, 0.06], "r_x_rmse": o["r_x"]["rmse"], "r_y_rmse": o["r_y"]["rmse"],
                "r_x_rmse_predicting_train_mean": o["r_x"]["rmse_predicting_train_mean"],
                "r_y_rmse_predicting_train_mean": o["r_y"]["rmse_predicting_train_mean"],
                "reached": o["r_x"]["rmse"] < 0.08 and o["r_y"]["rmse"] < 0.06,
                "caveat": "our CoM spread is narrower than the paper's +-0.25 m range: even predicting the "
                          "training mean gives an RMSE below the paper's numbers; compare with that baseline"}
    return out


def setup_info(rows: list[dict]) -> dict[str, Any]:
    info: dict[str, Any] = {}
    for r in rows:
        if r["method"] == "mlp" and r["model"] == 2 and r["features"] == "extended":
            m = r["metrics"]
            side_path = pathlib.Path(m["data"])
            side = json.loads(side_path.read_text()) if side_path.exists() else {}
            info[f"noise {r['noise']}"] = {
                "dataset": side_path.name, "data_hash": m["data_hash"], "samples": side.get("samples"),
                "episodes": side.get("episodes"), "definition": m["training"].get("noise_definition"),
                "sigma": side.get("noise", {}).get("sigma"), "signal_std": side.get("noise", {}).get("signal_std")}
            if side and "source" not in info:
                info["source"] = side["source"]["description"]
                info["derivative_filter"] = side["derivative_filter"]["description"]
                info["loads"] = side["loads"]
                info["profiles"] = side["profiles"]["description"]
                info["generation"] = side["generation"]
    any_row = rows[0]["metrics"] if rows else {}
    info["split"] = any_row.get("training", {}).get("split")
    info["test_subset"] = any_row.get("test_subset")
    lstm = [r for r in rows if r["method"] == "lstm"]
    if lstm:
        info["lstm_window_samples"] = lstm[0]["metrics"]["training"].get("window_samples")
        info["lstm_epoch_samples"] = lstm[0]["metrics"]["training"].get("epoch_samples")
    info["train_minutes_total"] = round(sum(r["metrics"]["train_seconds"] for r in rows) / 60, 1)
    return info


def markdown(doc: dict[str, Any]) -> str:
    table, setup = doc["rows"], doc["setup"]
    n1 = setup.get("noise 1", {})
    lines = ["# Table 1: parameter estimation, ours beside the paper's", "",
             "Generated by `scripts/table1_report.py` from the runs of `scripts/run_table1.py`; numbers in "
             "`report/table1.json`, figure `report/table1.png`. Paper values: `reference/paper_tables.json` "
             "(paper Table 1; the paper gives one feature set per model and no stress level).", "",
             "**Data.** `sim` source (ODE simulator), "
             f"{n1.get('samples', '?')} samples at 50 Hz in {n1.get('episodes', '?')} episodes of 10-30 s; the same "
             "clean episodes under each noise type. Split by episode 70/15/15 (seeded); metrics on the "
             f"{setup.get('test_subset', 'test episodes')}. Noise: {n1.get('definition', '')}. "
             "Type 2 and 3 multiply σ by 1.1 and 1.2, stress by 4. Accelerations: "
             f"{setup.get('derivative_filter', '')}", "",
             "RMSE in m (model 1) and N·m (model 2); SMAPE = 100 % · mean(|ŷ−y| / ((|y|+|ŷ|)/2)). "
             "Torques are scored against the measured (noisy) torques, as a dataset's user can, and against "
             "the clean ones (\"vs clean\"); the measured torques themselves carry noise of the RMSE given in "
             "the last column, a floor for the first score.", ""]
    if doc.get("not_run"):
        lines += ["**Not in this table** (not run for this report): " + ", ".join(f"`{x}`" for x in doc["not_run"]) +
                  ".", ""]

    def section(model: int, title: str, outs: list[str]) -> None:
        lines.append(f"## {title}")
        lines.append("")
        head = ["method", "features", "noise"]
        head += [f"{o} RMSE" for o in outs] + [f"{o} SMAPE %" for o in outs]
        if model == 1:
            head += ["mean abs error cm (x / y)", "RMSE if predicting the mean (x / y)",
                     "error of the per-episode mean, cm (x / y)"]
        else:
            head += ["RMSE vs clean (r / l)", "noise in the measured torque, RMSE"]
        head += ["paper RMSE", "paper SMAPE %"]
        lines.append("| " + " | ".join(head) + " |")
        lines.append("|" + "---|" * len(head))
        for e in table:
            if e["model"] != model:
                continue
            o = e["outputs"]
            cells = [e["method"], FEATURE_LABEL[e["features"]], e["noise"]]
            cells += [fmt(o[k]["rmse"]) for k in outs] + [fmt(o[k]["smape_pct"]) for k in outs]
            if model == 1:
                cells.append(" / ".join(fmt(o[k]["abs_error_cm"]["mean"], 2) for k in outs))
                cells.append(" / ".join(fmt(o[k]["rmse_predicting_train_mean"]) for k in outs))
                cells.append(" / ".join(fmt(o[k]["episode_mean_estimate_abs_error_cm"]["mean"], 2) for k in outs))
            else:
                cells.append(" / ".join(fmt(o[k].get("rmse_vs_clean")) for k in outs))
                cells.append(" / ".join(fmt(o[k].get("measurement_noise_rmse")) for k in outs))
            if e["features"] == "paper" and o[outs[0]]["paper_rmse"] is not None:
                cells.append(" / ".join(fmt(o[k]["paper_rmse"]) for k in outs))
                cells.append(" / ".join(fmt(o[k]["paper_smape_pct"]) for k in outs))
            else:
                cells += ["", ""]
            lines.append("| " + " | ".join(cells) + " |")
        lines.append("")

    section(1, "Model 1: CoM (r_x, r_y)", ["r_x", "r_y"])
    section(2, "Model 2: wheel torques (tau_r, tau_l)", ["tau_r", "tau_l"])
    lines += ["## Goals", ""]
    for k, g in doc["goals"].items():
        if k.startswith("model2"):
            lines.append(f"- Model 2, MLP, extended features, noise type 1: torque RMSE {fmt(g['tau_r_rmse'])} / "
                         f"{fmt(g['tau_l_rmse'])} N·m (τ_r / τ_l; vs clean torques {fmt(g['tau_r_rmse_vs_clean'])} / "
                         f"{fmt(g['tau_l_rmse_vs_clean'])}) against the paper's 0.22 N·m: "
                         f"**{'reached' if g['reached'] else 'not reached'}**.")
        else:
            feats = k.rsplit("_", 1)[1]
            lines.append(f"- Model 1, MLP, {feats} features, noise type 1: CoM RMSE {fmt(g['r_x_rmse'])} / "
                         f"{fmt(g['r_y_rmse'])} m against the paper's 0.08 / 0.06 m: "
                         f"**{'below' if g['reached'] else 'not below'}** — but predicting the training mean "
                         f"already gives {fmt(g['r_x_rmse_predicting_train_mean'])} / "
                         f"{fmt(g['r_y_rmse_predicting_train_mean'])} m on our load distribution.")
    lines += ["", "## Reading", ""] + [f"- {n}" for n in doc["notes"]] + ["",
              "![RMSE against noise type](table1.png)", ""]
    return "\n".join(lines)


def figure(doc: dict[str, Any], path: pathlib.Path) -> None:
    table = doc["rows"]
    fig, axes = plt.subplots(2, 2, figsize=(12, 10))
    panels = [(1, "r_x", "(a) model 1: r_x", "RMSE (m)"), (1, "r_y", "(b) model 1: r_y", "RMSE (m)"),
              (2, "tau_r", "(c) model 2: τ_r", "RMSE (N·m)"), (2, "tau_l", "(d) model 2: τ_l", "RMSE (N·m)")]
    style = {("MLP", "paper"): ("tab:blue", "-", "o"), ("MLP", "extended"): ("tab:blue", "--", "s"),
             ("LSTM", "paper"): ("tab:green", "-", "o"), ("LSTM", "extended"): ("tab:green", "--", "s"),
             ("MLP", "extended_iz"): ("tab:purple", "-.", "^")}
    x_of = {n: i for i, n in enumerate(NOISES)}
    for ax, (model, out, title, ylabel) in zip(axes.flat, panels):
        for (method, feats), (color, ls, marker) in style.items():
            pts = [(x_of[e["noise"]], e["outputs"][out]["rmse"]) for e in table
                   if e["model"] == model and e["method"] == method and e["features"] == feats]
            if not pts:
                continue
            pts.sort()
            ax.plot([p[0] for p in pts], [p[1] for p in pts], color=color, ls=ls, marker=marker, lw=2,
                    label=f"ours {method}, {FEATURE_LABEL[feats]}")
        for method, color in (("MLP", "tab:blue"), ("LSTM", "tab:green")):
            e = find(table, method, model, "paper", "1")
            if e is None:
                continue
            ys = [find(table, method, model, "paper", n)["outputs"][out]["paper_rmse"] for n in ("1", "2", "3")
                  if find(table, method, model, "paper", n)]
            ax.plot(range(len(ys)), ys, color=color, ls=":", marker="x", ms=9, lw=1.5, alpha=0.8,
                    label=f"paper {method}")
        # Context: what predicting the training mean scores (MLP, paper features' runs).
        base = sorted((x_of[e["noise"]], e["outputs"][out]["rmse_predicting_train_mean"]) for e in table
                      if e["model"] == model and e["method"] == "MLP" and e["features"] == "paper")
        if base:
            ax.plot([b[0] for b in base], [b[1] for b in base], color="gray", ls="-.", lw=1.2,
                    label="predicting the training mean")
        if model == 2:
            ax.set_yscale("log")
            ticks = [0.1, 0.2, 0.3, 0.5, 0.7, 1, 2, 3, 5]
            ax.set_yticks(ticks)
            ax.set_yticklabels([f"{t:g}" for t in ticks])
            ax.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
            ax.set_ylim(0.15, 6)
        else:
            ax.set_ylim(0, None)
        ax.set_xticks(range(len(NOISES)))
        ax.set_xticklabels([NOISE_LABEL[n] for n in NOISES])
        ax.set_xlim(-0.3, len(NOISES) - 0.7)
        ax.set_title(title, fontsize=12)
        ax.set_ylabel(ylabel)
        ax.grid(True, which="both", alpha=0.3)
    handles, labels = axes[1, 0].get_legend_handles_labels()
    for ax in axes.flat:  # collect every series once for one legend
        for h, l in zip(*ax.get_legend_handles_labels()):
            if l not in labels:
                handles.append(h)
                labels.append(l)
    fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=10, frameon=False)
    fig.suptitle("Test RMSE against noise type (paper Fig. 7 style): blue MLP, green LSTM, dotted = paper",
                 fontsize=13)
    fig.tight_layout(rect=(0, 0.11, 1, 0.96))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def notes(doc: dict[str, Any]) -> list[str]:
    t = doc["rows"]
    out = []
    m1p, m1e = find(t, "MLP", 1, "paper", "1"), find(t, "MLP", 1, "extended", "1")
    if m1p and m1e:
        o, oe = m1p["outputs"], m1e["outputs"]
        out.append(
            "Model 1 per sample is close to guessing: on noise type 1 the MLP's CoM RMSE is "
            f"{fmt(o['r_x']['rmse'])} / {fmt(o['r_y']['rmse'])} m with the paper's features and "
            f"{fmt(oe['r_x']['rmse'])} / {fmt(oe['r_y']['rmse'])} m with the extended ones, against "
            f"{fmt(o['r_x']['rmse_predicting_train_mean'])} / {fmt(o['r_y']['rmse_predicting_train_mean'])} m for "
            "predicting the training mean. One sample of (v, ω, τ) does not determine the CoM: r_y shows only "
            "while accelerating, r_x only while turning at speed (eq. 6), and most samples do neither. Our "
            "RMSE comes near or below the paper's although the model barely beats the mean, because our loads (1-5 containers or 0-100 kg on an 82 kg "
            "vehicle, CoM_g within ±0.25 m) spread the CoM less than the paper's range; SMAPE is large "
            "because r_x and r_y are often near zero. Averaging over an episode helps (per-episode mean "
            f"error {fmt(oe['r_x']['episode_mean_estimate_abs_error_cm']['mean'], 2)} / "
            f"{fmt(oe['r_y']['episode_mean_estimate_abs_error_cm']['mean'], 2)} cm, extended); the "
            "least-squares estimator of DESIGN.md §4.2 is the better tool.")
    m2p, m2e = find(t, "MLP", 2, "paper", "1"), find(t, "MLP", 2, "extended", "1")
    if m2p and m2e:
        o, oe = m2p["outputs"], m2e["outputs"]
        out.append(
            "Model 2 needs the accelerations: without them (paper features) the MLP's torque RMSE is "
            f"{fmt(o['tau_r']['rmse'])} / {fmt(o['tau_l']['rmse'])} N·m, with them "
            f"{fmt(oe['tau_r']['rmse'])} / {fmt(oe['tau_l']['rmse'])} N·m (noise type 1). The paper's 0.22 N·m "
            "with velocities and CoM only is not reachable on data that accelerates: m·v̇·r/2 alone is "
            "about 7 N·m per wheel at 1 m/s².")
    iz = find(t, "MLP", 2, "extended_iz", "1")
    if iz and m2e:
        out.append(
            "What limits model 2 with the extended features: (1) the accelerations are estimated from noisy "
            "velocities; the controller changes torque in steps every 20 ms, so any smoothing derivative "
            "blurs those steps; (2) the yaw inertia is not an input: adding I_z gives "
            f"{fmt(iz['outputs']['tau_r']['rmse'])} / {fmt(iz['outputs']['tau_l']['rmse'])} N·m; (3) the "
            "measured torques carry 5 % of their std as noise ("
            f"{fmt(m2e['outputs']['tau_r'].get('measurement_noise_rmse'))} / {fmt(m2e['outputs']['tau_l'].get('measurement_noise_rmse'))} N·m "
            "RMS in this split), a floor for the measured-target score.")
    l2e = find(t, "LSTM", 2, "extended", "1")
    l2p = find(t, "LSTM", 2, "paper", "1")
    if l2e and m2e and l2p:
        out.append(
            "LSTM vs MLP: the LSTM sees a window of past samples and can form its own acceleration estimate, "
            f"so with the paper's features it scores {fmt(l2p['outputs']['tau_r']['rmse'])} / "
            f"{fmt(l2p['outputs']['tau_l']['rmse'])} N·m (MLP {fmt(o['tau_r']['rmse'])} / "
            f"{fmt(o['tau_l']['rmse'])}); with the extended features it gives "
            f"{fmt(l2e['outputs']['tau_r']['rmse'])} / {fmt(l2e['outputs']['tau_l']['rmse'])} N·m. The planner "
            "uses the MLP (one sample, no history, as in the paper).")
    out.append("Noise types 1-3 differ by only 10 % and 20 % in σ, so the error grows little from type 1 to 3 "
               "(as in the paper); the stress level (σ × 4) shows how the MLP degrades.")
    return out


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--runs", type=pathlib.Path, default=ROOT / ".build/table1/runs",
                   help="folder with the metrics JSON files of train.py")
    p.add_argument("--paper", type=pathlib.Path, default=ROOT / "reference/paper_tables.json")
    p.add_argument("--out", type=pathlib.Path, default=ROOT / "report")
    args = p.parse_args()
    rows = load_runs(args.runs)
    if not rows:
        sys.exit(f"no metrics files <method>_model<k>_<features>_noise<T>.json in {args.runs}")
    paper = json.loads(args.paper.read_text())
    doc = build(rows, paper)
    doc["setup"] = setup_info(rows)
    present = {f"{r['method']}_model{r['model']}_{r['features']}_noise{r['noise']}" for r in rows}
    doc["not_run"] = [x for x in expected_stems() if x not in present]
    doc["goals"] = goals(doc["rows"])
    doc["notes"] = notes(doc)
    doc["paper_table1"] = paper["table1_parameter_estimation"]
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "table1.json").write_text(json.dumps(doc, indent=1, ensure_ascii=False) + "\n")
    (args.out / "table1.md").write_text(markdown(doc))
    figure(doc, args.out / "table1.png")
    print(f"table1_report.py: {len(rows)} runs -> {args.out}/table1.json, table1.md, table1.png", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
