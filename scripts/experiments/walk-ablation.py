#!/usr/bin/python3
"""Ablation of a walk: the gait as it is, then with one addition at a time turned back to its
neutral value, each scored on the same seeded perturbed trials.

usage: scripts/experiments/walk-ablation.py GAIT.json [--trials N] [--seed S] [--port P --monitor-port M]
                                [--trial-args "..."] [--markdown]

Needs a running gaitswarm-sim --sync --sense-mypos (one agent connection is used per variant).
Each variant runs `gaitswarm-agent trial --trials N --perturb-seed S` (trial i: seed S + i, the
same draws for every variant) and the table gives the mean and lowest speed, the falls, the mean
and spread of F, the joint tracking error and the torso's pitch and roll.
"""
import argparse
import json
import os
import statistics
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'lib'))  # gs_agent, servers
from gs_agent import trial_rows

# each addition and the values that turn it off (the walk without it)
ADDITIONS = [
    ("latency compensation (lead, predict)", {"lead": 0.02, "predict": 0.0}),
    ("vertical CoM motion (a1..a4)", {"a1": 0.0, "a2": 0.0, "a3": 0.0, "a4": 0.0}),
    ("ramped swing profile", {"swing_ramp": 0.0}),
    ("torso attitude feedback (ankles, hips)",
     {"k_ankle_pitch": 0.0, "k_ankle_pitch_rate": 0.0, "k_hip_pitch": 0.0, "k_ankle_roll": 0.0,
      "k_ankle_roll_rate": 0.0, "k_hip_roll": 0.0}),
    ("CoM feedback", {"k_com": 0.0}),
    ("arm posture (down) and swing", {"arm_pitch": 0.0, "arm_swing": 0.0}),
    ("torso lean", {"torso_pitch": 0.0}),
    ("joint gain (kp back to 20 1/s)", {"kp": 20.0}),
    ("short start (the default start: hold 0.5 s, shift 0.3 s, no ramp)",
     {"start_hold": 0.5, "start_shift": 0.3, "ramp_steps": 0.0}),
]


def run(agent, gait, args):
    return trial_rows(agent, gait, args.port, args.monitor_port, "walk-ablation", trials=args.trials, seed=args.seed,
                      extra=args.trial_args.split())


def summary(rows):
    F = [r["F"] for r in rows]
    v = [r["speed"] for r in rows]
    d = [r["diagnostics"] for r in rows]
    return {
        "speed": statistics.mean(v), "speed_min": min(v), "falls": sum(r["fell"] for r in rows), "n": len(rows),
        "F": statistics.mean(F), "F_sd": statistics.pstdev(F),
        "track": statistics.mean(x["tracking_rms_deg"] for x in d),
        "pitch": statistics.mean(x["pitch_rms_deg"] for x in d), "roll": statistics.mean(x["roll_rms_deg"] for x in d),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("gait", help="a gait file (a best.json works)")
    ap.add_argument("--trials", type=int, default=5)
    ap.add_argument("--seed", type=int, default=101)
    ap.add_argument("--port", type=int, default=3100)
    ap.add_argument("--monitor-port", type=int, default=3200)
    ap.add_argument("--trial-args", default="", help="more gaitswarm-agent trial flags, e.g. \"--settle 1\"")
    ap.add_argument("--build", default=os.environ.get("BUILD_DIR", "build"))
    ap.add_argument("--markdown", action="store_true", help="print a Markdown table")
    args = ap.parse_args()
    agent = os.path.join(args.build, "agent", "gaitswarm-agent")
    with open(args.gait) as f:
        j = json.load(f)
    gait = j["gait"] if isinstance(j, dict) and isinstance(j.get("gait"), dict) else j

    variants = [("the gait", {})]
    for name, off in ADDITIONS:
        # an addition the gait does not use is left out
        if any(abs(gait.get(k, v) - v) > 1e-12 for k, v in off.items()):
            variants.append(("without " + name, off))
    if args.markdown:
        print("| variant | speed m/s (lowest) | falls | F (sd) | tracking deg | pitch deg | roll deg |")
        print("|---|---|---|---|---|---|---|")
    for name, off in variants:
        g = dict(gait)
        g.update(off)
        s = summary(run(agent, g, args))
        if args.markdown:
            print(f"| {name} | {s['speed']:.3f} ({s['speed_min']:.3f}) | {s['falls']}/{s['n']} | {s['F']:.2f} ({s['F_sd']:.2f}) "
                  f"| {s['track']:.1f} | {s['pitch']:.1f} | {s['roll']:.1f} |")
        else:
            print(f"{name:48s} speed {s['speed']:.3f} (lowest {s['speed_min']:.3f})  falls {s['falls']}/{s['n']}  "
                  f"F {s['F']:.2f} (sd {s['F_sd']:.2f})  tracking {s['track']:.1f} deg  pitch {s['pitch']:.1f}  roll {s['roll']:.1f}")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
