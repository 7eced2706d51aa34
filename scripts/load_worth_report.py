#!/usr/bin/python3
"""What knowing the load is worth (issue 12, item 3): turn load_worth's JSON into load_worth.md and
load_worth.png beside it.

    load_worth_report.py --json report/load_worth.json

Per family of cases (pass, turn, mass, high) it pairs the variants' runs by noise seed and gives:
  * pass: the obstacle passed left or right, each side forced (the other closed): the floor with the
    true load on each side, and what E-oracle measured forced on each side, so what the choice is
    worth; on the free route which side E-nominal, E and E-oracle took and whether that is the
    floor's cheaper side ("right");
  * turn: the corridor turned left and (mirrored) right with the load on either side: towards the
    load against away from it, floor and simulator;
  * mass: a centred mass from 0 to the motors' limit: E-nominal, E and E-oracle against the floor,
    and E-oracle's saving on E-nominal (what knowing the mass is worth to this planner);
  * high: the same containers stacked 1.08 m high or laid flat.
Saving in % of the first operand's energy; "±" is the standard deviation of the per-seed paired
differences (n = repeat) where n > 1.
"""
from __future__ import annotations

import argparse
import json
import math
import pathlib
import statistics
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

VARIANTS = ["E-nominal", "E", "E-oracle"]  # replaced by the JSON's own list in main()
from variant_colours import COLOURS  # noqa: E402  (scripts/ is on the path)


def nominal_price(case: dict) -> float:
    """The unloaded model's floor (path, side, profile) driven with the true load, % above the true floor."""
    n = case.get("nominal_floor_with_true_load", {})
    if not n.get("ok"):
        return math.nan
    return 100.0 * (n["energy_j"] - case["floor"]["energy_j"]) / case["floor"]["energy_j"]


def runs_of(case: dict, variant: str) -> list[dict]:
    return [r for r in case["runs"] if r["variant"] == variant]


def mean_energy(case: dict, variant: str) -> float:
    rs = [r["energy_j"] for r in runs_of(case, variant) if r["success"] and r["collisions"] == 0]
    return statistics.fmean(rs) if rs else math.nan


def clean(r: dict) -> bool:
    return bool(r["success"]) and r["collisions"] == 0


def paired(a: dict, va: str, b: dict, vb: str) -> tuple[float, float, int]:
    """Mean and SD over seeds of (E_a - E_b) / E_a in %, clean runs of both only."""
    eb = {r["seed"]: r["energy_j"] for r in runs_of(b, vb) if clean(r)}
    d = [100.0 * (r["energy_j"] - eb[r["seed"]]) / r["energy_j"] for r in runs_of(a, va) if clean(r) and r["seed"] in eb]
    if not d:
        return math.nan, math.nan, 0
    return statistics.fmean(d), (statistics.stdev(d) if len(d) > 1 else math.nan), len(d)


def pct(m: float, s: float = math.nan) -> str:
    if math.isnan(m):
        return "–"
    return f"{m:+.2f}" + ("" if math.isnan(s) else f" ± {s:.2f}")


def j(x: float) -> str:
    return "–" if math.isnan(x) else f"{x:.0f}"


def sides(case: dict, variant: str) -> str:
    got = [r["side"] for r in runs_of(case, variant)]
    return ", ".join(f"{s} {got.count(s)}" for s in ("left", "right", "none") if got.count(s)) or "–"


def failures(data: dict) -> list[str]:
    out = []
    for c in data["cases"]:
        for r in c["runs"]:
            if not clean(r):
                out.append(f"{c['id']} {r['variant']} seed {r['seed']}: {'collision(s) ' if r['collisions'] else ''}"
                           f"{r['reason'] or 'not reached'} ({r['energy_j']:.0f} J)")
    return out


def by_id(data: dict) -> dict[str, dict]:
    return {c["id"]: c for c in data["cases"]}


