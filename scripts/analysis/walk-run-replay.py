#!/usr/bin/python3
"""Replays the best gait of a walk run round by round: when did the run's best walk reach a speed?

usage: scripts/analysis/walk-run-replay.py RUN_DIR [--target 0.74] [--every N] [--port P --monitor-port M]
                                  [--trial-args "..."] [--markdown]

Reads RUN_DIR/best.json (the gait the run ended with: names of the searched parameters and every
other parameter's value) and RUN_DIR/history.jsonl (the gBest position after every round). For
each round where the gBest changed (and every N-th round), it builds that round's gBest gait and
walks one unperturbed trial (`gaitswarm-agent trial`, 10 s by default) on a running
gaitswarm-sim --sync --sense-mypos. Prints round, evaluations, the run's wall seconds, the run's F
and the replayed speed, and at the end the first round whose replayed gait walks >= --target m/s
without falling.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'lib'))  # gs_agent, servers
from gs_agent import trial_rows
import gs_formats


def replay(args, agent, gait):
    return trial_rows(agent, gait, args.port, args.monitor_port, "walk-run-replay", extra=args.trial_args.split())[-1]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", help="a run folder (best.json, history.jsonl)")
    ap.add_argument("--target", type=float, default=0.74, help="speed to report the first round of, m/s")
    ap.add_argument("--every", type=int, default=0, help="also replay every N-th round (0: only improvements)")
    ap.add_argument("--port", type=int, default=3100)
    ap.add_argument("--monitor-port", type=int, default=3200)
    ap.add_argument("--trial-args", default="", help="more gaitswarm-agent trial flags")
    ap.add_argument("--build", default=os.environ.get("BUILD_DIR", "build"))
    ap.add_argument("--markdown", action="store_true", help="print a Markdown table")
    args = ap.parse_args()
    agent = os.path.join(args.build, "agent", "gaitswarm-agent")
    try:
        best = gs_formats.read_best(args.run)
        history = gs_formats.read_history(args.run)
    except (OSError, ValueError) as e:
        sys.exit(f"walk-run-replay: {e}")
    if not isinstance(best.get("gait"), dict) or not isinstance(best.get("names"), list):
        sys.exit("walk-run-replay: best.json has no 'gait' and 'names' (not a walk run?)")
    names = best["names"]
    if not history:
        sys.exit("walk-run-replay: history.jsonl is empty")

    if args.markdown:
        print("| round | evaluations | wall s | run's F | replayed speed m/s | fell |")
        print("|---|---|---|---|---|---|")
    first = None
    last_position = None
    for i, h in enumerate(history):
        pos = h["gbest_position"]
        changed = pos != last_position
        last_position = pos
        if not (changed or (args.every and i % args.every == 0) or i == len(history) - 1):
            continue
        if len(pos) != len(names):
            sys.exit(f"walk-run-replay: round {h.get('round')} has {len(pos)} coordinates, best.json names {len(names)}")
        gait = dict(best["gait"])
        gait.update(dict(zip(names, pos)))
        r = replay(args, agent, gait)
        secs = h.get("seconds", float("nan"))
        F = h["gbest_fitness"] if h["gbest_fitness"] is not None else float("nan")
        if args.markdown:
            print(f"| {h.get('round', i + 1)} | {h['evaluations']} | {secs:.0f} | {F:.3f} | {r['speed']:.3f} | {r['fell']} |")
        else:
            print(f"round {h.get('round', i + 1):4d}  evaluations {h['evaluations']:5d}  wall {secs:6.0f} s  F {F:7.3f}  "
                  f"replayed speed {r['speed']:.3f} m/s  fell {r['fell']}")
        sys.stdout.flush()
        if first is None and not r["fell"] and r["speed"] >= args.target:
            first = (h.get("round", i + 1), h["evaluations"], secs, r["speed"])
    if first:
        print(f"first round at >= {args.target} m/s: round {first[0]}, {first[1]} evaluations, {first[2]:.0f} s "
              f"into the run ({first[3]:.3f} m/s)")
    else:
        print(f"no round's best walks >= {args.target} m/s")


if __name__ == "__main__":
    main()
