#!/usr/bin/python3
"""Report of a rig run or a real robot from its LCM log: the paper's Figs 12/14/16 panels, network
gains, planner states, and a summary table; one HTML page and summary.json.

usage: rig_report.py LOG OUT_DIR [--build BUILD] [--title TEXT]
Works on lcm-logger logs, recorded live or from a log replayed with lcm-logplayer.
Time 0 is the start of the object motion (targets start moving), else the first RUN period.
"""
import argparse
import json
import os
import sys

import numpy as np

from lcm_log import LogError, decode
from paper_panels import plot_paper_panels, save
import matplotlib.pyplot as plt

MOVING = 1e-5  # m/s or rad/s of target velocity: the object moves


def fail(msg):
    sys.exit(f"rig_report: {msg}")


def latest(times, stamps):
    """Index of the last stamp <= each time (0 before the first)."""
    return np.clip(np.searchsorted(stamps, times, side="right") - 1, 0, None)


def columns(msgs):
    """The paper-panel array, one row per EE_STATE message."""
    ee = msgs["EE_STATE"]
    js = msgs["JOINT_STATE"]
    ps = msgs["PLANNER_STATUS"]
    if not ee or not js or not ps:
        missing = [c for c in ("EE_STATE", "JOINT_STATE", "PLANNER_STATUS") if not msgs[c]]
        fail(f"the log has no {', '.join(missing)} messages: was the gateway running and logged?")
    t = np.array([u for u, _ in ee], dtype=float)
    n_e, n_j = ee[0][1].n_ees, js[0][1].n_joints
    j_idx = latest(t, np.array([u for u, _ in js], dtype=float))
    p_idx = latest(t, np.array([u for u, _ in ps], dtype=float))
    names = ["utime", "run", "moving"]
    for i in range(1, n_e + 1):
        names += [f"{c}{i}" for c in ("sx", "sy", "sz", "srx", "sry", "srz", "tx", "ty", "tz", "vx", "vy", "vz",
                                      "wx", "wy", "wz", "w", "e", "g", "ep", "er")]
    names += [f"q{j}" for j in range(1, n_j + 1)]
    log = np.zeros(len(ee), dtype=[(n, float) for n in names])
    log["utime"] = t
    for k, (_, m) in enumerate(ee):
        st = ps[p_idx[k]][1]
        q = js[j_idx[k]][1]
        log["run"][k] = st.state == 4
        log["moving"][k] = max(np.abs(np.array(m.target_velocity)).max(initial=0), 0) > MOVING
        for i in range(n_e):
            r = i + 1
            for c, comp in enumerate("xyz"):
                log[f"s{comp}{r}"][k] = m.position[i][c]
                log[f"sr{comp}{r}"][k] = m.rotvec[i][c]
                log[f"t{comp}{r}"][k] = m.target_position[i][c]
                log[f"v{comp}{r}"][k] = m.velocity[i][c]
                log[f"w{comp}{r}"][k] = m.velocity[i][3 + c]
            log[f"w{r}"][k] = np.linalg.norm(np.array(m.velocity[i]) - np.array(m.target_velocity[i]))
            log[f"ep{r}"][k] = m.pos_error[i]
            log[f"er{r}"][k] = m.rot_error[i]
            log[f"e{r}"][k] = st.err_norm[i] if i < st.n_ees else np.nan
            log[f"g{r}"][k] = st.gain[i] if i < st.n_ees else np.nan
        for j in range(n_j):
            log[f"q{j + 1}"][k] = q.position[j]
    return log, n_e


def time_zero(log):
    moving = np.flatnonzero(log["moving"] > 0)
    if len(moving):
        return log["utime"][moving[0]], "motion"
    run = np.flatnonzero(log["run"] > 0)
    return (log["utime"][run[0]] if len(run) else log["utime"][0]), "first RUN"


def phase_errors(log, n_e, sel):
    """Max and RMS position/rotation error per EE over the rows sel (None when empty)."""
    if not sel.any():
        return None
    out = {}
    for i in range(1, n_e + 1):
        ep, er = log[f"ep{i}"][sel], log[f"er{i}"][sel]
        out[f"EE{i}"] = {"max_pos_err_m": float(ep.max()), "rms_pos_err_m": float(np.sqrt(np.mean(ep ** 2))),
                         "max_rot_err_rad": float(er.max()), "rms_rot_err_rad": float(np.sqrt(np.mean(er ** 2)))}
    return out


