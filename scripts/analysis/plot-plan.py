#!/usr/bin/python3
"""Draws the paper's Figs. 6-9 from a plan CSV written by `gaitswarm-agent plan`.

usage: scripts/analysis/plot-plan.py plan.csv [--out-dir DIR]

Writes <stem>-fig6-swing-z.png (swing foot height), <stem>-fig7-swing-x.png (swing foot x),
<stem>-fig8-com-z.png (vertical CoM), <stem>-fig9-com-zmp-x.png (CoM and ZMP in x) and
<stem>-top.png (top view: CoM, ZMP, footholds). Units: m and s, world frame.
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

NEEDED = ["t", "com_x", "com_y", "com_z", "zmp_ref_x", "zmp_ref_y", "zmp_x", "zmp_y",
          "lfoot_x", "lfoot_y", "lfoot_z", "rfoot_x", "rfoot_y", "rfoot_z"]


def read(path):
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        missing = [c for c in NEEDED if c not in (reader.fieldnames or [])]
        if missing:
            sys.exit(f"plot-plan: {path} lacks the columns {', '.join(missing)}")
        cols = {name: [] for name in reader.fieldnames}
        for row in reader:
            for name, value in row.items():
                cols[name].append(float(value))
    if not cols["t"]:
        sys.exit(f"plot-plan: {path} has no rows")
    return cols


def save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    print(path)


def main():
    ap = argparse.ArgumentParser(description="Draw the paper's Figs. 6-9 from a plan CSV.")
    ap.add_argument("csv", help="plan CSV from gaitswarm-agent plan")
    ap.add_argument("--out-dir", default=None, help="where to write the PNGs (default: next to the CSV)")
    args = ap.parse_args()
    c = read(args.csv)
    stem = os.path.splitext(os.path.basename(args.csv))[0]
    out = args.out_dir or os.path.dirname(os.path.abspath(args.csv))
    os.makedirs(out, exist_ok=True)
    t = c["t"]

    # Figs. 6-8: the swing feet in z and x, the vertical CoM, over time
    def over_time(series, ylabel, title, name):
        fig, ax = plt.subplots(figsize=(8, 3.5))
        for key, label, style in series:
            if key in c:
                ax.plot(t, c[key], label=label, **style)
        ax.set(xlabel="t (s)", ylabel=ylabel, title=title)
        ax.grid(True, alpha=0.3)
        ax.legend()
        save(fig, os.path.join(out, f"{stem}-{name}.png"))

    over_time([("lfoot_z", "left foot z", {}), ("rfoot_z", "right foot z", {})], "z (m)",
              "Fig. 6: swing foot trajectory in z", "fig6-swing-z")
    over_time([("lfoot_x", "left foot x", {}), ("rfoot_x", "right foot x", {})], "x (m)",
              "Fig. 7: swing foot trajectory in x", "fig7-swing-x")
    over_time([("com_z", "CoM z (pendulum, above ground)", {}), ("pelvis_z", "pelvis z", {"alpha": 0.7})], "z (m)",
              "Fig. 8: vertical CoM trajectory", "fig8-com-z")

    # Fig. 9: CoM and ZMP in x (and y below)
    fig, (ax, ay) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    ax.plot(t, c["zmp_ref_x"], label="ZMP reference x")
    ax.plot(t, c["zmp_x"], "--", label="ZMP of the solved CoM (Eq. 3)")
    ax.plot(t, c["com_x"], label="CoM x")
    ax.set(ylabel="x (m)", title="Fig. 9: CoM and ZMP trajectory in x")
    ax.grid(True, alpha=0.3)
    ax.legend()
    ay.plot(t, c["zmp_ref_y"], label="ZMP reference y")
    ay.plot(t, c["zmp_y"], "--", label="ZMP of the solved CoM (Eq. 4)")
    ay.plot(t, c["com_y"], label="CoM y")
    ay.set(xlabel="t (s)", ylabel="y (m)")
    ay.grid(True, alpha=0.3)
    ay.legend()
    save(fig, os.path.join(out, f"{stem}-fig9-com-zmp-x.png"))

    # top view
    fig, ax = plt.subplots(figsize=(8, 5))
    ax.plot(c["zmp_ref_x"], c["zmp_ref_y"], label="ZMP reference")
    ax.plot(c["com_x"], c["com_y"], label="CoM")
    ax.plot(c["lfoot_x"], c["lfoot_y"], ".", ms=2, label="left sole centre")
    ax.plot(c["rfoot_x"], c["rfoot_y"], ".", ms=2, label="right sole centre")
    ax.set(xlabel="x (m)", ylabel="y (m)", title="Top view")
    ax.axis("equal")
    ax.grid(True, alpha=0.3)
    ax.legend()
    save(fig, os.path.join(out, f"{stem}-top.png"))


if __name__ == "__main__":
    main()
