#!/usr/bin/python3
"""The paper's three experiments (scripts/experiments/experiment.sh is the entry point; see its --help).

usage: scripts/experiments/experiment.py N [--quick] [--out DIR] [--build DIR]

Reads configs/exp/expN.json, runs the optimisations with scripts/run.sh (the project's own cluster:
one gaitswarm-sim, the master, a swap per swarm, a particle client per particle), replays the
best gaits on a gaitswarm-sim of its own (gaitswarm-agent trial, goto, plan), and writes into
the output folder: runs/<arm>-s<seed>/ (history.jsonl, best.json, run_config.json, the master's
log gzipped), table*.json/.csv/.md and fig*.png.
"""
import argparse
import copy
import csv
import gzip
import json
import math
import os
import shutil
import re
import signal
import subprocess
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

TRIAL_LINE = re.compile(r"trial (\d+) as robot .*?: F ([-+0-9.eE]+|nan|-?inf), speed ([-+0-9.eE]+) m/s")
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PAPER_SPEEDS = {"pso": 0.56, "pclpso": 0.65, "constant": 0.65, "variable": 0.74}
EXPERIMENTS = ("1", "1b", "2", "3")
PAPER_TABLE2 = {"a0": 0.1954, "a1": 0.0831, "a2": -8.7899, "a3": 98.7102, "a4": -293.648,
                "Ds": 0.141, "Hsw": 0.083, "Ts": 0.168, "Td": 0.016}


def say(msg):
    print(f"experiment: {msg}", flush=True)


def read_json(path):
    with open(path) as f:
        return json.load(f)


def write_json(path, obj):
    with open(path, "w") as f:
        json.dump(obj, f, indent=2)
        f.write("\n")


def read_history(run_dir):
    rows = []
    with open(os.path.join(run_dir, "history.jsonl")) as f:
        for line in f:
            line = line.strip()
            if line:
                rows.append(json.loads(line))
    return rows