def pass_section(data: dict, md: list[str], summary: dict) -> None:
    cases = by_id(data)
    loads = sorted({c["id"].split("_")[1] for c in data["cases"] if c["family"] == "pass"})
    if not loads:
        return
    md += ["## Passing the obstacle left or right (obstacle world)", "",
           "Each load on the left and on the right of the deck; the route free (the planner chooses), or one side closed "
           "by an added box from the obstacle to the wall (the forced halves of the choice). Floor: the energy floor with "
           "the true load on that side. Sim: E-oracle's mean over the seeds, forced on that side. Choice worth: the "
           "dearer side's extra energy over the cheaper one, floor and simulator (paired by seed). Right: the free "
           "route's runs that passed on the floor's cheaper side.", "",
           "| load | on the deck | floor left J | floor right J | floor: right − left % | E-oracle left J | E-oracle right J | "
           "sim: right − left % | free: floor side | unloaded floor's side | " + " | ".join(f"{v} side (J)" for v in VARIANTS) +
           " | E right |",
           "|---|---|---|---|---|---|---|---|---|---|" + "---|" * len(VARIANTS) + "---|"]
    right_total = right_ok = 0
    worth = []
    for load in loads:
        for side in ("left", "right"):
            free, fl, fr = (cases.get(f"pass_{load}_{side}_{r}") for r in ("free", "left", "right"))
            if not (free and fl and fr):
                continue
            el, er = fl["floor"]["energy_j"], fr["floor"]["energy_j"]
            floor_d = 100.0 * (er - el) / el
            # Sim: (right - left)/left paired by seed: paired() gives (a - b)/a, so a = right-forced.
            sm, ss, _ = paired(fr, "E-oracle", fl, "E-oracle")
            cheaper = "left" if el < er else "right"
            row_sides = []
            for v in VARIANTS:
                row_sides.append(f"{sides(free, v)} ({j(mean_energy(free, v))})")
            e_runs = runs_of(free, "E")
            right_total += len(e_runs)
            right_ok += sum(r["side"] == cheaper for r in e_runs)
            for v in VARIANTS:
                rs = runs_of(free, v)
                summary.setdefault("pass_right", {}).setdefault(v, [0, 0])
                summary["pass_right"][v][0] += sum(r["side"] == cheaper for r in rs)
                summary["pass_right"][v][1] += len(rs)
            worth.append((f"{load} {side}", floor_d, sm))
            md.append(f"| {free['load']} | {side} | {j(el)} | {j(er)} | {floor_d:+.2f} | {j(mean_energy(fl, 'E-oracle'))} | "
                      f"{j(mean_energy(fr, 'E-oracle'))} | {pct(sm, ss)} | {cheaper} | "
                      f"{free.get('nominal_floor_with_true_load', {}).get('side', '–')} | " + " | ".join(row_sides) +
                      f" | {sum(r['side'] == cheaper for r in e_runs)}/{len(e_runs)} |")
    md.append("")
    summary["pass"] = {"worth": worth, "right": (right_ok, right_total)}
    if worth:
        mx = max(abs(w[1]) for w in worth)
        md.append(f"On the floor the side is worth at most {mx:.2f} % with these loads; E passed on the floor's "
                  f"cheaper side in {right_ok} of {right_total} runs.")
        md.append("")


def turn_section(data: dict, md: list[str], summary: dict) -> None:
    cases = by_id(data)
    loads = sorted({c["id"].split("_")[1] for c in data["cases"] if c["family"] == "turn"})
    if not loads:
        return
    md += ["## Turning towards or away from the load (corridor and its mirror image)", "",
           "The corridor world's 90° left turn and the mirrored world's right turn, each with the load on the left and on "
           "the right. Towards: the turn to the side the load is on. Away − towards in % of towards, floor (true load) "
           "and each variant in the simulator (the mean over seeds of each; the two worlds are different runs, so these "
           "are not paired by seed).", "",
           "| load | on the deck | floor towards J | floor away J | floor: away − towards % | unloaded floor +% (towards, away) | " +
           " | ".join(f"{v} towards J | {v} away J | {v} % " for v in VARIANTS) + "|",
           "|---|---|---|---|---|---|" + "---|---|---|" * len(VARIANTS)]
    worth = []
    for load in loads:
        for side in ("left", "right"):
            tw = cases.get(f"turn_{load}_{side}_{side}")
            aw = cases.get(f"turn_{load}_{side}_{'right' if side == 'left' else 'left'}")
            if not (tw and aw):
                continue
            ft, fa = tw["floor"]["energy_j"], aw["floor"]["energy_j"]
            cells = []
            sim_d = {}
            for v in VARIANTS:
                et, ea = mean_energy(tw, v), mean_energy(aw, v)
                sim_d[v] = 100.0 * (ea - et) / et if et == et and ea == ea else math.nan
                cells.append(f"{j(et)} | {j(ea)} | {pct(sim_d[v])}")
            worth.append((f"{load} {side}", 100.0 * (fa - ft) / ft, sim_d.get("E-oracle", math.nan)))
            md.append(f"| {tw['load']} | {side} | {j(ft)} | {j(fa)} | {100.0 * (fa - ft) / ft:+.2f} | "
                      f"{pct(nominal_price(tw))}, {pct(nominal_price(aw))} | " + " | ".join(cells) + " |")
    md.append("")
    summary["turn"] = {"worth": worth}


