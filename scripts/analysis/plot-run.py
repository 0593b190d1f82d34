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
stage begins). A run with a validation stage (DIR/validation.jsonl, scripts/lib/validate.py) also
gets DIR/validation.png: each candidate's speed in its validation trials against its speed in the
search, its falls and both F, the one chosen (DIR/validated.json) marked.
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
    validation = os.path.join(args.dir, "validation.jsonl")
    if os.path.exists(validation) and not args.out:
        print(plot_validation(args.dir, validation))


def plot_validation(run, path):
    """DIR/validation.png: per candidate, its speed in the validation trials (bar) beside its speed
    in the search (tick), its falls and both F; the chosen one marked."""
    import json
    with open(path) as f:
        rows = sorted((json.loads(l) for l in f if l.strip()), key=lambda r: r["candidate"])
    chosen = None
    vpath = os.path.join(run, "validated.json")
    if os.path.exists(vpath):
        with open(vpath) as f:
            chosen = json.load(f).get("validation", {}).get("candidate")
    fig, ax = plt.subplots(figsize=(8, 0.6 + 0.32 * len(rows)))
    ys = list(range(len(rows)))[::-1]
    worst = max(1, max(r["falls"] for r in rows))
    for y, r in zip(ys, rows):
        share = r["falls"] / worst
        color = "tab:green" if r["falls"] == 0 else (0.85, 0.55 - 0.35 * share, 0.2 - 0.15 * share)
        ax.barh(y, r["speed"], color=color, height=0.7, edgecolor="k" if r["candidate"] == chosen else "none",
                lw=1.5)
        if isinstance(r["search"].get("speed"), (int, float)):
            ax.plot([r["search"]["speed"]] * 2, [y - 0.35, y + 0.35], color="k", lw=1.5)
        mark = "  <- validated.json" if r["candidate"] == chosen else ""
        ax.text(0.01, y, f"F {r['F']:.2f} (search {r['search']['F']:.2f}), {r['falls']}/{r['trials']} fell{mark}",
                va="center", fontsize=7, transform=ax.get_yaxis_transform(), color="white" if r["speed"] > 0.2 else "k")
    labels = []
    for r in rows:
        sr = r["search"]
        where = (f"stage {sr['stage']}" + (f" start {sr['start']}" if sr.get("start") else "")) if sr.get("stage") else "search"
        labels.append(f"{r['candidate']}: {where}, round {sr.get('round')}")
    ax.set_yticks(ys)
    ax.set_yticklabels(labels, fontsize=7)
    speeds = [r["speed"] for r in rows] + [r["search"]["speed"] for r in rows if isinstance(r["search"].get("speed"), (int, float))]
    ax.set_xlim(0, max(speeds) * 1.05)
    t = rows[0]
    ax.set_xlabel(f"speed, m/s: bar = mean of {t['trials']} trials on new seeds ({t['start']} start), "
                  "tick = in the search's trials")
    ax.set_title(f"{os.path.basename(os.path.normpath(run))}: the run's best gaits walked again "
                 "(green: none fell)", fontsize=10)
    ax.grid(alpha=0.3, axis="x")
    fig.tight_layout()
    out = os.path.join(run, "validation.png")
    fig.savefig(out, dpi=120)
    return out


if __name__ == "__main__":
    main()
