#!/usr/bin/env python3
"""Report of a kinsync-sim run: paper-style PNG plots, an HTML page and reproduction.json.

usage: sim_report.py SIM_DIR REPORT_DIR
Reads SIM_DIR/results.json (and results-lag.json when present) and each run's log.csv; the synchrony
table and plots (synchrony_report.py) from every SIM_DIR/results*.json.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from paper_panels import n_ees, n_joints, plot_paper_panels, save  # noqa: E402
from synchrony_report import plot_arrival, plot_internal, synchrony, variants  # noqa: E402

COMBOS = ["traditional", "subbase", "traditional+network", "subbase+network"]
COLORS = ["tab:blue", "tab:orange", "tab:green", "tab:red"]


def fail(msg):
    sys.exit(f"sim_report: {msg}")


def load_results(sim_dir, name):
    path = os.path.join(sim_dir, name)
    if not os.path.exists(path):
        return []
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{path}: cannot read ({e}); rerun kinsync-sim")


def load_log(run):
    path = run["log"]
    try:
        return np.genfromtxt(path, delimiter=",", names=True)
    except (OSError, ValueError) as e:
        fail(f"{path}: cannot read ({e}); rerun kinsync-sim")


def time_axis(log, run):
    """Task time (s) for dual-arm tasks (0 = task start), period index for static scenarios."""
    if run["metrics"]["reach_periods"] > 0:
        return (log["k"] - run["metrics"]["reach_periods"]) * run["dt"], "task time (s)"
    return log["k"], "period k"


def plot_static_comparison(runs, logs, out_dir):
    """Three-arm reach: EE error norms of the four combinations side by side (paper Figs 7e/f, 8e/f)."""
    fig, axes = plt.subplots(1, 4, figsize=(16, 3.6), sharey=True)
    for ax, combo in zip(axes, COMBOS):
        run = runs[combo]
        log = logs[combo]
        for i in range(1, n_ees(log) + 1):
            ax.semilogy(log["k"], np.maximum(log[f"e{i}"], 1e-12), label=f"EE{i}")
        ax.axhline(1e-3, color="grey", ls=":", lw=1)
        ax.set_title(f"{combo}\nperiods to 1e-3: {run['metrics']['periods_to_1e-3']}", fontsize=9)
        ax.set_xlabel("period k")
        ax.set_xlim(0, 200)
    axes[0].set_ylabel("|e_i| (m, rad)")
    axes[0].legend(fontsize=8)
    return save(fig, out_dir, "three_arm_errors.png")


def plot_static_detail(run, log, out_dir, combo):
    """Three-arm reach, one combination: joint angles, EE velocities, network gains."""
    fig, axes = plt.subplots(1, 4, figsize=(16, 3.4))
    k = log["k"]
    for j in range(1, n_joints(log) + 1):
        axes[0].plot(k, np.degrees(log[f"q{j}"]), lw=0.8)
    axes[0].set_title("joint angles (deg)")
    for i in range(1, n_ees(log) + 1):
        axes[1].plot(k, np.hypot(log[f"vx{i}"], log[f"vy{i}"]), label=f"EE{i}")
        axes[2].plot(k, np.abs(log[f"wz{i}"]), label=f"EE{i}")
        axes[3].plot(k, log[f"g{i}"], label=f"EE{i}")
    axes[1].set_title("EE position velocity (m/s)")
    axes[2].set_title("EE attitude velocity (rad/s)")
    axes[3].set_title("network gain factor g_i")
    for ax in axes:
        ax.set_xlim(0, 200)
        ax.set_xlabel("period k")
    axes[1].legend(fontsize=8)
    return save(fig, out_dir, f"three_arm_{combo.replace('+', '_')}.png")


def plot_task_paper_style(task, run, log, out_dir):
    """Dual-arm task, one combination, the panels of the paper's Figs 12/14/16 (mm, rad)."""
    t, tlabel = time_axis(log, run)
    sel = t >= -2.0
    return plot_paper_panels(t[sel], tlabel, log[sel], f"{run['robot']} {task}: {run['combination']} ({run['joints']} joints)",
                             out_dir, f"dual_{task}_{run['combination'].replace('+', '_')}_{run['joints']}.png")


def plot_task_comparison(task, runs, logs, out_dir):
    """Dual-arm task: pose error, velocity error and gains, the four combinations side by side."""
    fig, axes = plt.subplots(3, 4, figsize=(17, 8), sharex=True)
    for c, combo in enumerate(COMBOS):
        run, log = runs[combo], logs[combo]
        t, tlabel = time_axis(log, run)
        sel = t >= 0
        for i in range(1, n_ees(log) + 1):
            axes[0, c].plot(t[sel], log[f"ep{i}"][sel] * 1e3, label=f"EE{i}")
            axes[1, c].plot(t[sel], log[f"w{i}"][sel], label=f"EE{i}")
            axes[2, c].plot(t[sel], log[f"g{i}"][sel], label=f"EE{i}")
        m = run["metrics"]
        axes[0, c].set_title(f"{combo}\nmax pos err {max(m['max_pos_err_m']) * 1e3:.4f} mm", fontsize=9)
        axes[1, c].set_title(f"velocity error w_i, max gap {m['max_velocity_error_gap']:.4f}", fontsize=9)
        axes[2, c].set_title("network gain g_i", fontsize=9)
        axes[2, c].set_xlabel(tlabel)
    axes[0, 0].set_ylabel("position error (mm)")
    axes[0, 0].legend(fontsize=8)
    return save(fig, out_dir, f"dual_{task}_comparison.png")