def mass_section(data: dict, md: list[str], summary: dict) -> None:
    rows = [c for c in data["cases"] if c["family"] == "mass"]
    if not rows:
        return
    md += ["## The mass, from none to the motors' limit (a centred box)", "",
           f"The motors' limit (MissionRunner's overload check: cruising at max_vel_x and accelerating at acc_lim_x "
           f"within the torque limit): a centred load of {data['motor_limit_load_kg']:.1f} kg. Saving: E-nominal's "
           "energy minus the variant's, in % of E-nominal's, paired by seed. E's estimate: the mean of the estimated "
           "mass over the seeds.", "",
           "Unloaded floor: the floor the unloaded model would choose (path and speed profile for no load) driven with the "
           "true load, % above the true floor: what not knowing the mass costs an optimal planner.", "",
           "| world | load kg | total kg | floor J | unloaded floor +% | " + " | ".join(f"{v} J" for v in VARIANTS) + " | " +
           " | ".join(f"{v} saves %" for v in VARIANTS[1:]) + " | E-oracle / floor | E's estimate kg | E-nominal s | E-oracle s |",
           "|---|---|---|---|---|" + "---|" * (2 * len(VARIANTS) - 1) + "---|---|---|---|"]
    series: dict[str, list] = defaultdict(list)
    for c in sorted(rows, key=lambda c: (c["world"], c["load_mass_kg"])):
        em, sm_, _ = paired(c, "E-nominal", c, "E")
        om, os_, _ = paired(c, "E-nominal", c, "E-oracle")
        est = [r["est_mass_kg"] for r in runs_of(c, "E") if r["est_mass_kg"] > 0]
        tn = [r["time_s"] for r in runs_of(c, "E-nominal") if clean(r)]
        to = [r["time_s"] for r in runs_of(c, "E-oracle") if clean(r)]
        fl = c["floor"]["energy_j"]
        eo = mean_energy(c, "E-oracle")
        saves = [pct(*paired(c, "E-nominal", c, v)[:2]) for v in VARIANTS[1:]]
        md.append(f"| {c['world']} | {c['load_mass_kg']:.1f} | {c['mass_kg']:.1f} | {j(fl)} | {pct(nominal_price(c))} | "
                  + " | ".join(j(mean_energy(c, v)) for v in VARIANTS) + " | " + " | ".join(saves) + " | "
                  f"{eo / fl:.3f} | {statistics.fmean(est) if est else math.nan:.1f} | "
                  f"{statistics.fmean(tn) if tn else math.nan:.1f} | {statistics.fmean(to) if to else math.nan:.1f} |")
        series[c["world"]].append((c["load_mass_kg"], fl, {v: mean_energy(c, v) for v in VARIANTS}, em, om, nominal_price(c)))
    md.append("")
    summary["mass"] = series


def high_section(data: dict, md: list[str], summary: dict) -> None:
    cases = by_id(data)
    worlds = sorted({c["world"] for c in data["cases"] if c["family"] == "high"})
    if not worlds:
        return
    md += ["## Stacked high or laid flat (the same 111 kg, the same CoM_l x, y)", "",
           "Six table5_container in one stack (CoM_g high) or in a 3 × 2 layer on the deck. The planner's model and the "
           "floor are planar (eq. 6, static support loads): the CoM's height does not enter them (the two floors differ "
           "only by the spread layer's larger yaw inertia); the simulator is 3-D (load transfer between the supports "
           "as the SGV brakes, accelerates and turns).", "",
           "| world | load | CoM_g height m | floor J | " + " | ".join(f"{v} J" for v in VARIANTS) +
           " | E-oracle saves on E-nominal % |",
           "|---|---|---|---|" + "---|" * len(VARIANTS) + "---|"]
    for w in worlds:
        for how in ("stacked", "flat"):
            c = cases.get(f"high_{w}_{how}")
            if not c:
                continue
            om, os_, _ = paired(c, "E-nominal", c, "E-oracle")
            md.append(f"| {w} | {how} | {c['com_height_m']:.3f} | {j(c['floor']['energy_j'])} | "
                      + " | ".join(j(mean_energy(c, v)) for v in VARIANTS) + f" | {pct(om, os_)} |")
    md.append("")


