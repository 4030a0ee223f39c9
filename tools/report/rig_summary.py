#!/usr/bin/python3
"""Summary of a rig run or a real robot from its LCM log (numpy only, quick in the rig's guest):
tracking errors per EE at the end of the reach and during the task, messages per channel (lost,
undecodable, out of order, skipped), faults, damaged stretches of the log.

usage: rig_summary.py LOG [--build BUILD] [--json FILE]
Time 0 is the start of the object motion (targets start moving; under kinsync-vision's synthetic
camera, its true poses start moving), else the first RUN period.
"""
import argparse
import collections
import json
import os
import sys

import numpy as np

from lcm_log import LogError, decode


def fail(msg):
    sys.exit(f"rig_summary: {msg}")


MOVING = 1e-5  # m/s or rad/s of target velocity: the object moves


def latest(times, stamps):
    """Index of the last stamp <= each time (0 before the first)."""
    return np.clip(np.searchsorted(stamps, times, side="right") - 1, 0, None)


def same_count(msgs, channel, field, stats):
    """The messages of channel whose count field (n_ees, n_joints) has the log's most common value, and
    that value; the others (another robot's, or a hostile publisher's) are counted in stats as skipped."""
    n = collections.Counter(getattr(m, field) for _, m in msgs[channel]).most_common(1)[0][0]
    kept = [(u, m) for u, m in msgs[channel] if getattr(m, field) == n]
    stats[channel]["skipped"] = len(msgs[channel]) - len(kept)
    return kept, n


def columns(msgs, stats):
    """The paper-panel array, one row per EE_STATE message (of the log's EE and joint count)."""
    ps = msgs["PLANNER_STATUS"]
    if not msgs["EE_STATE"] or not msgs["JOINT_STATE"] or not ps:
        missing = [c for c in ("EE_STATE", "JOINT_STATE", "PLANNER_STATUS") if not msgs[c]]
        fail(f"the log has no {', '.join(missing)} messages: was the gateway running and logged?")
    ee, n_e = same_count(msgs, "EE_STATE", "n_ees", stats)
    js, n_j = same_count(msgs, "JOINT_STATE", "n_joints", stats)
    t = np.array([u for u, _ in ee], dtype=float)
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


def truth_motion_start(msgs):
    """The log time of the synthetic camera's last frame before its object frame 0 first moved (None
    without VISION_TRUTH, or if it never moved): vision's noise moves its targets from the start."""
    truth = [(u, m.frames[0]) for u, m in msgs["VISION_TRUTH"] if m.n_frames]
    first = truth[0][1] if truth else None
    for (u, _), (_, f) in zip(truth, truth[1:]):
        moved = np.abs(np.array(f.position) - np.array(first.position)).max() > 1e-9 or \
            np.abs(np.array(f.orientation) - np.array(first.orientation)).max() > 1e-9
        if moved:
            return float(u)
    return None


def time_zero(log, msgs):
    start = truth_motion_start(msgs)
    if start is not None:
        return start, "motion"
    moving = np.flatnonzero(log["moving"] > 0)
    if len(moving) and not msgs["VISION_TRUTH"]:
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


def summarize(path, build):
    """(summary dict, panel array, EE count, time 0 in us, messages) of the log at path."""
    damage = []
    msgs, stats, other = decode(path, build, damage)
    for d in damage:
        print(f"warning: {d}", file=sys.stderr)
    log, n_e = columns(msgs, stats)
    t0, zero = time_zero(log, msgs)
    t = (log["utime"] - t0) * 1e-6
    reach_end = (t < 0) & (t >= -0.5) & (log["run"] > 0)  # the last half second before the motion
    summary = {
        "log": path, "time_zero": zero, "duration_s": float(t[-1] - t[0]),
        "run_periods": int(log["run"].sum()),
        "reach_end": phase_errors(log, n_e, reach_end) if zero == "motion" else None,
        "task": phase_errors(log, n_e, (t >= 0) & (log["run"] > 0)),
        "channels": stats, "other_channels": other, "log_damage": damage,
        "faults": [f"{(u - t0) * 1e-6:.2f} s {m.source}: {m.text}" for u, m in msgs["FAULTS"]],
    }
    return summary, log, n_e, t0, msgs


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("log")
    ap.add_argument("--build", default=os.environ.get("BUILD", "build"))
    ap.add_argument("--json", help="also write the summary here")
    a = ap.parse_args()
    try:
        summary = summarize(a.log, a.build)[0]
    except LogError as e:
        fail(str(e))
    text = json.dumps(summary, indent=2) + "\n"
    sys.stdout.write(text)
    if a.json:
        with open(a.json, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
