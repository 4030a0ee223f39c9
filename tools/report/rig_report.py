#!/usr/bin/python3
"""Report of a rig run or a real robot from its LCM log: the paper's Figs 12/14/16 panels, network
gains, planner states, with kinsync-vision its latency and pose error over time, and a summary
table; one HTML page and summary.json.

usage: rig_report.py LOG OUT_DIR [--build BUILD] [--title TEXT] [--sweep FAULT_SWEEP_JSON]
Works on lcm-logger logs, recorded live or from a log replayed with lcm-logplayer.
Time 0 is the start of the object motion (targets start moving; under kinsync-vision's synthetic
camera, its true poses start moving), else the first RUN period.
"""
import argparse
import html
import json
import os
import sys

import numpy as np

from lcm_log import LogError
from paper_panels import plot_paper_panels, save
from rig_summary import summarize
from sweep_report import report_section
import matplotlib.pyplot as plt  # after paper_panels chose the Agg backend


def fail(msg):
    sys.exit(f"rig_report: {msg}")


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


def vision_series(msgs, t0):
    """Per OBJECT_POSES message of kinsync-vision: log time (s), latency (ms: publish - capture), and its
    frame 0's position (mm) and rotation (deg) error against the synthetic camera's truth of the same
    capture; None without vision messages."""
    truth = {m.frames[0].stamp_us: m.frames[0] for _, m in msgs["VISION_TRUTH"] if m.n_frames}
    rows = []
    for u, m in msgs["OBJECT_POSES"]:
        if m.source != "vision" or not m.n_frames:
            continue
        f = m.frames[0]
        tr = truth.get(f.stamp_us)
        pos = rot = np.nan
        if tr is not None:
            pos = np.linalg.norm(np.array(f.position) - np.array(tr.position)) * 1e3
            dot = abs(float(np.dot(f.orientation, tr.orientation)))
            rot = np.degrees(2 * np.arccos(min(1.0, dot)))
        rows.append(((u - t0) * 1e-6, (m.utime - f.stamp_us) * 1e-3, pos, rot))
    return np.array(rows) if rows else None


def plot_vision(v, out_dir):
    fig, axes = plt.subplots(1, 2, figsize=(14, 3.4))
    axes[0].plot(v[:, 0], v[:, 1], ".", ms=2)
    axes[0].set_title(f"vision latency, capture to publish (ms): median {np.median(v[:, 1]):.1f}, "
                      f"p99 {np.percentile(v[:, 1], 99):.1f}")
    axes[1].plot(v[:, 0], v[:, 2], ".", ms=2, label="position (mm)")
    axes[1].plot(v[:, 0], v[:, 3], ".", ms=2, label="rotation (deg)")
    axes[1].set_title("vision pose error against the synthetic camera's truth, object frame 0")
    axes[1].legend(fontsize=8)
    for ax in axes:
        ax.set_xlabel("time (s)")
        ax.axvline(0, color="grey", lw=0.6)
    return save(fig, out_dir, "vision.png")


def write_html(out_dir, title, summary, figures, sections=""):
    with open(os.path.join(out_dir, "index.html"), "w") as f:
        f.write(f"<!doctype html><meta charset=utf-8><title>{title}</title>\n<style>body{{font-family:sans-serif;"
                "margin:2em}td,th{border:1px solid #ccc;padding:3px 6px;font-size:13px}table{border-collapse:"
                "collapse}img{max-width:100%}</style>\n")
        f.write(f"<h1>{title}</h1>\n<p>From <code>{html.escape(summary['log'])}</code>; time 0 = {summary['time_zero']}. "
                "Numbers also in <a href=summary.json>summary.json</a>.</p>\n")
        f.write("<h2>Tracking</h2><table><tr><th>phase<th>EE<th>max pos err (mm)<th>RMS pos err (mm)"
                "<th>max rot err (mrad)<th>RMS rot err (mrad)</tr>\n")
        for phase in ("reach_end", "task"):
            for ee, e in (summary[phase] or {}).items():
                f.write(f"<tr><td>{phase}<td>{ee}<td>{e['max_pos_err_m'] * 1e3:.4f}<td>{e['rms_pos_err_m'] * 1e3:.4f}"
                        f"<td>{e['max_rot_err_rad'] * 1e3:.4f}<td>{e['rms_rot_err_rad'] * 1e3:.4f}</tr>\n")
        f.write("</table>\n<h2>Messages</h2><table><tr><th>channel<th>messages<th>lost<th>undecodable"
                "<th>out of order<th>skipped<th>first undecodable</tr>\n")
        for ch, s in summary["channels"].items():
            f.write(f"<tr><td>{ch}<td>{s['messages']}<td>{s['lost']}<td>{s['undecodable']}<td>{s['out_of_order']}"
                    f"<td>{s.get('skipped', 0)}<td>{html.escape(s['first_undecodable'] or '')}</tr>\n")
        f.write("</table>\n")
        if summary["log_damage"]:
            f.write("<h2>Damaged stretches of the log (skipped)</h2><ul>\n")
            for x in summary["log_damage"]:
                f.write(f"<li>{html.escape(x)}</li>\n")
            f.write("</ul>\n")
        f.write("<h2>Faults and holds</h2><ul>\n")
        for x in summary["faults"] or ["none"]:
            f.write(f"<li>{html.escape(x)}</li>\n")  # FAULTS text comes from LCM: anyone can write it
        f.write("</ul>\n" + sections)
        for sub, name in figures:
            f.write(f"<h2>{sub}</h2><img src='{name}'>\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("log")
    ap.add_argument("out_dir")
    ap.add_argument("--build", default=os.environ.get("BUILD", "build"))
    ap.add_argument("--title", default="kinsync run")
    ap.add_argument("--sweep", help="the fault sweep's result (tests/hil/sweep_judge.py --json): its table too")
    a = ap.parse_args()
    try:
        summary, log, n_e, t0, msgs = summarize(a.log, a.build)
    except LogError as e:
        fail(str(e))
    t = (log["utime"] - t0) * 1e-6
    os.makedirs(a.out_dir, exist_ok=True)
    figures = [("The paper's panels (Figs 12/14/16)", plot_paper_panels(t, "time (s)", log, a.title, a.out_dir, "panels.png")),
               ("Network gains and firmware state", plot_gains_states(t, log, n_e, msgs, t0, a.out_dir))]
    v = vision_series(msgs, t0)
    if v is not None:
        figures.append(("Vision: latency and pose error", plot_vision(v, a.out_dir)))
        err = v[~np.isnan(v[:, 2])]
        summary["vision"] = {"poses": int(len(v)), "latency_ms_median": float(np.median(v[:, 1])),
                             "latency_ms_p99": float(np.percentile(v[:, 1], 99)),
                             "pos_err_mm_median": float(np.median(err[:, 2])) if len(err) else None,
                             "rot_err_deg_median": float(np.median(err[:, 3])) if len(err) else None}
    sweep_html = ""
    if a.sweep:
        try:
            summary["fault_sweep"], sweep_html = report_section(a.sweep)
        except LogError as e:
            fail(str(e))
    with open(os.path.join(a.out_dir, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)
        f.write("\n")
    write_html(a.out_dir, a.title, summary, figures, sweep_html)
    print(f"rig_report: {os.path.join(a.out_dir, 'index.html')}")


if __name__ == "__main__":
    main()