def overall(data: dict, summary: dict) -> list[str]:
    """The summary: what each piece of load knowledge is worth, from the tables below."""
    out = ["## Summary", ""]
    pw = summary.get("pass", {}).get("worth", [])
    tw = summary.get("turn", {}).get("worth", [])
    if pw:
        mx = max(abs(w[1]) for w in pw)
        out.append(f"- **Passing left or right** (obstacle world, load to one side): the floor with the true load prefers "
                   f"one side by at most **{mx:.2f} %** of the section's energy. Passed on the floor's cheaper side: " +
                   ", ".join(f"{v} {a}/{b}" for v, (a, b) in summary.get("pass_right", {}).items()) + " runs.")
    if tw:
        fl = [w[1] for w in tw]
        sm = [w[2] for w in tw if not math.isnan(w[2])]
        out.append(f"- **Turning towards or away from the load** (corridor and its mirror): on the floor the turn away "
                   f"costs {min(fl):+.2f} to {max(fl):+.2f} % more than the turn towards the load"
                   + (f"; in the simulator E-oracle's means differ by {min(sm):+.2f} to {max(sm):+.2f} %" if sm else "")
                   + ". A route's turn is the global plan's, not a choice the local planner makes.")
    prices = [nominal_price(c) for c in data["cases"] if c["family"] in ("mass", "high", "pass", "turn")]
    prices = [p for p in prices if not math.isnan(p)]
    mass = [c for c in data["cases"] if c["family"] == "mass"]
    if mass:
        heavy = max(mass, key=lambda c: c["load_mass_kg"])
        out.append(f"- **The mass** (a centred box, 0 to the motors' limit {data['motor_limit_load_kg']:.0f} kg): the "
                   f"floor the unloaded model would choose costs the loaded SGV "
                   + ", ".join(f"{c['load_mass_kg']:.0f} kg {pct(nominal_price(c))}" for c in sorted(mass, key=lambda c: (c['world'], c['load_mass_kg'])))
                   + " more than its own floor (corridor, then obstacle world; – where that profile cannot be driven with the load).")
        infeasible = [c["id"] for c in data["cases"] if not c.get("nominal_floor_with_true_load", {}).get("ok", True)]
        if infeasible:
            out.append(f"  The unloaded floor's profile cannot be driven at all with the true load (a torque or speed limit) in: "
                       + ", ".join(infeasible) + ".")
    # Each variant against E-nominal over every case (paired by seed): what the planner makes of the knowledge.
    for v in VARIANTS:
        if v == "E-nominal":
            continue
        d = []
        for c in data["cases"]:
            m, _, n = paired(c, "E-nominal", c, v)
            if n and c["load_mass_kg"] > 0:
                d.append((m, c["id"]))
        if d:
            vals = [x[0] for x in d]
            out.append(f"- **{v} against E-nominal** in the simulator, over the {len(d)} loaded cases: saves "
                       f"{statistics.fmean(vals):+.2f} % on average (from {min(vals):+.2f} % in {min(d)[1]} to "
                       f"{max(vals):+.2f} % in {max(d)[1]}); positive = less energy than E-nominal.")
    out.append("")
    return out