def write_table(out, stem, rows, columns, title, note=""):
    """rows as JSON, CSV and a Markdown table (columns: [(key, heading)])."""
    write_json(os.path.join(out, stem + ".json"), rows)
    with open(os.path.join(out, stem + ".csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow([k for k, _ in columns])
        for r in rows:
            w.writerow([r.get(k, "") for k, _ in columns])

    def fmt(v):
        if v is None or v == "":
            return "-"
        if isinstance(v, float):
            return f"{v:.4g}" if abs(v) < 1000 else f"{v:.1f}"
        return str(v)
    lines = [f"### {title}", ""]
    if note:
        lines += [note, ""]
    lines.append("| " + " | ".join(h for _, h in columns) + " |")
    lines.append("|" + "---|" * len(columns))
    for r in rows:
        lines.append("| " + " | ".join(fmt(r.get(k)) for k, _ in columns) + " |")
    with open(os.path.join(out, stem + ".md"), "w") as f:
        f.write("\n".join(lines) + "\n")


# ---- the cluster: one optimisation through scripts/run.sh ---------------------------------------

def walk_config(exp_cfg, cfg_path):
    """The run config an experiment's arms build on, with the parameters named in the experiment's
    "drop" list taken out of the search (they keep the base gait's value)."""
    path = os.path.normpath(os.path.join(os.path.dirname(cfg_path), exp_cfg["walk"]))
    walk = read_json(path)
    drop = set(exp_cfg.get("drop", []))
    unknown = drop - {p["name"] for p in walk["parameters"]}
    if unknown:
        sys.exit(f"experiment: {cfg_path}: \"drop\" names {sorted(unknown)}, which {path} does not optimize")
    walk["parameters"] = [p for p in walk["parameters"] if p["name"] not in drop]
    return path, walk


def run_optimisation(name, config, out_dir, build):
    """Runs one optimisation; returns its folder. A folder with a finished history is kept."""
    os.makedirs(out_dir, exist_ok=True)
    cfg_file = os.path.join(out_dir, "run_config.json")
    if os.path.exists(os.path.join(out_dir, "best.json")) and os.path.exists(os.path.join(out_dir, "history.jsonl")):
        hist = read_history(out_dir)
        # finished: the run cleaned up after itself (trials.jsonl written, no checkpoint left)
        finished = os.path.exists(os.path.join(out_dir, "trials.jsonl")) and not os.path.exists(
            os.path.join(out_dir, "checkpoint.json"))
        if finished and hist and hist[-1].get("round", 0) >= 1 and os.path.exists(cfg_file) and read_json(cfg_file) == config:
            say(f"{name}: already done in {out_dir} (delete it to run again)")
            return out_dir
    for f in ("history.jsonl", "best.json", "checkpoint.json"):
        if os.path.exists(os.path.join(out_dir, f)):
            os.remove(os.path.join(out_dir, f))
    write_json(cfg_file, config)
    say(f"{name}: {config['algorithm']} {config['swarms']} x {config['particles']} particles, "
        f"{config['iterations']} iterations, seed {config['seed']} -> {out_dir}")
    t0 = time.time()
    env = dict(os.environ, BUILD_DIR=build)
    proc = subprocess.Popen([os.path.join(ROOT, "scripts", "run.sh"), "--config", cfg_file, "--out", out_dir],
                            cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    log_lines = []
    # progress: the master's round lines as they come
    for line in proc.stdout:
        log_lines.append(line.rstrip("\n"))
        if " round " in line and "gbest" in line.lower():
            print(f"  {name}: {line.rstrip().split('] ')[-1][:160]}", flush=True)
    proc.wait()
    if proc.returncode != 0:
        print("\n".join(log_lines[-30:]), file=sys.stderr)
        sys.exit(f"experiment: {name} failed (scripts/run.sh exit {proc.returncode}); logs in {out_dir}/logs")
    # keep the history, best gait and config, every trial's F from the clients' logs (trials.jsonl,
    # in time order), the master's log gzipped; drop the rest
    logs = os.path.join(out_dir, "logs")
    if os.path.isdir(logs):
        trials = []
        for f in sorted(os.listdir(logs)):
            m = re.match(r"client-(\d+)-(\d+)\.log$", f)
            if not m:
                continue
            for line in open(os.path.join(logs, f), errors="replace"):
                t = TRIAL_LINE.search(line)
                if t:
                    trials.append({"time": line[:23], "swarm": int(m.group(1)), "client": int(m.group(2)),
                                   "trial": int(t.group(1)), "F": float(t.group(2)), "speed": float(t.group(3)),
                                   "fell": line.rstrip().endswith("fell")})
        trials.sort(key=lambda x: (x["time"], x["swarm"], x["client"]))
        with open(os.path.join(out_dir, "trials.jsonl"), "w") as tf:
            for x in trials:
                tf.write(json.dumps(x) + "\n")
        master_log = os.path.join(logs, "master.log")
        if os.path.exists(master_log):
            with open(master_log, "rb") as src, gzip.open(os.path.join(out_dir, "master.log.gz"), "wb") as dst:
                shutil.copyfileobj(src, dst)
        shutil.rmtree(logs)
    for f in ("checkpoint.json", "convergence.png"):
        if os.path.exists(os.path.join(out_dir, f)):
            os.remove(os.path.join(out_dir, f))
    hist = read_history(out_dir)
    say(f"{name}: done in {time.time() - t0:.0f} s: {hist[-1]['evaluations']} evaluations, "
        f"gBest F {hist[-1]['gbest_fitness']:.4f}")
    return out_dir


# the run config keys of CLPSO and PSO only (a run config refuses them with pagmo's algorithms)
CLPSO_KEYS = ("variant", "c1", "c2", "w0", "w1", "refresh_gap", "vmax_fraction", "adopt_migrant")


def arm_config(walk, overrides, seed, iterations):
    c = copy.deepcopy(walk)
    c.pop("comment", None)
    c.update(copy.deepcopy(overrides))
    if c.get("algorithm", "clpso") not in ("clpso", "pso"):
        for k in CLPSO_KEYS:
            c.pop(k, None)
    c["seed"] = seed
    c["iterations"] = iterations
    # equal budgets: the iterations alone end a run (the walk config's own wall-clock stop, if any, is dropped)
    c["stop"] = {"target_fitness": None, "wall_seconds": None}
    return c


# ---- a simulator of our own for replays ---------------------------------------------------------

class Sim:
    def __init__(self, build, workdir):
        self.port_file = os.path.join(workdir, "replay-sim.port")
        if os.path.exists(self.port_file):
            os.remove(self.port_file)
        self.log = open(os.path.join(workdir, "replay-sim.log"), "w")
        self.proc = subprocess.Popen(
            [os.path.join(build, "sim_server", "gaitswarm-sim"), "--sync", "--no-robot-collisions", "--sense-mypos",
             "--agent-port", "0", "--monitor-port", "0", "--sync-timeout-ms", "10000", "--port-file", self.port_file,
             "--log-level", "warn"], stdout=self.log, stderr=subprocess.STDOUT)
        for _ in range(200):
            if os.path.exists(self.port_file) and os.path.getsize(self.port_file) > 0:
                break
            time.sleep(0.05)
        else:
            self.close()
            sys.exit("experiment: the replay gaitswarm-sim did not start")
        parts = open(self.port_file).read().split()
        self.port, self.monitor = parts[0], parts[1]
        self.agent = os.path.join(build, "agent", "gaitswarm-agent")

    def args(self):
        return ["--port", self.port, "--monitor-port", self.monitor, "--log-level", "warn"]

    def json_lines(self, sub, extra, ok=(0,)):
        cmd = [self.agent, sub] + extra + self.args() + ["--json"]
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if p.returncode not in ok:
            sys.exit(f"experiment: {' '.join(cmd)} failed ({p.returncode}): {p.stderr.strip()[-400:]}")
        return [json.loads(x) for x in p.stdout.splitlines() if x.startswith("{")]

    def trial(self, gait):
        return self.json_lines("trial", ["--gait", gait])[-1]

    def goto(self, gait, target, start, heading_deg, max_time, turn_gain=0.5, lateral_range=0.5):
        lines = self.json_lines("goto", ["--gait", gait, "--target", str(target[0]), str(target[1]),
                                         "--x", str(start[0]), "--y", str(start[1]), "--heading", str(heading_deg),
                                         "--max-time", str(max_time), "--turn-gain", str(turn_gain),
                                         "--lateral-range", str(lateral_range)], ok=(0, 3))
        return lines[:-1], lines[-1]

    def close(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self.log.close()
        for f in (self.port_file, self.log.name):
            if os.path.exists(f) and (f == self.port_file or os.path.getsize(f) == 0):
                os.remove(f)


def plan_csv(build, gait, out_csv, steps=8):
    subprocess.run([os.path.join(build, "agent", "gaitswarm-agent"), "plan", "--gait", gait, "--steps", str(steps),
                    "--out", out_csv], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    cols = {}
    with open(out_csv, newline="") as f:
        for row in csv.DictReader(f):
            for k, v in row.items():
                cols.setdefault(k, []).append(float(v))
    return cols


# ---- figures ------------------------------------------------------------------------------------

def save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)
    say(f"wrote {os.path.relpath(path, ROOT)}")


def best_so_far(run):
    """(evaluations, best F so far) after every trial of a run, from its trials.jsonl."""
    xs, ys, best = [], [], -math.inf
    with open(os.path.join(run, "trials.jsonl")) as f:
        for i, line in enumerate(f, 1):
            best = max(best, json.loads(line)["F"])
            xs.append(i)
            ys.append(best)
    return xs, ys


def convergence_figure(path, arms, title):
    """Best F so far against trials run, per arm: the mean over seeds and the min-max band (Fig. 4)."""
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for arm, runs in arms.items():
        series = [best_so_far(r) for r in runs]
        n = min(len(s[0]) for s in series)
        if n == 0:
            continue
        x = series[0][0][:n]
        ys = [[s[1][i] for s in series] for i in range(n)]
        mean = [sum(v) / len(v) for v in ys]
        ax.plot(x, mean, label=f"{arm} (mean of {len(runs)} seeds)")
        ax.fill_between(x, [min(v) for v in ys], [max(v) for v in ys], alpha=0.25)
    ax.set_xlabel("walk trials (evaluations)")
    ax.set_ylabel("best F so far (Eq. 23, maximised)")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend()
    save(fig, path)


def swing_of(cols):
    """The swing foot of each sample: the foot that is higher (z > 1 mm), as (t, x, z)."""
    t, x, z = [], [], []
    for i in range(len(cols["t"])):
        lz, rz = cols["lfoot_z"][i], cols["rfoot_z"][i]
        if max(lz, rz) > 0.001:
            left = lz > rz
            t.append(cols["t"][i])
            x.append(cols["lfoot_x" if left else "rfoot_x"][i])
            z.append(lz if left else rz)
    return t, x, z


# ---- experiment 1 -------------------------------------------------------------------------------

def best_of(runs):
    return max(runs, key=lambda r: read_json(os.path.join(r, "best.json")).get("gbest_fitness",
                                                                               read_history(r)[-1]["gbest_fitness"]))


def experiment1(cfg, cfg_path, out, quick, build):
    walk_path, walk = walk_config(cfg, cfg_path)
    iterations = cfg["iterations"]["quick" if quick else "full"]
    arms = {}
    for arm, over in cfg["arms"].items():
        for seed in cfg["seeds"]:
            c = arm_config(walk, over, seed, iterations)
            arms.setdefault(arm, []).append(
                run_optimisation(f"exp1 {arm} seed {seed}", c, os.path.join(out, "runs", f"{arm}-s{seed}"), build))

    # replays: each run's best gait walks a trial (the best of each arm's trial gives x_f at each
    # double support, Fig. 5) and is planned (Figs. 6-7)
    sim = Sim(build, out)
    rows, xf, plans = [], {}, {}
    try:
        for arm, runs in arms.items():
            replays = {}
            for r in runs:
                h = read_history(r)[-1]
                t = replays[r] = sim.trial(os.path.join(r, "best.json"))
                rows.append({"arm": arm, "seed": read_json(os.path.join(r, "run_config.json"))["seed"],
                             "algorithm": read_json(os.path.join(r, "run_config.json"))["algorithm"],
                             "swarms": h.get("swarms", len(h.get("lbest_fitness", [])) or None),
                             "positions": h["positions"], "evaluations": h["evaluations"],
                             "gbest_F": h["gbest_fitness"], "replay_F": t["F"], "replay_speed": t["speed"],
                             "replay_fell": t["fell"], "paper_speed": PAPER_SPEEDS[arm],
                             "run": os.path.relpath(r, out)})
                say(f"exp1 replay {arm} {os.path.basename(r)}: F {t['F']:.3f}, speed {t['speed']:.3f} m/s")
            best = best_of(runs)
            xf[arm] = replays[best]
            plans[arm] = plan_csv(build, os.path.join(best, "best.json"), os.path.join(out, f"plan-{arm}.csv"))
    finally:
        sim.close()

    # table: per run, then per arm (mean and spread over seeds)
    cols = [("arm", "arm"), ("seed", "seed"), ("algorithm", "algorithm"), ("positions", "positions (budget)"),
            ("evaluations", "evaluations"), ("gbest_F", "gBest F"), ("replay_F", "replay F"),
            ("replay_speed", "replay speed m/s"), ("replay_fell", "replay fell"), ("paper_speed", "paper speed m/s"),
            ("run", "run folder")]
    write_table(out, "table-runs", rows, cols, "Experiment 1: every run")
    summary = []
    for arm in arms:
        rs = [r for r in rows if r["arm"] == arm]
        sp = [r["replay_speed"] for r in rs]
        fs = [r["gbest_F"] for r in rs]
        summary.append({"arm": arm, "seeds": len(rs), "positions": rs[0]["positions"],
                        "evaluations_mean": sum(r["evaluations"] for r in rs) / len(rs),
                        "gbest_F_mean": sum(fs) / len(fs), "gbest_F_min": min(fs), "gbest_F_max": max(fs),
                        "speed_mean": sum(sp) / len(sp), "speed_best": max(sp), "paper_speed": PAPER_SPEEDS[arm]})
    if "pso" in arms and "pclpso" in arms:
        a = next(s for s in summary if s["arm"] == "pso")
        b = next(s for s in summary if s["arm"] == "pclpso")
        gain = (b["speed_best"] / a["speed_best"] - 1) * 100 if a["speed_best"] > 0 else None
        for s in summary:
            s["best_speed_gain_pclpso_over_pso_pct"] = gain
            s["paper_gain_pct"] = 16.0
    write_table(out, "table-speeds", summary,
                [("arm", "arm"), ("seeds", "seeds"), ("positions", "positions per run"),
                 ("evaluations_mean", "evaluations (mean)"), ("gbest_F_mean", "gBest F mean"),
                 ("gbest_F_min", "min"), ("gbest_F_max", "max"), ("speed_mean", "speed mean m/s"),
                 ("speed_best", "best speed m/s"), ("paper_speed", "paper m/s"),
                 ("best_speed_gain_pclpso_over_pso_pct", "gain % (ours)"), ("paper_gain_pct", "gain % (paper)")],
                "Experiment 1: PSO against multi-swarm PCLPSO, equal budgets")

    convergence_figure(os.path.join(out, "fig4-convergence.png"), arms,
                       "Fig. 4: gBest F, PSO vs PCLPSO (band: min-max over seeds)")
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    for arm, t in xf.items():
        v = t.get("x_f", [])
        fell = f", fell after {t['walked']:.1f} s" if t["fell"] else ""
        ax.plot(range(1, len(v) + 1), v, marker=".", label=f"{arm} best gait ({t['speed']:.2f} m/s{fell})")
    ax.axhline(0.03, color="grey", ls=":", lw=1)
    ax.axhline(-0.03, color="grey", ls=":", lw=1, label="th of Eq. 22")
    ax.set_xlabel("double support")
    ax.set_ylabel("x_f (Eq. 21), m")
    ax.set_title("Fig. 5: x_f over a 10 s walk")
    ax.grid(alpha=0.3)
    ax.legend()
    save(fig, os.path.join(out, "fig5-xf.png"))
    for fig_no, axis, label in ((6, "z", "height"), (7, "x", "forward position")):
        fig, ax = plt.subplots(figsize=(6.4, 3.6))
        for arm, cols_ in plans.items():
            t, x, z = swing_of(cols_)
            ax.plot(t, z if axis == "z" else x, ".", ms=2, label=f"{arm} best gait")
        ax.set_xlabel("t, s")
        ax.set_ylabel(f"swing foot {axis}, m")
        ax.set_title(f"Fig. {fig_no}: swing foot {label} (planned, 8 steps)")
        ax.grid(alpha=0.3)
        ax.legend()
        save(fig, os.path.join(out, f"fig{fig_no}-swing-{axis}.png"))
    write_json(os.path.join(out, "meta.json"), {"experiment": 1, "quick": quick, "walk_config": os.path.relpath(walk_path, ROOT),
                                                "iterations": iterations, "seeds": cfg["seeds"]})


# ---- experiment 1b: PCLPSO against pagmo2's CMA-ES, xNES and SaDE ------------------------------

EXP1B_TARGET_SPEED = 0.74  # m/s: the paper's best (variable CoM height); evaluations each arm needed to reach it
EXP1B_SECOND_SPEED = 0.644  # m/s: experiment 1's PCLPSO (mean of its replays), a target every arm can reach


def history_curve(run):
    """(evaluations, gBest F) at every report round of a run."""
    h = read_history(run)
    return [r["evaluations"] for r in h], [r["gbest_fitness"] for r in h]


def convergence_by_evaluations(path, arms, title):
    """gBest F against evaluations per arm: the mean over seeds and the min-max band, each run's
    curve a step function of its report rounds sampled on a common grid."""
    fig, ax = plt.subplots(figsize=(6.8, 4.2))
    for arm, runs in arms.items():
        curves = [history_curve(r) for r in runs]
        top = min(c[0][-1] for c in curves)
        grid = [top * i / 100 for i in range(1, 101)]

        def at(curve, e):
            xs, ys = curve
            v = ys[0]
            for x, y in zip(xs, ys):
                if x <= e:
                    v = y
            return v
        vals = [[at(c, e) for c in curves] for e in grid]
        ax.plot(grid, [sum(v) / len(v) for v in vals], label=f"{arm} (mean of {len(runs)} seeds)")
        ax.fill_between(grid, [min(v) for v in vals], [max(v) for v in vals], alpha=0.2)
    ax.set_xlabel("evaluations (walk trials of the run)")
    ax.set_ylabel("gBest F (Eq. 23, maximised)")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, path)


def evaluations_to_speed(run, speed):
    """The evaluations (in time order, from trials.jsonl) until one walked at `speed` or faster
    without falling; None when none did."""
    with open(os.path.join(run, "trials.jsonl")) as f:
        for i, line in enumerate(f, 1):
            t = json.loads(line)
            if t["speed"] >= speed and not t["fell"]:
                return i
    return None


def real_server_trial(build, gait, rdir):
    """One trial of `gait` on a fresh real rcssserver3d (sync mode, scripts/lib/servers.py); None
    without a build of it."""
    sys.path.insert(0, os.path.join(ROOT, "scripts"))
    import servers  # noqa: E402
    if rdir is None:
        return None
    server = servers.start_rcss(rdir, "free")
    try:
        cmd = [os.path.join(build, "agent", "gaitswarm-agent"), "trial", "--gait", gait, "--duration", "10", "--json",
               "--log-level", "warn",
               *server.agent_flags()]
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
        rows = [json.loads(x) for x in p.stdout.splitlines() if x.startswith("{")]
        return rows[-1] if rows else {"error": (p.stderr.strip().splitlines() or ["no output"])[-1][:200]}
    finally:
        server.stop()


def experiment1b(cfg, cfg_path, out, quick, build, only_arms=None, no_run=False):
    walk_path, walk = walk_config(cfg, cfg_path)
    mode = "quick" if quick else "full"
    # equal budgets: every arm gets the rounds whose positions come closest to the experiment's
    # (positions_per_iteration x (iterations + 1)), half up: two swarms of 8 run half the rounds
    budget = cfg["positions_per_iteration"] * (cfg["iterations"][mode] + 1)
    arms, budgets = {}, {}
    for arm, over in cfg["arms"].items():
        per_round = over["swarms"] * over["particles"]
        iterations = max(2, int(budget / per_round + 0.5)) - 1
        budgets[arm] = per_round * (iterations + 1)
        if only_arms and arm not in only_arms:
            continue
        for seed in cfg["seeds"]:
            c = arm_config(walk, over, seed, iterations)
            run_dir = os.path.join(out, "runs", f"{arm}-s{seed}")
            if no_run:
                # tables only: the runs that finished (their config is this one, the run cleaned up after)
                done = (os.path.exists(os.path.join(run_dir, "trials.jsonl"))
                        and not os.path.exists(os.path.join(run_dir, "checkpoint.json"))
                        and os.path.exists(os.path.join(run_dir, "run_config.json"))
                        and read_json(os.path.join(run_dir, "run_config.json")) == c)
                if done:
                    arms.setdefault(arm, []).append(run_dir)
                else:
                    say(f"exp1b {arm} seed {seed}: not run (--no-run), left out of the tables")
                continue
            arms.setdefault(arm, []).append(run_optimisation(f"exp1b {arm} seed {seed}", c, run_dir, build))

    # replays: each run's best gait on a gaitswarm-sim of our own, and on a fresh real rcssserver3d
    sys.path.insert(0, os.path.join(ROOT, "scripts"))
    import servers  # noqa: E402
    rdir = servers.rcss_dir()
    if rdir is None:
        say("exp1b: no rcssserver3d build ($RCSS_DIR or ~/rcss, ../shared/tools/build-rcssserver3d.sh): "
            "the real-server column stays empty")
    sim = Sim(build, out)
    rows = []
    try:
        for arm, runs in arms.items():
            for r in runs:
                h = read_history(r)[-1]
                rc = read_json(os.path.join(r, "run_config.json"))
                gait = os.path.join(r, "best.json")
                # a run's replays are kept beside it (replays.json) and reused while its best.json is the same
                cache = os.path.join(r, "replays.json")
                best_text = open(gait).read()
                kept = read_json(cache) if os.path.exists(cache) else {}
                if kept.get("best") == best_text and (kept.get("rcss") is not None or rdir is None):
                    t, real = kept["sim"], kept["rcss"]
                else:
                    t = sim.trial(gait)
                    real = real_server_trial(build, gait, rdir)
                    write_json(cache, {"best": best_text, "sim": t, "rcss": real})
                rows.append({"arm": arm, "seed": rc["seed"], "algorithm": rc["algorithm"], "swarms": rc["swarms"],
                             "particles": rc["particles"], "iterations": rc["iterations"], "positions": h["positions"],
                             "evaluations": h["evaluations"], "gbest_F": h["gbest_fitness"], "replay_F": t["F"],
                             "replay_speed": t["speed"], "replay_fell": t["fell"],
                             "rcss_speed": real.get("speed") if real else None,
                             "rcss_fell": real.get("fell") if real else None,
                             "evaluations_to_target": evaluations_to_speed(r, EXP1B_TARGET_SPEED),
                             "evaluations_to_second": evaluations_to_speed(r, EXP1B_SECOND_SPEED),
                             "run": os.path.relpath(r, out)})
                say(f"exp1b replay {arm} {os.path.basename(r)}: F {t['F']:.3f}, speed {t['speed']:.3f} m/s"
                    + (f", rcssserver3d {real.get('speed', float('nan')):.3f} m/s" if real else ""))
    finally:
        sim.close()

    cols = [("arm", "arm"), ("seed", "seed"), ("algorithm", "algorithm"), ("swarms", "swarms"),
            ("particles", "particles"), ("iterations", "iterations"), ("positions", "positions (budget)"),
            ("evaluations", "evaluations"), ("gbest_F", "gBest F"), ("replay_speed", "gaitswarm-sim m/s"),
            ("replay_fell", "fell"), ("rcss_speed", "rcssserver3d m/s"), ("rcss_fell", "fell (rcss)"),
            ("evaluations_to_target", f"evaluations to {EXP1B_TARGET_SPEED} m/s"),
            ("evaluations_to_second", f"evaluations to {EXP1B_SECOND_SPEED} m/s"), ("run", "run folder")]
    write_table(out, "table-runs", rows, cols, "Experiment 1b: every run")
    summary = []
    for arm in arms:
        rs = [r for r in rows if r["arm"] == arm]

        def mean(key):
            v = [r[key] for r in rs if r[key] is not None]
            return sum(v) / len(v) if v else None
        reached = [r["evaluations_to_target"] for r in rs if r["evaluations_to_target"] is not None]
        reached2 = [r["evaluations_to_second"] for r in rs if r["evaluations_to_second"] is not None]
        summary.append({"arm": arm, "algorithm": rs[0]["algorithm"], "swarms": rs[0]["swarms"],
                        "particles": rs[0]["particles"], "seeds": len(rs), "positions": budgets[arm],
                        "gbest_F_mean": mean("gbest_F"), "gbest_F_min": min(r["gbest_F"] for r in rs),
                        "gbest_F_max": max(r["gbest_F"] for r in rs), "speed_mean": mean("replay_speed"),
                        "speed_best": max(r["replay_speed"] for r in rs), "rcss_speed_mean": mean("rcss_speed"),
                        "reached_target": f"{len(reached)}/{len(rs)}",
                        "evaluations_to_target_mean": sum(reached) / len(reached) if reached else None,
                        "reached_second": f"{len(reached2)}/{len(rs)}",
                        "evaluations_to_second_mean": sum(reached2) / len(reached2) if reached2 else None})
    best = max(summary, key=lambda x: x["gbest_F_mean"])
    for x in summary:
        x["gbest_F_vs_best_pct"] = (x["gbest_F_mean"] / best["gbest_F_mean"] - 1) * 100 if best["gbest_F_mean"] else None
    write_table(out, "table-speeds", summary,
                [("arm", "arm"), ("algorithm", "algorithm"), ("swarms", "swarms"), ("particles", "particles"),
                 ("seeds", "seeds"), ("positions", "positions per run"), ("gbest_F_mean", "gBest F mean"),
                 ("gbest_F_min", "min"), ("gbest_F_max", "max"), ("gbest_F_vs_best_pct", "F vs best arm %"),
                 ("speed_mean", "gaitswarm-sim m/s mean"), ("speed_best", "best"),
                 ("rcss_speed_mean", "rcssserver3d m/s mean"), ("reached_target", f"runs reaching {EXP1B_TARGET_SPEED} m/s"),
                 ("evaluations_to_target_mean", "evaluations to it (mean of those)"),
                 ("reached_second", f"runs reaching {EXP1B_SECOND_SPEED} m/s"),
                 ("evaluations_to_second_mean", "evaluations to it (mean of those)")],
                "Experiment 1b: PCLPSO against CMA-ES, xNES and SaDE at equal budgets",
                f"Best arm by mean gBest F: {best['arm']} ({best['algorithm']}).")
    convergence_by_evaluations(os.path.join(out, "fig-convergence.png"), arms,
                               "gBest F against evaluations (band: min-max over seeds)")
    write_json(os.path.join(out, "meta.json"), {"experiment": "1b", "quick": quick,
                                                "walk_config": os.path.relpath(walk_path, ROOT),
                                                "iterations": cfg["iterations"][mode], "seeds": cfg["seeds"],
                                                "seeds_per_arm": {a: [read_json(os.path.join(r, "run_config.json"))["seed"]
                                                                      for r in rs] for a, rs in arms.items()},
                                                "budgets": budgets, "best_arm": best["arm"]})


# ---- experiment 2 -------------------------------------------------------------------------------

def layered_base(spec, results):
    """The best gait of an earlier experiment ("exp1:pclpso": one arm, "exp2": any arm; a list:
    the first that has one) that walked without falling (F > 0), or None."""
    if not spec:
        return None
    for one in ([spec] if isinstance(spec, str) else spec):
        exp, _, arm = one.partition(":")
        runs_dir = os.path.join(results, exp, "runs")
        if not os.path.isdir(runs_dir):
            continue
        runs = [os.path.join(runs_dir, d) for d in sorted(os.listdir(runs_dir))
                if d.startswith(arm) and os.path.exists(os.path.join(runs_dir, d, "best.json"))]
        runs = [r for r in runs if read_history(r)[-1]["gbest_fitness"] > 0]
        if runs:
            return best_of(runs)
    return None


def experiment2(cfg, cfg_path, out, quick, build, results):
    walk_path, walk = walk_config(cfg, cfg_path)
    iterations = cfg["iterations"]["quick" if quick else "full"]
    seeds = cfg["seeds_quick"] if quick else cfg["seeds"]
    base_run = layered_base(cfg.get("base_gait_from"), results)
    base = walk["objective_config"].get("gait", "default")
    if base_run:
        base = read_json(os.path.join(base_run, "best.json"))["gait"]
        say(f"exp2: base gait = the best of {os.path.relpath(base_run, ROOT)}")
    else:
        say(f"exp2: base gait = {base} (no {cfg.get('base_gait_from')} results found)")
    arms = {}
    for arm, spec in cfg["arms"].items():
        over = dict(cfg["optimizer"])
        over["parameters"] = copy.deepcopy(walk["parameters"]) + copy.deepcopy(spec["add"])
        oc = copy.deepcopy(walk["objective_config"])
        g = copy.deepcopy(base) if isinstance(base, dict) else base
        if arm == "constant" and isinstance(g, dict):
            g.update({"a1": 0.0, "a2": 0.0, "a3": 0.0, "a4": 0.0})
        oc["gait"] = g
        over["objective_config"] = oc
        for seed in seeds:
            c = arm_config(walk, over, seed, iterations)
            arms.setdefault(arm, []).append(
                run_optimisation(f"exp2 {arm} seed {seed}", c, os.path.join(out, "runs", f"{arm}-s{seed}"), build))

    sim = Sim(build, out)
    rows, plans = [], {}
    try:
        for arm, runs in arms.items():
            for r in runs:
                h = read_history(r)[-1]
                t = sim.trial(os.path.join(r, "best.json"))
                rows.append({"arm": arm, "seed": read_json(os.path.join(r, "run_config.json"))["seed"],
                             "positions": h["positions"], "evaluations": h["evaluations"],
                             "gbest_F": h["gbest_fitness"], "replay_F": t["F"], "replay_speed": t["speed"],
                             "replay_fell": t["fell"], "paper_speed": PAPER_SPEEDS[arm], "run": os.path.relpath(r, out)})
                say(f"exp2 replay {arm} {os.path.basename(r)}: F {t['F']:.3f}, speed {t['speed']:.3f} m/s")
            plans[arm] = plan_csv(build, os.path.join(best_of(runs), "best.json"), os.path.join(out, f"plan-{arm}.csv"))
    finally:
        sim.close()
    write_table(out, "table-speeds", rows,
                [("arm", "arm"), ("seed", "seed"), ("positions", "positions (budget)"), ("evaluations", "evaluations"),
                 ("gbest_F", "gBest F"), ("replay_F", "replay F"), ("replay_speed", "replay speed m/s"),
                 ("replay_fell", "replay fell"), ("paper_speed", "paper m/s"), ("run", "run folder")],
                "Experiment 2: constant against variable CoM height and ZMP ramp",
                "Paper: 0.65 m/s (constant, from experiment 1) and 0.74 m/s (variable).")
    best_var = read_json(os.path.join(best_of(arms["variable"]), "best.json"))["gait"]
    t2 = [{"parameter": k, "ours": best_var.get(k), "paper": v} for k, v in PAPER_TABLE2.items()]
    t2 += [{"parameter": k, "ours": best_var.get(k), "paper": None} for k in ("Dw", "x_f", "p_xmin", "p_xmax", "Zmp_off")]
    write_table(out, "table2", t2, [("parameter", "parameter"), ("ours", "ours (best variable gait)"), ("paper", "paper Table 2")],
                "Table 2: the optimized forward-walk parameters (SI units: m, s)")
    convergence_figure(os.path.join(out, "fig-convergence.png"), arms, "gBest F, constant vs variable CoM height")
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    for arm, c in plans.items():
        ax.plot(c["t"], c["com_z"], label=f"{arm} best gait")
    ax.set_xlabel("t, s")
    ax.set_ylabel("pendulum CoM height, m")
    ax.set_title("Fig. 8: vertical CoM (planned)")
    ax.grid(alpha=0.3)
    ax.legend()
    save(fig, os.path.join(out, "fig8-com-z.png"))
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    c = plans["variable"]
    ax.plot(c["t"], c["com_x"], label="CoM x")
    ax.plot(c["t"], c["zmp_ref_x"], label="ZMP reference x")
    ax.plot(c["t"], c["zmp_x"], ":", label="ZMP of the CoM (Eq. 3)")
    ax.set_xlabel("t, s")
    ax.set_ylabel("x, m")
    ax.set_title("Fig. 9: CoM and ZMP in x, best variable gait (planned)")
    ax.grid(alpha=0.3)
    ax.legend()
    save(fig, os.path.join(out, "fig9-com-zmp-x.png"))
    write_json(os.path.join(out, "meta.json"), {"experiment": 2, "quick": quick, "walk_config": os.path.relpath(walk_path, ROOT),
                                                "iterations": iterations, "seeds": seeds,
                                                "base_gait_from": os.path.relpath(base_run, ROOT) if base_run else base})


# ---- experiment 3 -------------------------------------------------------------------------------

def experiment3(cfg, cfg_path, out, quick, build, results):
    walk_path, walk = walk_config(cfg, cfg_path)
    iterations = cfg["iterations"]["quick" if quick else "full"]
    base_run = layered_base(cfg.get("base_gait_from"), results)
    gait = walk["objective_config"].get("gait", "default")
    if base_run:
        gait = read_json(os.path.join(base_run, "best.json"))["gait"]
        say(f"exp3: layer 1 starts from the best of {os.path.relpath(base_run, ROOT)}")
    layer_runs = []
    for layer in cfg["layers"]:
        over = dict(cfg["optimizer"])
        over["parameters"] = copy.deepcopy(cfg["parameters"]) + copy.deepcopy(layer.get("add", []))
        if "objective" in layer:
            over["objective"] = layer["objective"]
        oc = copy.deepcopy(walk["objective_config"])
        oc["gait"] = gait
        oc.setdefault("trial", {}).update(layer["trial"])
        over["objective_config"] = oc
        c = arm_config(walk, over, cfg["seed"], iterations)
        r = run_optimisation(f"exp3 layer {layer['name']}", c, os.path.join(out, "runs", f"layer-{layer['name']}"), build)
        layer_runs.append((layer["name"], r))
        gait = read_json(os.path.join(r, "best.json"))["gait"]
    final = os.path.join(layer_runs[-1][1], "best.json")

    # the turning test: a target 15 m away, the robot turned away from it by each initial angle
    tt = cfg["turning_test"]
    sim = Sim(build, out)
    rows, paths = [], {}
    try:
        start = tt["start"]
        target = (start[0] + tt["distance"], start[1])
        for angle in tt["angles_deg"]:
            path, s = sim.goto(final, target, start, angle, tt["max_time"], tt.get("turn_gain", 0.5),
                               tt.get("lateral_range", 0.5))
            paper = next(p for p in cfg["paper_table3"] if p["angle_deg"] == angle)
            rows.append({"distance_m": tt["distance"], "angle_deg": angle, "reached": s["reached"], "fell": s["fell"],
                         "time_s": s["time"] if s["reached"] else None, "speed": s["speed"] if s["reached"] else None,
                         "walked_s": s["time"], "to_go_m": math.dist(s["end"], target),
                         "path_m": s["path_length"], "steps": s["steps"], "paper_time_s": paper["time_s"],
                         "paper_speed": paper["speed"]})
            paths[angle] = path
            with open(os.path.join(out, f"turning-{angle}.csv"), "w", newline="") as f:
                w = csv.writer(f)
                keys = ["t", "x", "y", "heading_deg", "distance", "forward", "lateral", "turn_deg"]
                w.writerow(keys)
                for q in path[::5]:
                    w.writerow([f"{q[k]:.4f}" for k in keys])
            say(f"exp3 turning test {angle} deg: " + (f"{s['time']:.2f} s, {s['speed']:.3f} m/s" if s["reached"] else
                                                       f"not reached ({'fell' if s['fell'] else 'out of time'})"))
        layer_rows = []
        for name, r in layer_runs:
            h = read_history(r)[-1]
            layer_rows.append({"layer": name, "positions": h["positions"], "evaluations": h["evaluations"],
                               "gbest_F": h["gbest_fitness"], "run": os.path.relpath(r, out)})
    finally:
        sim.close()
    write_table(out, "table3", rows,
                [("distance_m", "walking distance m"), ("angle_deg", "initial angle deg"), ("time_s", "time s (ours)"),
                 ("speed", "speed m/s (ours)"), ("paper_time_s", "time s (paper)"), ("paper_speed", "speed m/s (paper)"),
                 ("reached", "reached"), ("fell", "fell"), ("walked_s", "walked s"), ("to_go_m", "left to go m"),
                 ("path_m", "path m"), ("steps", "steps")],
                "Table 3: turning test (gaitswarm-agent goto with the layered gait)",
                f"speed = 15 m / time, as the paper's (15 / 21.27 = 0.705); goto --turn-gain {tt.get('turn_gain', 0.5)} "
                f"--lateral-range {tt.get('lateral_range', 0.5)} (the quick-run gait fell in the sidesteps close to the "
                "target at the default 0.5 m, and in turns at the default gain 0.5).")
    write_table(out, "table-layers", layer_rows, [("layer", "layer"), ("positions", "positions"),
                                                  ("evaluations", "evaluations"), ("gbest_F", "gBest F"), ("run", "run")],
                "Experiment 3: the layers")
    fig, ax = plt.subplots(figsize=(7.2, 3.6))
    for angle, p in paths.items():
        ax.plot([q["x"] for q in p], [q["y"] for q in p], label=f"{angle} deg")
    ax.plot([target[0]], [target[1]], "k*", ms=12, label="target")
    ax.set_xlabel("x, m")
    ax.set_ylabel("y, m (not to the scale of x)")
    ax.set_title("Turning test: paths to a target 15 m away")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, os.path.join(out, "fig-turning-paths.png"))
    write_json(os.path.join(out, "meta.json"), {"experiment": 3, "quick": quick, "walk_config": os.path.relpath(walk_path, ROOT),
                                                "iterations": iterations,
                                                "base_gait_from": os.path.relpath(base_run, ROOT) if base_run else "walk config"})

# ---- results/README.md ------------------------------------------------------------------------

README_HEAD = """# Results: the paper's three experiments

Made by `scripts/experiments/experiment.sh N [--quick]` (its `--help` gives the budgets and times); the
budgets, seeds and arms are in `configs/exp/expN.json`. Each folder holds the runs
(`runs/*/history.jsonl`, `best.json`, `run_config.json`, `trials.jsonl`: every trial's F from the
clients' logs, `master.log.gz`), the tables as JSON, CSV and Markdown, and the figures.
This file is rewritten by every experiment run from what the folders hold.

**Walk used:** every run's walk layer (objective, optimized parameters and bounds, base gait,
trial) comes from `%(walk)s`: the fast walk of issue 12 (docs/fast-walk.md: latency-compensated
joint targets, torso attitude feedback, kp and start timing in the search; an evaluation is the
mean F of 3 seeded perturbed 10 s trials after a 1 s stand, a fall ends a trial). Experiments 1
and 2 take a1 and a2 out of its search (`"drop"` in `configs/exp/expN.json`: constant CoM height
unless the arm adds them). The walk runs use CLPSO's `code` variant (Liang et al.'s published
code; `--variant paper` is the paper's text).

**Replays:** the speeds are those of each run's `best.json` walked again in a trial of its own
(`gaitswarm-agent trial`, one robot on a fresh `gaitswarm-sim`); a replay can fall where the run's
trial did not (the trial is not bit-identical: another robot slot and start cycle), and it is
shown so; the speed of a replay that fell is its distance over the time it walked.
"""


def md_of(path):
    return open(path).read().strip() if os.path.exists(path) else "(not made yet)"


def summary_table(results, modes):
    """The headline speeds, ours beside the paper's, from the experiments' tables."""
    rows = []

    def load(n, stem):
        path = os.path.join(results, f"exp{n}", stem + ".json")
        return read_json(path) if os.path.exists(path) else None

    def spread(vals):
        return f"{sum(vals) / len(vals):.3f} ({min(vals):.3f}-{max(vals):.3f})"

    t1 = load(1, "table-speeds")
    if t1:
        for r in t1:
            rows.append((f"1 ({modes['1']})", {"pso": "single-swarm PSO", "pclpso": "multi-swarm PCLPSO"}.get(r["arm"], r["arm"]),
                         f"{r['speed_mean']:.3f} (best {r['speed_best']:.3f})", f"{r['paper_speed']:.2f}"))
    t1b = load("1b", "table-speeds")
    if t1b:
        for r in t1b:
            rows.append((f"1b ({modes['1b']})", f"{r['arm']} ({r['algorithm']} {r['swarms']} x {r['particles']})",
                         f"{r['speed_mean']:.3f} (best {r['speed_best']:.3f}), gBest F {r['gbest_F_mean']:.3f}", "-"))
    t2 = load(2, "table-speeds")
    if t2:
        for arm, paper in (("constant", 0.65), ("variable", 0.74)):
            v = [r["replay_speed"] for r in t2 if r["arm"] == arm]
            if v:
                rows.append((f"2 ({modes['2']})", f"{arm} CoM height", f"{spread(v)}", f"{paper:.2f}"))
    t3 = load(3, "table3")
    if t3:
        for r in t3:
            ours = f"{r['speed']:.3f} ({r['time_s']:.2f} s)" if r.get("speed") else ("fell" if r.get("fell") else "not reached")
            rows.append((f"3 ({modes['3']})", f"turning test, {r['angle_deg']} deg", ours,
                         f"{r['paper_speed']:.3f} ({r['paper_time_s']:.2f} s)"))
    if not rows:
        return ""
    lines = ["## Summary: ours beside the paper's", "",
             "Speeds in m/s of the replayed best gaits (experiments 1-2: mean over seeds, range or best in "
             "brackets; experiment 3: 15 m over the time to reach the target).", "",
             "| experiment | what | ours | paper |", "|---|---|---|---|"]
    lines += [f"| {a} | {b} | {c} | {d} |" for a, b, c, d in rows]
    return "\n".join(lines)


def write_readme(results):
    parts = []
    walk = "configs/walk_forward.json"
    for n in EXPERIMENTS:
        meta_path = os.path.join(results, f"exp{n}", "meta.json")
        if os.path.exists(meta_path):
            walk = read_json(meta_path)["walk_config"]
            break
    parts.append(README_HEAD % {"walk": walk})
    modes = {}
    for n in EXPERIMENTS:
        mp = os.path.join(results, f"exp{n}", "meta.json")
        modes[n] = ("quick" if read_json(mp)["quick"] else "full") if os.path.exists(mp) else "not run"
    status = ", ".join(f"experiment {n}: {m}" for n, m in modes.items())
    missing = [n for n, m in modes.items() if m != "full"]
    parts.append(f"**Status:** {status}." + (
        " The quick runs are a check that the pipeline works end to end with budgets of a few dozen trials, "
        "not a reproduction of the paper: their numbers are far from converged. Full runs not made yet: "
        + ", ".join(f"`scripts/experiments/experiment.sh {n}`" for n in missing) + " (in this order: 2 and 3 build on 1)."
        if missing else ""))
    summary = summary_table(results, modes)
    if summary:
        parts.append(summary)
    titles = {"1": "Experiment 1: single-swarm PSO against multi-swarm PCLPSO (paper §4.1, Figs. 4-7)",
              "1b": "Experiment 1b: PCLPSO against CMA-ES, xNES and SaDE (pagmo2) at equal budgets (issue 24)",
              "2": "Experiment 2: variable against constant CoM height and ZMP (paper §4.2, Figs. 8-9, Table 2)",
              "3": "Experiment 3: layered learning of the omnidirectional walk, Table 3's turning test (paper §4.3)"}
    tables = {"1": ["table-speeds.md", "table-runs.md"], "1b": ["table-speeds.md", "table-runs.md"],
              "2": ["table-speeds.md", "table2.md"], "3": ["table3.md", "table-layers.md"]}
    notes = {
        "1b": "Experiment 1's fast walk search (the same walk, parameters, bounds, trial, and 8 positions per "
              "iteration for 60 iterations: 488 a run), seeds 1-3 per arm as far as they were run (the tables' seeds "
              "column; meta.json seeds_per_arm): PCLPSO 2 x 4 (migration every 5), "
              "CLPSO 1 x 8, and pagmo2's CMA-ES (population 8, one swarm, and two swarms of 8 for 30 iterations: "
              "496 positions, two independent CMA-ES runs, which take no migrants), xNES and SaDE (population 8), "
              "each with the defaults of docs/optimizers.md, one generation a round in the swap. Speeds: each run's "
              "best gait replayed on gaitswarm-sim and in one trial on a fresh real rcssserver3d (sync mode); "
              "evaluations to 0.74 m/s (the paper's best) and to 0.644 m/s (experiment 1's PCLPSO): the first "
              "evaluation of a run (trials.jsonl, in time order) whose last trial (of its 3) walked that fast "
              "without falling. The figure's x is evaluations: CLPSO does not evaluate positions outside the "
              "search range, so its curves end before 488. "
              "Measured 2026-12-20 (full budget; seeds 1-3 of pclpso and cmaes, 1-2 of clpso and cmaes2, 1 of "
              "xnes and sade, for want of machine time): CMA-ES 1 x 8 wins, gBest F 6.547 (6.445-6.727) against "
              "PCLPSO's 6.122 (6.008-6.248), +6.9 % at equal positions, and 0.690 against 0.646 m/s replayed "
              "(+6.7 %; rcssserver3d 0.693 against 0.646); its worst seed beats PCLPSO's best. At equal "
              "evaluations (PCLPSO's 356-396) the lead is smaller: CMA-ES's mean gBest F at 392 evaluations is "
              "6.328, +3.4 %. The walk's trials are not bit-identical from run to run (robot slot, start cycle): "
              "experiment 1's pclpso-s2, the same config as here, ended at 5.925 against 6.248, so one seed's "
              "difference of 5 % is within the noise, and three seeds each are a small sample. No arm reached "
              "0.74 m/s in any evaluation (the fastest: CMA-ES seed 1, 0.715). Two CMA-ES swarms of 8 for 30 "
              "iterations (cmaes2, 5.995), xNES (5.971) and SaDE (5.902) did worse than one CMA-ES of 60 "
              "generations, and worse than PCLPSO; single-swarm CLPSO 1 x 8 was last (5.370).",
        "1": "Both arms: the same walk, parameters, bounds, CLPSO/PSO coefficients of the swarm core and the same "
           "budget of positions (8 particles per iteration: PSO 1 x 8, PCLPSO 2 x 4, migration every 5 "
           "iterations). Positions outside the search range are counted but not evaluated (as in CLPSO), "
           "so evaluations can differ a little between arms. Paper: 0.56 m/s (PSO) and 0.65 m/s "
           "(multi-swarm), +16 %. Fig. 5 is x_f of Eq. 21 at every double support of the replay trial of each "
           "arm's best gait (`gaitswarm-agent trial --json`, a straight 10 s walk); Figs. 6-7 are "
           "the planned swing foot of each arm's best gait (`gaitswarm-agent plan`).",
        "2": "Both arms start from experiment 1's best multi-swarm gait (layered learning) with the same budget; "
           "the variable arm adds a1-a4 of Eq. 1 and the ends of the Eq. 2 ZMP ramp (p_xmin, p_xmax) to "
           "the optimized parameters. a1 and a2 keep the fast walk's bounds (configs/transfer/walk_fast_issue12.json, where its "
           "0.96 m/s gait was found); a3 and a4 are bounded so that each term alone moves the height by at most "
           "about 1 cm over a step. The paper's Table 2 polynomial lies outside these bounds (and is infeasible in the "
           "pendulum model near the step ends: c_z''(0) = 2 a2 = -17.6 m/s^2, so g + c_z'' < 0 there), so our Table 2 is not "
           "expected to resemble the paper's in a1-a4. Paper: 0.74 m/s.",
        "3": "Layered learning: each layer is a PCLPSO run whose base gait is the previous layer's best "
           "(the first: experiment 2's best gait). Layers: a sidestepping walk (Ds forward and 0.02 m to the "
           "left per step), a curving walk (Ds forward and 5 deg per step for 6 s), then the paper's two target "
           "points (objective `walk_targets`: each evaluation walks with goto's steering to a point 4 m away "
           "45 deg to the left and to one 4 m away 60 deg to the right, and scores the mean speed toward them, "
           "distance / time when reached within 12 s, else distance made good / 12 s, less 5 after a fall); "
           "the last layer adds the gait's limits D_lat (up to the paper's 0.04 m) and S_theta (up to 15 deg) "
           "to the search, which goto steers within. Each walk's "
           "path is in `turning-<angle>.csv`. The turning test walks the final "
           "gait with `gaitswarm-agent goto` to a target 15 m away from (-7.5, 0), the robot turned "
           "away from it by the initial angle; speed = 15 m / time as in the paper. One walk per angle: a fall "
           "anywhere on the 15 m ends it (an earlier full run of the same code with 30 iterations per layer, "
           "2026-12-16, reached the target at 45, 60 and 90 deg, 0.776, 0.535 and 0.762 m/s, and fell at 30 deg): "
           "the layered gait turns, but not yet reliably over 15 m.",
    }
    for n in EXPERIMENTS:
        d = os.path.join(results, f"exp{n}")
        parts.append(f"## {titles[n]}")
        if not os.path.exists(os.path.join(d, "meta.json")):
            parts.append(f"Not run yet: `scripts/experiments/experiment.sh {n} --quick` (quick) or `scripts/experiments/experiment.sh {n}` (full).")
            continue
        meta = read_json(os.path.join(d, "meta.json"))
        mode = "QUICK run (small budget; not a reproduction of the paper's numbers)" if meta["quick"] else "full run"
        parts.append(f"**{mode}.** Command: `scripts/experiments/experiment.sh {n}{' --quick' if meta['quick'] else ''}`; "
                     f"{meta.get('iterations')} iterations per run"
                     + (f", seeds {meta['seeds']}" if "seeds" in meta else "")
                     + (f", base gait from `{meta['base_gait_from']}`" if "base_gait_from" in meta else "")
                     + ". " + ("Full run not made yet: `scripts/experiments/experiment.sh %s` (see its --help for the time)." % n
                               if meta["quick"] else ""))
        parts.append(notes[n])
        for t in tables[n]:
            parts.append(md_of(os.path.join(d, t)))
        pngs = sorted(f for f in os.listdir(d) if f.endswith(".png"))
        if pngs:
            parts.append(" ".join(f'<img src="exp{n}/{f}" width="360" alt="{f}">' for f in pngs))
    with open(os.path.join(results, "README.md"), "w") as f:
        f.write("\n\n".join(parts) + "\n")
    say(f"wrote {os.path.join(results, 'README.md')}")



def main():
    ap = argparse.ArgumentParser(description="the paper's experiments (see scripts/experiments/experiment.sh --help)")
    ap.add_argument("n", choices=EXPERIMENTS)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--results", default=os.path.join(ROOT, "results"),
                    help="where earlier experiments' results are read from (layered learning)")
    ap.add_argument("--seeds", help="comma-separated seeds instead of the config's")
    ap.add_argument("--iterations", type=int, help="iterations instead of the mode's")
    ap.add_argument("--arms", help="experiment 1b: comma-separated arms of the config to run (default: all)")
    ap.add_argument("--no-run", action="store_true",
                    help="experiment 1b: start no run; replay and table the runs of the seeds and arms that finished")
    a = ap.parse_args()
    cfg_path = os.path.join(ROOT, "configs", "exp", f"exp{a.n}.json")
    cfg = read_json(cfg_path)
    if a.seeds:
        seeds = [int(x) for x in a.seeds.split(",")]
        cfg["seeds"] = cfg["seeds_quick"] = seeds
        cfg["seed"] = seeds[0]
    if a.iterations:
        cfg["iterations"] = {"quick": a.iterations, "full": a.iterations}
    out = os.path.abspath(a.out or os.path.join(ROOT, "results", f"exp{a.n}"))
    os.makedirs(out, exist_ok=True)
    build = os.path.abspath(a.build)
    t0 = time.time()
    say(f"experiment {a.n} ({'quick' if a.quick else 'full'}) into {out}")
    if a.n == "1":
        experiment1(cfg, cfg_path, out, a.quick, build)
    elif a.n == "1b":
        experiment1b(cfg, cfg_path, out, a.quick, build,
                     only_arms=a.arms.split(",") if a.arms else None, no_run=a.no_run)
    elif a.n == "2":
        experiment2(cfg, cfg_path, out, a.quick, build, os.path.abspath(a.results))
    else:
        experiment3(cfg, cfg_path, out, a.quick, build, os.path.abspath(a.results))
    if os.path.dirname(out) == os.path.abspath(a.results):
        write_readme(os.path.abspath(a.results))
    say(f"experiment {a.n} done in {time.time() - t0:.0f} s; tables and figures in {out}")


if __name__ == "__main__":
    main()
