#!/usr/bin/python3
"""The spread of F over repeated evaluations of one gait (trial noise).

usage: scripts/experiments/walk-spread.py GAIT.json [--trials N] [--evaluations E] [--repeats R] [--seed S]
                              [--port P --monitor-port M] [--trial-args "..."]

Needs a running gaitswarm-sim --sync --sense-mypos. Prints three lines:
  - N unperturbed trials in a row (what is left is the simulator's and the start's own noise),
  - N perturbed trials (seeds S..S+N-1: start heading, start delay, as the objective draws them),
  - E evaluations as the optimizer makes them: each the mean F of R perturbed trials, every
    evaluation with its own seeds (S + 100 + 10 e ...).
Each line gives the mean, the standard deviation and the range of F, the mean speed and the falls.
"""
import argparse
import os
import statistics as st
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'lib'))  # gs_agent, servers
from gs_agent import trial_rows


def trials(args, agent, n, seed):
    return trial_rows(agent, args.gait, args.port, args.monitor_port, "walk-spread", trials=n, seed=seed,
                      extra=args.trial_args.split(), expect=n)


def line(name, F, v, falls, n):
    print(f"{name}: n {n}  F mean {st.mean(F):.3f} sd {st.pstdev(F):.3f} range [{min(F):.3f}, {max(F):.3f}]  "
          f"speed mean {st.mean(v):.3f} sd {st.pstdev(v):.4f}  falls {falls}/{n}")
    sys.stdout.flush()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("gait", help="a gait file (a best.json works)")
    ap.add_argument("--trials", type=int, default=10, help="trials of the first two lines (default 10)")
    ap.add_argument("--evaluations", type=int, default=5, help="evaluations of the third line (default 5)")
    ap.add_argument("--repeats", type=int, default=2, help="trials per evaluation (default 2, as walk_fast.json)")
    ap.add_argument("--seed", type=int, default=501)
    ap.add_argument("--port", type=int, default=3100)
    ap.add_argument("--monitor-port", type=int, default=3200)
    ap.add_argument("--trial-args", default="", help="more gaitswarm-agent trial flags, e.g. \"--settle 1\"")
    ap.add_argument("--build", default=os.environ.get("BUILD_DIR", "build"))
    args = ap.parse_args()
    if args.trials < 1 or args.evaluations < 1 or args.repeats < 1:
        sys.exit("walk-spread: --trials, --evaluations and --repeats must be >= 1")
    agent = os.path.join(args.build, "agent", "gaitswarm-agent")

    r = trials(args, agent, args.trials, 0)
    line("unperturbed, in a row", [x["F"] for x in r], [x["speed"] for x in r], sum(x["fell"] for x in r), len(r))
    r = trials(args, agent, args.trials, args.seed)
    line(f"perturbed (seeds {args.seed}..{args.seed + args.trials - 1})", [x["F"] for x in r], [x["speed"] for x in r],
         sum(x["fell"] for x in r), len(r))
    F, v, falls = [], [], 0
    for e in range(args.evaluations):
        r = trials(args, agent, args.repeats, args.seed + 100 + 10 * e)
        F.append(st.mean(x["F"] for x in r))
        v.append(st.mean(x["speed"] for x in r))
        falls += sum(x["fell"] for x in r)
    line(f"evaluations (mean F of {args.repeats} perturbed trials)", F, v, falls, args.evaluations)


if __name__ == "__main__":
    main()