def figure(summary: dict, out: pathlib.Path) -> None:
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
    ax = axes[0]
    labels, fl, sm = [], [], []
    for fam in ("pass", "turn"):
        for name, f, s in summary.get(fam, {}).get("worth", []):
            labels.append(f"{fam}\n{name}")
            fl.append(f)
            sm.append(s)
    xs = range(len(labels))
    ax.bar([x - 0.2 for x in xs], fl, 0.4, color="black", label="floor (true load)")
    ax.bar([x + 0.2 for x in xs], [0 if math.isnan(s) else s for s in sm], 0.4, color=COLOURS["E-oracle"], label="E-oracle, simulator")
    ax.axhline(1.0, color="grey", ls=":", lw=1)
    ax.axhline(-1.0, color="grey", ls=":", lw=1)
    ax.set_xticks(list(xs))
    ax.set_xticklabels(labels, fontsize=7, rotation=40, ha="right")
    ax.set_ylabel("energy difference %\n(pass: right − left; turn: away − towards)")
    ax.set_title("symmetric choices with the load to one side")
    ax.legend(fontsize=8)
    for k, (world, pts) in enumerate(sorted(summary.get("mass", {}).items())):
        ax = axes[1 + k] if k < 2 else axes[2]
        pts.sort()
        m = [p[0] for p in pts]
        ax.plot(m, [p[1] for p in pts], "k-", marker="s", label="floor (true load)")
        ax.plot(m, [p[1] * (1 + p[5] / 100) for p in pts], "k:", marker="x", label="unloaded floor's choice, true load")
        for v in VARIANTS:
            ax.plot(m, [p[2][v] for p in pts], marker="o", color=COLOURS[v], label=v)
        ax.set_xlabel("load mass kg (centred box)")
        ax.set_ylabel("energy J")
        ax.set_title(f"mass sweep: {world}")
        ax2 = ax.twinx()
        ax2.plot(m, [p[4] for p in pts], ls="--", color=COLOURS["E-oracle"], label="E-oracle saves on E-nominal %")
        ax2.plot(m, [p[3] for p in pts], ls="--", color=COLOURS["E"], label="E saves on E-nominal %")
        ax2.axhline(0, color="grey", lw=0.5)
        ax2.set_ylabel("saving on E-nominal %")
        h1, l1 = ax.get_legend_handles_labels()
        h2, l2 = ax2.get_legend_handles_labels()
        ax.legend(h1 + h2, l1 + l2, fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--json", type=pathlib.Path, required=True, help="load_worth's JSON (report/load_worth.json)")
    p.add_argument("--merge", type=pathlib.Path, action="append", default=[],
                   help="another load_worth JSON of the same cases and seeds (more variants): its runs are added by "
                        "case id and the merged JSON is written over --json")
    a = p.parse_args(argv)
    data = json.loads(a.json.read_text())
    if data.get("tool") != "load_worth":
        print(f"{a.json}: not a load_worth report (expected 'tool': 'load_worth')", file=sys.stderr)
        return 2
    for extra in a.merge:
        more = json.loads(extra.read_text())
        if more.get("tool") != "load_worth" or more.get("seed") != data["seed"] or more.get("repeat") != data["repeat"]:
            print(f"{extra}: not a load_worth report with the same seed and repeat as {a.json}", file=sys.stderr)
            return 2
        cases = by_id(data)
        for c in more["cases"]:
            if c["id"] not in cases:
                print(f"{extra}: case {c['id']} is not in {a.json}", file=sys.stderr)
                return 2
            cases[c["id"]].setdefault("runs", []).extend(r for r in c.get("runs", []) if r["variant"] not in data["variants"])
        data["variants"] += [v for v in more["variants"] if v not in data["variants"]]
        data["wall_s"] += more["wall_s"]
        data.setdefault("merged", []).append(str(extra))
    if a.merge:
        a.json.write_text(json.dumps(data, indent=1) + "\n")
    # A case whose child process died (load_worth writes it with "failed"): named, not tabled.
    crashed = [f"{c['id']}: {c['failed']}" for c in data["cases"] if "failed" in c]
    data["cases"] = [c for c in data["cases"] if "failed" not in c]
    where = (f"{data['wall_s']:.0f} s wall, {data['jobs']} case(s) at once on {data['machine']} at the start" if "machine" in data
             else f"{data['wall_s']:.0f} s wall on one core")
    md = ["# What knowing the load is worth", "",
          f"`load_worth` (issue 12, item 3): {len(data['cases'])} cases × variants {', '.join(data['variants'])} × "
          f"{data['repeat']} noise seeds from {data['seed']}, δ = {data['energy_scale']}, power model `{data['power_model']}`, "
          f"{where}. Vehicle {data['vehicle_mass_kg']:.0f} kg, CoM_i "
          f"({100 * data['vehicle_com_x_m']:.0f}, {100 * data['vehicle_com_y_m']:.0f}) cm; max_vel_x {data['max_vel_x']} m/s, "
          f"acc_lim_x {data['acc_lim_x']} m/s². E-nominal: the planner assumes the unloaded vehicle; E: the load estimated "
          "from the first motion (LeastSquaresEstimator); E-oracle: the true load; floor: `energy_floor`'s least energy "
          "with the true load (model, obstacles known). Regenerate: `make load_worth`."
          + (f" Merged here from {len(data['merged']) + 1} invocations with the same cases and seeds." if data.get("merged") else ""), ""]
    global VARIANTS
    VARIANTS = list(data["variants"])
    summary: dict = {}
    body: list[str] = []
    pass_section(data, body, summary)
    turn_section(data, body, summary)
    mass_section(data, body, summary)
    high_section(data, body, summary)
    md += overall(data, summary) + body
    fails = failures(data)
    md += ["## Runs that did not finish clean", ""] + ([f"- {f}" for f in fails] or ["none"]) + [""]
    if crashed:
        md += ["## Cases whose process failed (not in the tables)", ""] + [f"- {f}" for f in crashed] + [""]
    png = a.json.with_suffix(".png")
    figure(summary, png)
    md += [f"![load worth]({png.name})", ""]
    a.json.with_suffix(".md").write_text("\n".join(md))
    print(f"wrote {a.json.with_suffix('.md')} and {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
