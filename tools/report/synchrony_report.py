"""The synchrony part of the simulator's report (docs/synchrony.md): per joint model and motion, every
method's arrival, joint speed and acceleration used, internal error of the held objects and the paper's
velocity-error gap; the sync method at the paper law's own peak joint speed; the arrival and internal-error
plots.

A variant is one kinsync-sim run of every scenario: results.json (ideal joints, the task files' motions) and
results-VARIANT.json (VARIANT: the joint model, +motion, +speedS; kinsync-sim --help).
"""
import glob
import json
import os
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from paper_panels import n_ees, save  # noqa: E402

PAPER = "subbase+network"  # the paper's recommended combination: its speed is the reference


def variants(sim_dir, load):
    """{variant name: [runs]} for every results file in sim_dir; the paper-speed runs apart."""
    out = {}
    for path in sorted(glob.glob(os.path.join(sim_dir, "results*.json"))):
        name = os.path.basename(path)[len("results"):-len(".json")].lstrip("-") or "ideal"
        out[name] = load(sim_dir, os.path.basename(path))
    return out


def entry(m):
    s = m["synchrony"]
    return {"arrival_periods": s["arrival_periods"], "arrival_spread": s["arrival_spread"],
            "reach_periods": m["reach_periods"], "peak_joint_speed": round(s["peak_joint_speed"], 4),
            "peak_joint_accel": round(s["peak_joint_accel"], 3),
            "internal_error": None if s["internal_error"] is None else
            {k: round(v, 6) for k, v in s["internal_error"].items()},
            "max_velocity_error_gap": round(m["max_velocity_error_gap"], 6)}


def synchrony(all_variants):
    """reproduction.json's "synchrony": {"variants": {variant: {scenario: {combination: entry}}},
    "paper_speed": {scenario: the sync reach at the paper law's peak joint speed}}."""
    table, paper_speed = {}, {}
    for name, runs in all_variants.items():
        if name.startswith("speed"):
            continue
        for run in runs:
            table.setdefault(name, {}).setdefault(run["scenario"], {})[run["combination"]] = entry(run["metrics"])
    ideal = table.get("ideal", {})
    for name, runs in all_variants.items():
        if not re.fullmatch(r"speed[0-9.e+-]+", name):
            continue
        for run in runs:
            paper = ideal.get(run["scenario"], {}).get(PAPER)
            if paper is None:
                continue
            mine = run["metrics"]["reach_periods"]
            paper_speed[run["scenario"]] = {
                "speed_limit": run["speed_limit"], "paper_peak_joint_speed": paper["peak_joint_speed"],
                "paper_reach_periods": paper["reach_periods"], "sync_reach_periods": mine,
                "sync_peak_joint_speed": round(run["metrics"]["synchrony"]["peak_joint_speed"], 4),
                "fewer": round(paper["reach_periods"] / mine, 2) if mine else None}
    return {"variants": table, "paper_speed": paper_speed}


def rotations(rv):
    """Rotation matrices (n, 3, 3) of rotation vectors (n, 3), Rodrigues."""
    th = np.linalg.norm(rv, axis=1)
    k = rv / np.where(th > 0, th, 1)[:, None]
    kx = np.zeros((len(rv), 3, 3))
    kx[:, 0, 1], kx[:, 0, 2], kx[:, 1, 2] = -k[:, 2], k[:, 1], -k[:, 0]
    kx = kx - kx.transpose(0, 2, 1)
    s, c = np.sin(th)[:, None, None], np.cos(th)[:, None, None]
    return np.eye(3) + s * kx + (1 - c) * kx @ kx


def internal_error(log, i, j):
    """EE j seen from EE i against the same of their targets, per period: (mm, mrad)."""
    def pose(p, r, e):
        return (rotations(np.stack([log[f"{r}{a}{e}"] for a in "xyz"], 1)),
                np.stack([log[f"{p}{a}{e}"] for a in "xyz"], 1))
    rs_i, ps_i = pose("s", "sr", i)
    rs_j, ps_j = pose("s", "sr", j)
    rt_i, pt_i = pose("t", "tr", i)
    rt_j, pt_j = pose("t", "tr", j)
    rel_p = np.einsum("nji,nj->ni", rs_i, ps_j - ps_i) - np.einsum("nji,nj->ni", rt_i, pt_j - pt_i)
    d = np.einsum("nji,njk->nik", rs_i, rs_j) @ np.einsum("nji,njk->nik", rt_i, rt_j).transpose(0, 2, 1)
    ang = np.arccos(np.clip((np.trace(d, axis1=1, axis2=2) - 1) / 2, -1, 1))
    return np.linalg.norm(rel_p, axis=1) * 1e3, ang * 1e3


def plot_arrival(scenario, runs, logs, combos, out_dir):
    """The reach: every EE's error norm on one log axis, one panel per method."""
    fig, axes = plt.subplots(1, len(combos), figsize=(3.4 * len(combos), 3.2), sharey=True)
    for ax, combo in zip(axes, combos):
        log, s = logs[combo], runs[combo]["metrics"]["synchrony"]
        reach = log["phase"] == 0 if runs[combo]["metrics"]["reach_periods"] > 0 else np.ones(len(log), bool)
        for i in range(1, n_ees(log) + 1):
            ax.semilogy(log["k"][reach], np.maximum(log[f"e{i}"][reach], 1e-9), label=f"EE{i}")
        ax.axhline(1e-3, color="grey", ls=":", lw=1)
        ax.set_xscale("symlog", linthresh=50)
        ax.set_title(f"{combo}\narrival {s['arrival_periods']}, spread {s['arrival_spread']}", fontsize=8)
        ax.set_xlabel("period k")
    axes[0].set_ylabel("|e_i| (weighted)")
    axes[0].legend(fontsize=7)
    return save(fig, out_dir, f"arrival_{scenario}.png")


def plot_internal(scenario, runs, logs, combos, out_dir):
    """While holding: the internal error over task time, one panel per method."""
    fig, axes = plt.subplots(2, len(combos), figsize=(3.4 * len(combos), 5), sharex=True)
    for c, combo in enumerate(combos):
        log, run = logs[combo], runs[combo]
        task = log["phase"] == 1
        t = (log["k"][task] - run["metrics"]["reach_periods"]) * run["dt"]
        mm, mrad = internal_error(log[task], 1, 2)
        axes[0, c].plot(t, mm)
        axes[1, c].plot(t, mrad, color="tab:red")
        ie = run["metrics"]["synchrony"]["internal_error"]
        axes[0, c].set_title(f"{combo}\nmax {ie['max_mm']:.4f} mm, {ie['max_mrad']:.4f} mrad", fontsize=8)
        axes[1, c].set_xlabel("task time (s)")
    axes[0, 0].set_ylabel("internal position error (mm)")
    axes[1, 0].set_ylabel("internal rotation error (mrad)")
    return save(fig, out_dir, f"internal_{scenario}.png")