def plot_gains_states(t, log, n_e, msgs, t0, out_dir):
    fig, axes = plt.subplots(1, 2, figsize=(14, 3.4))
    for i in range(1, n_e + 1):
        axes[0].plot(t, log[f"g{i}"], label=f"EE{i}")
    axes[0].set_title("network gain factor g_i")
    st = msgs["PLANNER_STATUS"]
    ts = (np.array([u for u, _ in st], dtype=float) - t0) * 1e-6
    axes[1].step(ts, [m.state for _, m in st], where="post")
    axes[1].set_yticks(range(7), ["boot", "configure", "enable", "ready", "run", "hold", "fault"])
    axes[1].set_title("firmware state")
    for ax in axes:
        ax.set_xlabel("time (s)")
        ax.axvline(0, color="grey", lw=0.6)
    axes[0].legend(fontsize=8)
    return save(fig, out_dir, "gains_states.png")


def write_html(out_dir, title, summary, figures):
    with open(os.path.join(out_dir, "index.html"), "w") as f:
        f.write(f"<!doctype html><meta charset=utf-8><title>{title}</title>\n<style>body{{font-family:sans-serif;"
                "margin:2em}td,th{border:1px solid #ccc;padding:3px 6px;font-size:13px}table{border-collapse:"
                "collapse}img{max-width:100%}</style>\n")
        f.write(f"<h1>{title}</h1>\n<p>From <code>{summary['log']}</code>; time 0 = {summary['time_zero']}. "
                "Numbers also in <a href=summary.json>summary.json</a>.</p>\n")
        f.write("<h2>Tracking</h2><table><tr><th>phase<th>EE<th>max pos err (mm)<th>RMS pos err (mm)"
                "<th>max rot err (mrad)<th>RMS rot err (mrad)</tr>\n")
        for phase in ("reach_end", "task"):
            for ee, e in (summary[phase] or {}).items():
                f.write(f"<tr><td>{phase}<td>{ee}<td>{e['max_pos_err_m'] * 1e3:.4f}<td>{e['rms_pos_err_m'] * 1e3:.4f}"
                        f"<td>{e['max_rot_err_rad'] * 1e3:.4f}<td>{e['rms_rot_err_rad'] * 1e3:.4f}</tr>\n")
        f.write("</table>\n<h2>Messages</h2><table><tr><th>channel<th>messages<th>lost<th>undecodable"
                "<th>out of order</tr>\n")
        for ch, s in summary["channels"].items():
            f.write(f"<tr><td>{ch}<td>{s['messages']}<td>{s['lost']}<td>{s['undecodable']}<td>{s['out_of_order']}</tr>\n")
        f.write("</table>\n<h2>Faults and holds</h2><ul>\n")
        for x in summary["faults"] or ["none"]:
            f.write(f"<li>{x}</li>\n")
        f.write("</ul>\n")
        for sub, name in figures:
            f.write(f"<h2>{sub}</h2><img src='{name}'>\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("log")
    ap.add_argument("out_dir")
    ap.add_argument("--build", default=os.environ.get("BUILD", "build"))
    ap.add_argument("--title", default="kinsync run")
    a = ap.parse_args()
    try:
        msgs, stats, other = decode(a.log, a.build)
    except LogError as e:
        fail(str(e))
    log, n_e = columns(msgs)
    t0, zero = time_zero(log)
    t = (log["utime"] - t0) * 1e-6
    os.makedirs(a.out_dir, exist_ok=True)
    reach_end = (t < 0) & (t >= -0.5) & (log["run"] > 0)  # the last half second before the motion
    summary = {
        "log": a.log, "time_zero": zero, "duration_s": float(t[-1] - t[0]),
        "run_periods": int(log["run"].sum()),
        "reach_end": phase_errors(log, n_e, reach_end) if zero == "motion" else None,
        "task": phase_errors(log, n_e, (t >= 0) & (log["run"] > 0)),
        "channels": stats, "other_channels": other,
        "faults": [f"{(u - t0) * 1e-6:.2f} s {m.source}: {m.text}" for u, m in msgs["FAULTS"]],
    }
    figures = [("The paper's panels (Figs 12/14/16)", plot_paper_panels(t, "time (s)", log, a.title, a.out_dir, "panels.png")),
               ("Network gains and firmware state", plot_gains_states(t, log, n_e, msgs, t0, a.out_dir))]
    with open(os.path.join(a.out_dir, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)
        f.write("\n")
    write_html(a.out_dir, a.title, summary, figures)
    print(f"rig_report: {os.path.join(a.out_dir, 'index.html')}")


if __name__ == "__main__":
    main()
