#!/usr/bin/python3
"""Does the walk forget a small difference? A trial with and without one nudge, compared cycle by cycle.

usage: scripts/walk-divergence.py [--gait FILE] [--nudge KIND:SIZE@T ...] [--duration S]
                                  [--times T1,T2,...] [--clock exact|float32] [--build DIR] [--agent EXE]
                                  [--plot PNG] [--json]

For each --nudge (default: command:1e-12@2, gyro:0.01deg@2, command:1e-6@2) it runs the gait's
trial twice on a fresh gaitswarm-sim (--sync, ground truth on; the server is deterministic, so the
two runs differ by the nudge alone), both with --trace, and prints the largest difference of the
leg joints' measured angles (and of the targets sent) in windows after the nudge, the cycle from
which the two walks are identical again (if they become so), and both walks' speed and F. A walk
that forgets the nudge ends within the perception's resolution (0.01 deg of HJ); one that grows it
parts into another walk. --clock float32 runs the server with rcssserver3d's float clock, origin
1366.57 s, as the recording tests/data/gaitswarm_fast_walk_rcss073.jsonl.
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

import servers

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
WINDOWS = [(0.0, 0.5), (0.5, 1.0), (1.0, 2.0), (2.0, 4.0), (4.0, 8.0)]


def run(agent, build, gait, duration, clock, nudge, trace):
    srv = servers.start_sim(build, "free", clock=clock, clock_origin="1366.57" if clock == "float32" else "0")
    try:
        cmd = [agent, "trial", "--gait", gait, "--json", "--duration", str(duration), "--trace", trace,
               "--log-level", "warn", *srv.agent_flags()]
        if nudge:
            cmd += ["--nudge", nudge]
        out = subprocess.run(cmd, capture_output=True, text=True, timeout=120 + duration * 5, check=False)
    finally:
        srv.stop()
    rows = [json.loads(l) for l in out.stdout.splitlines() if l.startswith("{")]
    if not rows:
        sys.exit(f"walk-divergence: the agent gave no result: {out.stderr.strip()[-1000:]}")
    with open(trace) as f:
        return rows[-1], list(csv.DictReader(f))


def compare(base, other, at):
    """Per cycle after `at`: the largest |difference| of the measured leg angles and of the targets, rad."""
    n = min(len(base), len(other))
    cols_m = [c for c in base[0] if c.startswith("measured_")]
    cols_t = [c for c in base[0] if c.startswith("target_")]
    out = []
    for i in range(n):
        t = float(base[i]["t"])
        if t < at - 1e-9:
            continue
        dm = max(abs(float(base[i][c]) - float(other[i][c])) for c in cols_m)
        dt = max(abs(float(base[i][c]) - float(other[i][c])) for c in cols_t)
        out.append((t - at, dm, dt))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0], epilog=__doc__.split("\n", 2)[2],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--gait", default=os.path.join(ROOT, "configs", "gaits", "forward_fast.json"))
    ap.add_argument("--nudge", action="append", help="KIND:SIZE@T as gaitswarm-agent trial --nudge (repeatable)")
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--clock", choices=("exact", "float32"), default="exact")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--agent")
    ap.add_argument("--plot", help="draw the difference against time to this PNG")
    ap.add_argument("--json", action="store_true", help="one JSON line per nudge instead of the table")
    ap.add_argument("--times", help="comma-separated walk times: each --nudge KIND:SIZE (no @T) at each of them, "
                                    "and a summary per nudge: in how many the walk parted into another one")
    a = ap.parse_args()
    agent = a.agent or os.path.join(a.build, "agent", "gaitswarm-agent")
    nudges = a.nudge or ["command:1e-12@2", "gyro:0.01deg@2", "command:1e-6@2"]
    if a.times:
        times = [float(t) for t in a.times.split(",") if t]
        nudges = [f"{n.split('@')[0]}@{t:g}" for n in nudges for t in times]
    deg = 180.0 / math.pi
    with tempfile.TemporaryDirectory() as tmp:
        base_r, base_tr = run(agent, a.build, a.gait, a.duration, a.clock, None, os.path.join(tmp, "base.csv"))
        curves, rows_out = [], []
        for k, nd in enumerate(nudges):
            at = float(nd.split("@")[1])
            r, tr = run(agent, a.build, a.gait, a.duration, a.clock, nd, os.path.join(tmp, f"n{k}.csv"))
            d = compare(base_tr, tr, at)
            rejoin = None  # from this cycle on both walks are identical again
            for i in range(len(d)):
                if all(x[1] == 0.0 and x[2] == 0.0 for x in d[i:]):
                    rejoin = d[i][0]
                    break
            win = {}
            for lo, hi in WINDOWS:
                vals = [x[1] for x in d if lo <= x[0] < hi]
                win[f"{lo:g}-{hi:g}s"] = max(vals) * deg if vals else None
            row = {"nudge": nd, "clock": a.clock, "max_measured_deg": win,
                   "end_measured_deg": d[-1][1] * deg if d else None, "end_target_deg": d[-1][2] * deg if d else None,
                   "identical_again_after_s": rejoin, "speed": [base_r["speed"], r["speed"]],
                   "fell": [base_r["fell"], r["fell"]], "F": [base_r["F"], r["F"]]}
            curves.append((nd, d))
            # another walk: it fell where the plain one did not, its speed moved by more than 1 %, or
            # its legs ended more than 1 deg away from the plain walk's
            row["parted"] = bool((r["fell"] and not base_r["fell"]) or abs(r["speed"] - base_r["speed"]) > 0.01 * base_r["speed"]
                                 or (row["end_measured_deg"] or 0.0) > 1.0)
            rows_out.append(row)
            if a.json:
                print(json.dumps(row))
            else:
                w = "  ".join(f"{key} {v:.2e}" if v is not None else f"{key} -" for key, v in win.items())
                print(f"{nd}: largest leg-angle difference (deg) {w}; at the end {row['end_measured_deg']:.2e}; "
                      f"identical again after {'never' if rejoin is None else f'{rejoin:.2f} s'}; "
                      f"speed {base_r['speed']:.4f} vs {r['speed']:.4f} m/s, F {base_r['F']:.4f} vs {r['F']:.4f}"
                      + ("  (nudged walk FELL)" if r["fell"] and not base_r["fell"] else ""))
    if a.times:
        print()
        for kind in dict.fromkeys(r["nudge"].split("@")[0] for r in rows_out):
            rs = [r for r in rows_out if r["nudge"].split("@")[0] == kind]
            falls = sum(1 for r in rs if r["fell"][1] and not r["fell"][0])
            dv = [abs(r["speed"][1] - r["speed"][0]) for r in rs]
            print(f"{kind}: parted into another walk in {sum(r['parted'] for r in rs)} of {len(rs)} "
                  f"(fell {falls}); speed change mean {sum(dv) / len(dv):.4f}, worst {max(dv):.4f} m/s")
    if a.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(7, 4))
        for nd, d in curves:
            ax.semilogy([x[0] for x in d], [max(x[1] * deg, 1e-16) for x in d], label=nd)
        ax.axhline(0.01, color="grey", ls=":", label="HJ resolution 0.01 deg")
        ax.set_xlabel("time after the nudge, s")
        ax.set_ylabel("largest leg-angle difference, deg")
        ax.set_title(f"{os.path.basename(a.gait)}: nudged walk against the plain one ({a.clock} clock)")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(a.plot, dpi=110)


if __name__ == "__main__":
    main()
