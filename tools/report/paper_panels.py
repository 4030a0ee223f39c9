"""The panels of the paper's Figs 12/14/16 for one run, shared by the simulator's and the rig's reports.

A run is a numpy structured array with, per EE i (from 1): sx/sy/sz{i} EE position (m), srx/sry/srz{i}
rotation vector (rad), tx/ty{i} target position (m), vx/vy/vz{i} and wx/wy/wz{i} velocities (m/s, rad/s),
w{i} velocity error, e{i} pose error norm; per joint j (from 1): q{j} (rad).
"""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def n_ees(log):
    return sum(1 for n in log.dtype.names if n.startswith("e") and n[1:].isdigit())


def n_joints(log):
    return sum(1 for n in log.dtype.names if n.startswith("q") and n[1:].isdigit())


def save(fig, out_dir, name):
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, name), dpi=90)
    plt.close(fig)
    return name


def plot_paper_panels(t, tlabel, log, title, out_dir, name):
    """EE paths, joint trajectories, EE position and attitude, their velocities, velocity and pose error."""
    fig, axes = plt.subplots(2, 4, figsize=(17, 7))
    a = axes.ravel()
    for i in range(1, n_ees(log) + 1):
        a[0].plot(log[f"sx{i}"] * 1e3, log[f"sy{i}"] * 1e3, label=f"EE{i}")
        a[0].plot(log[f"tx{i}"] * 1e3, log[f"ty{i}"] * 1e3, "k:", lw=0.8)
        for comp in "xyz":
            a[2].plot(t, log[f"s{comp}{i}"] * 1e3, label=f"EE{i} {comp}")
            a[3].plot(t, log[f"sr{comp}{i}"], label=f"EE{i} r{comp}")
        a[4].plot(t, np.sqrt(log[f"vx{i}"] ** 2 + log[f"vy{i}"] ** 2 + log[f"vz{i}"] ** 2) * 1e3, label=f"EE{i}")
        a[5].plot(t, np.sqrt(log[f"wx{i}"] ** 2 + log[f"wy{i}"] ** 2 + log[f"wz{i}"] ** 2), label=f"EE{i}")
        a[6].plot(t, log[f"w{i}"], label=f"EE{i}")
        a[7].semilogy(t, np.maximum(log[f"e{i}"], 1e-9), label=f"EE{i}")
    for j in range(1, n_joints(log) + 1):
        a[1].plot(t, log[f"q{j}"], lw=0.8)
    titles = ["(a) EE paths x-y (mm), targets dotted", "(b) joint trajectories (rad)", "(c) EE position (mm)",
              "(d) EE attitude, rotation vector (rad)", "(e) position velocity (mm/s)", "(f) attitude velocity (rad/s)",
              "(g) velocity error w_i", "(h) pose error |e_i|"]
    for ax, sub in zip(a, titles):
        ax.set_title(sub, fontsize=9)
        if ax is not a[0]:
            ax.set_xlabel(tlabel)
            ax.axvline(0, color="grey", lw=0.6)
    a[0].legend(fontsize=7)
    a[2].legend(fontsize=6, ncol=2)
    a[6].legend(fontsize=7)
    fig.suptitle(title)
    return save(fig, out_dir, name)
