#!/usr/bin/python3
"""Do gaits whose plan stays inside the walk's model hold better under disturbance? One row per gait.

usage: scripts/experiments/walk-model-check.py [GAIT.json ...] [--run DIR ...] [--trials N] [--seed S]
                                   [--build DIR] [--csv OUT] [--plot PNG]

For every gait (files, and the distinct gBest gaits of each run folder's history.jsonl, rebuilt
from its run_config.json) it reads how far the plan leaves the walk's model, from an undisturbed
trial (gaitswarm-agent trial --json):
  feasible      the vertical CoM keeps g + cdd_z > 0 (else the plan asks the ground to pull)
  plan_speed    the largest planned leg joint rate / the motor's max speed (above 1: saturated)
  outside       the fraction of walk cycles whose planned leg targets are out of reach or limits
  zmp_miss      the plan's worst |ZMP of the solved CoM - reference|, m
  flight        the fraction of walk cycles with neither foot loaded (measured)
and how it holds: N disturbed trials with seeds S.. (start heading +-3 deg, up to 0.3 s more
standing, GYR noise of 0.01 deg/s every cycle, one 10 ms jump of the walk clock), none of them
the seeds of the search (1000-1002): falls, mean and standard deviation of the speed. Each gait's
trials run on a fresh gaitswarm-sim (--sync, ground truth on). Prints the table and, for the gaits
split by each model measure, the fall rates on both sides.
"""
import argparse
import csv
import json
import os
import statistics as st
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'lib'))  # gs_agent, servers
import servers
import gs_formats

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DISTURB = ["--perturb-heading", "3", "--perturb-delay", "0.3", "--perturb-gyro-jitter", "0.01",
           "--perturb-clock-step", "0.01", "--settle", "1"]


def run_gaits(spec):
    """The distinct gBest gaits of a run folder (DIR, or DIR=CONFIG when it holds no
    run_config.json), rebuilt as gait dicts (base gait + named values)."""
    history_dir, _, config = spec.partition("=")
    cfg = json.load(open(config or os.path.join(history_dir, "run_config.json")))
    names = [p["name"] for p in cfg["parameters"]]
    base = dict(cfg.get("objective_config", {}).get("gait", {}))
    seen, out = set(), []
    for h in gs_formats.read_history(history_dir):
        pos = tuple(h.get("gbest_position") or ())
        if not pos or pos in seen:
            continue
        seen.add(pos)
        g = dict(base)
        g.update(dict(zip(names, pos)))
        out.append((f"{os.path.basename(os.path.normpath(history_dir))}@r{h['round']}", g))
    return out


def trials(agent, srv, gait_file, n, seed, extra):
    cmd = [agent, "trial", "--gait", gait_file, "--json", "--trials", str(n), "--log-level", "error",
           *srv.agent_flags(), *extra]
    if seed:
        cmd += ["--perturb-seed", str(seed)]
    out = subprocess.run(cmd, capture_output=True, text=True, timeout=60 + 30 * n, check=False)
    return [json.loads(l) for l in out.stdout.splitlines() if l.startswith("{")]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0], epilog=__doc__.split("\n", 2)[2],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("gaits", nargs="*")
    ap.add_argument("--run", action="append", default=[], help="a run folder (DIR or DIR=RUN_CONFIG): its distinct gBest gaits")
    ap.add_argument("--trials", type=int, default=10)
    ap.add_argument("--seed", type=int, default=7000)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--csv")
    ap.add_argument("--plot")
    a = ap.parse_args()
    agent = os.path.join(a.build, "agent", "gaitswarm-agent")
    todo = [(os.path.relpath(g, ROOT), g) for g in a.gaits]
    for d in a.run:
        todo += run_gaits(d)
    if not todo:
        sys.exit("walk-model-check: no gait given (files or --run DIR)")
    rows = []
    tmp = os.path.join(os.environ.get("TMPDIR", "/tmp"), f"gs-model-check-{os.getpid()}.json")
    try:
        for name, g in todo:
            path = g
            if isinstance(g, dict):
                json.dump(g, open(tmp, "w"))
                path = tmp
            srv = servers.start_sim(a.build, "free")
            try:
                plain = trials(agent, srv, path, 1, 0, ["--settle", "1"])
                dist = trials(agent, srv, path, a.trials, a.seed, DISTURB)
            finally:
                srv.stop()
            if not plain or len(dist) != a.trials:
                print(f"{name}: no result", file=sys.stderr)
                continue
            p = plain[0]
            sp = [r["speed"] for r in dist]
            row = {"gait": name, "speed_plain": p["speed"], "fell_plain": p["fell"], "feasible": p["feasible"],
                   "plan_speed": p["plan_speed"], "outside": p.get("plan_outside", 0.0),
                   "zmp_miss": p.get("plan_zmp_miss", 0.0), "flight": p["diagnostics"]["flight"],
                   "falls": sum(1 for r in dist if r["fell"]), "n": a.trials, "speed": st.mean(sp),
                   "speed_sd": st.stdev(sp) if len(sp) > 1 else 0.0}
            rows.append(row)
            print(f"{name}: plain {row['speed_plain']:.3f}{' FELL' if row['fell_plain'] else ''}  feasible "
                  f"{row['feasible']}  plan_speed {row['plan_speed']:.2f}  outside {row['outside']:.3f}  zmp_miss "
                  f"{1000 * row['zmp_miss']:.1f} mm  flight {row['flight']:.2f}  |  disturbed: falls {row['falls']}/{a.trials}"
                  f"  speed {row['speed']:.3f} sd {row['speed_sd']:.3f}", flush=True)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)

    def split(label, inside):
        ins = [r for r in rows if inside(r)]
        out = [r for r in rows if not inside(r)]
        rate = lambda rs: (sum(r["falls"] for r in rs) / sum(r["n"] for r in rs)) if rs else float("nan")
        spd = lambda rs: st.mean(r["speed"] for r in rs) if rs else float("nan")
        print(f"{label}: inside {len(ins)} gaits, falls {rate(ins):.2f}, speed {spd(ins):.3f}  |  outside "
              f"{len(out)} gaits, falls {rate(out):.2f}, speed {spd(out):.3f}")

    print()
    split("g + cdd_z > 0", lambda r: r["feasible"])
    split("plan_speed <= 1.5", lambda r: r["plan_speed"] <= 1.5)
    split("plan_speed <= 2.5", lambda r: r["plan_speed"] <= 2.5)
    split("targets within reach and limits", lambda r: r["outside"] == 0.0)
    split("zmp_miss <= 5 mm", lambda r: r["zmp_miss"] <= 0.005)
    split("flight <= 0.3", lambda r: r["flight"] <= 0.3)
    if a.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axs = plt.subplots(1, 3, figsize=(12, 3.8), sharey=True)
        fr = [r["falls"] / r["n"] for r in rows]
        for ax, key, label in zip(axs, ("plan_speed", "flight", "zmp_miss"),
                                  ("planned joint rate / motor max", "flight (neither foot loaded)", "planned ZMP miss, m")):
            c = ["tab:green" if r["feasible"] else "tab:red" for r in rows]
            ax.scatter([r[key] for r in rows], fr, c=c, s=18)
            ax.set_xlabel(label)
        axs[0].set_ylabel(f"falls in {a.trials} disturbed trials (share)")
        fig.suptitle("gaits inside / outside the walk's model (green: g + cdd_z > 0, red: not) against their falls")
        fig.tight_layout()
        fig.savefig(a.plot, dpi=110)


if __name__ == "__main__":
    main()