def reproduction(results):
    rep = {"three_arm_15": {}, "dual_arm_13": {}}
    for run in results:
        m = run["metrics"]
        if run["robot"] == "three_arm_15":
            rep["three_arm_15"][run["combination"]] = {"periods_to_1e-3": m["periods_to_1e-3"]}
        else:
            rep["dual_arm_13"].setdefault(run["scenario"], {})[run["combination"]] = {
                "max_pos_err_mm": [round(v * 1e3, 6) for v in m["max_pos_err_m"]],
                "max_rot_err_rad": [round(v, 7) for v in m["max_rot_err_rad"]],
                "max_velocity_error_gap": round(m["max_velocity_error_gap"], 6),
                "reach_periods": m["reach_periods"],
            }
    return rep


def summary_rows(results):
    rows = []
    for run in results:
        m = run["metrics"]
        if run["robot"] == "three_arm_15":
            detail = f"periods to 1e-3: {m['periods_to_1e-3']}"
        else:
            detail = (f"reach {m['reach_periods']} periods; max pos err "
                      f"{', '.join(f'{v * 1e3:.4f}' for v in m['max_pos_err_m'])} mm; max rot err "
                      f"{', '.join(f'{v:.5f}' for v in m['max_rot_err_rad'])} rad; "
                      f"max velocity-error gap {m['max_velocity_error_gap']:.4f}")
        flags = []
        if not m["reach_converged"]:
            flags.append("reach NOT converged")
        if m["rejected_periods"]:
            flags.append(f"{m['rejected_periods']} rejected periods")
        if m["min_vel_scale"] < 1:
            flags.append(f"velocity-limited (scale {m['min_vel_scale']:.2f})")
        if m["clamped_periods"]:
            flags.append(f"{m['clamped_periods']} periods at a position limit")
        rows.append((run["scenario"], run["combination"], run["joints"], detail, "; ".join(flags)))
    return rows


def write_html(out_dir, rows, figures):
    with open(os.path.join(out_dir, "index.html"), "w") as f:
        f.write("<!doctype html><meta charset=utf-8><title>kinsync simulation report</title>\n")
        f.write("<style>body{font-family:sans-serif;margin:2em}td,th{border:1px solid #ccc;padding:3px 6px;"
                "font-size:13px}table{border-collapse:collapse}img{max-width:100%}</style>\n")
        f.write("<h1>kinsync: the paper's scenarios on the planner core</h1>\n")
        f.write("<p>Measured by <code>kinsync-sim</code>; numbers also in <a href=reproduction.json>"
                "reproduction.json</a>. Error norms are the paper's mixed norms (m and rad for the three-arm "
                "robot, mm and rad for the dual arm).</p>\n<table><tr><th>scenario<th>combination<th>joints"
                "<th>result<th>notes</tr>\n")
        for r in rows:
            f.write("<tr>" + "".join(f"<td>{c}" for c in r) + "</tr>\n")
        f.write("</table>\n")
        for title, name in figures:
            f.write(f"<h2>{title}</h2><img src='{name}'>\n")


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sim_dir, out_dir = sys.argv[1], sys.argv[2]
    results = load_results(sim_dir, "results.json")
    if not results:
        fail(f"{sim_dir}/results.json: missing or empty; run kinsync-sim --out {sim_dir} first")
    lag = load_results(sim_dir, "results-lag.json")
    os.makedirs(out_dir, exist_ok=True)
    figures = []
    by_scenario = {}
    for run in results:
        by_scenario.setdefault(run["scenario"], {})[run["combination"]] = run
    for scenario, runs in by_scenario.items():
        missing = [c for c in COMBOS if c not in runs]
        if missing:
            fail(f"{sim_dir}/results.json: scenario {scenario} lacks {', '.join(missing)}; run all combinations")
        methods = COMBOS + [c for c in runs if c not in COMBOS]  # and kinsync's own (sync)
        logs = {c: load_log(runs[c]) for c in methods}
        print(f"report: {scenario}", flush=True)
        figures.append((f"{scenario}: arrival, every method", plot_arrival(scenario, runs, logs, methods, out_dir)))
        if all(runs[c]["metrics"]["synchrony"]["internal_error"] for c in methods):
            figures.append((f"{scenario}: internal error of the held object, every method",
                            plot_internal(scenario, runs, logs, methods, out_dir)))
        if scenario == "three_arm_reach":
            figures.append(("three_arm_15 static reach: error norms", plot_static_comparison(runs, logs, out_dir)))
            for combo in ("traditional", "subbase+network"):
                figures.append((f"three_arm_15 {combo}: joints, velocities, gains",
                                plot_static_detail(runs[combo], logs[combo], out_dir, combo)))
        else:
            figures.append((f"dual_arm_13 {scenario}: combinations compared",
                            plot_task_comparison(scenario, runs, logs, out_dir)))
            figures.append((f"dual_arm_13 {scenario}: subbase+network, paper-style panels",
                            plot_task_paper_style(scenario, runs["subbase+network"], logs["subbase+network"],
                                                  out_dir)))
    for run in lag:
        figures.append((f"{run['robot']} {run['scenario']}: {run['combination']} with lagging joints",
                        plot_task_paper_style(run["scenario"], run, load_log(run), out_dir)))
    with open(os.path.join(out_dir, "reproduction.json"), "w") as f:
        rep = reproduction(results)
        rep["synchrony"] = synchrony(variants(sim_dir, load_results))
        json.dump(rep, f, indent=2)
        f.write("\n")
    write_html(out_dir, summary_rows(results + lag), figures)
    print(f"report: {os.path.join(out_dir, 'index.html')}")


if __name__ == "__main__":
    main()
