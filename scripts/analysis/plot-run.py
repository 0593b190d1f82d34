#!/usr/bin/python3
"""Draws the convergence plot of a gaitswarm run (the gait paper's Fig. 4) from DIR/history.jsonl.

usage: scripts/analysis/plot-run.py DIR [--out FILE.png] [--log]

One line per swarm (its lBest at each report round) and the gBest, against the number of
evaluations, in the objective's own sense as each history line names it ("quantity", "sense"):
a walk's fitness F, maximised (higher is better), or a benchmark's f, minimised (with --log on a
log scale). Older versions of the history are converted as they are read (scripts/lib/gs_formats.py:
version 1 held a walk's -F); a newer one is refused, naming its version. Writes DIR/convergence.png
unless --out says otherwise. A run of scripts/run.sh's refine stage (lines with "stage") gets a
dotted line where the second stage starts (and a dashed one where each later start of its first
stage begins).
Uses Debian's matplotlib (/usr/bin/python3).
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "lib"))
import gs_formats  # noqa: E402  (scripts/lib: the run files' versions)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir", help="the run's output folder (with history.jsonl)")
    ap.add_argument("--out", help="the PNG to write (default DIR/convergence.png)")
    ap.add_argument("--log", action="store_true", help="log scale for the fitness (benchmarks)")
    args = ap.parse_args()

    path = os.path.join(args.dir, "history.jsonl")
    try:
        rows = gs_formats.read_history(path)
    except OSError as e:
        sys.exit(f"plot-run: cannot read {path}: {e}")
    except ValueError as e:  # gs_formats.FormatError too: it names the line, its version and what is read
        sys.exit(f"plot-run: {e}")
    if not rows:
        sys.exit(f"plot-run: {path} has no rounds")

    # the values in the sense the lines name (today's version: the objective's own)
    quantity, maximised = rows[0]["quantity"], rows[0]["sense"] == "maximised"
    evals = [r["evaluations"] for r in rows]
    n = len(rows[0]["lbest_fitness"])
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for s in range(n):
        xs, ys = [], []
        for r in rows:
            v = r["lbest_fitness"][s]
            if v is not None:
                xs.append(r["evaluations"])
                ys.append(v)
        ax.plot(xs, ys, lw=1, alpha=0.7, label=f"swarm {s} lBest")
    ax.plot(evals, [r["gbest_fitness"] for r in rows], "k-", lw=2, label="gBest")
    # a run of scripts/run.sh's refine stage: where the second stage's fresh particles start
    second = next((r for r in rows if r.get("stage") == 2), None)
    if second is not None:
        ax.axvline(second["evaluations"], color="tab:gray", ls=":", lw=1.2, label="refine stage starts")
    # a first stage of several starts (refine.starts): where each later start's search begins
    starts = [r for before, r in zip(rows, rows[1:]) if r.get("start", 1) > 1 and before.get("start") != r.get("start")]
    for k, r in enumerate(starts):
        ax.axvline(r["evaluations"], color="tab:olive", ls="--", lw=1.0, label="next start" if k == 0 else None)
    ax.set_xlabel("evaluations")
    sense = "maximised" if maximised else "minimised"
    ax.set_ylabel(f"walk fitness F ({sense})" if quantity == "F" else f"{quantity} ({sense})")
    # a walk's gBest speed (history version 3 with gbest_speed), on an axis of its own
    speeds = [(r["evaluations"], r.get("gbest_speed")) for r in rows]
    speeds = [(e, v) for e, v in speeds if isinstance(v, (int, float))]
    if speeds:
        sx = ax.twinx()
        sx.plot([e for e, _ in speeds], [v for _, v in speeds], "--", color="tab:green", lw=1.2,
                label="gBest speed")
        sx.set_ylabel("gBest speed in its trials, m/s", color="tab:green")
        sx.tick_params(axis="y", colors="tab:green")
    if args.log and not maximised:
        ax.set_yscale("log")
    ax.set_title(f"{os.path.basename(os.path.normpath(args.dir))}: {rows[-1]['round']} rounds, "
                 f"{rows[-1]['evaluations']} evaluations, {rows[-1]['seconds']:.0f} s")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    out = args.out or os.path.join(args.dir, "convergence.png")
    fig.savefig(out, dpi=120)
    print(out)


if __name__ == "__main__":
    main()
