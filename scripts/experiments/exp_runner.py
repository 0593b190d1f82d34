"""Running: an optimisation through scripts/run.sh, the arms' run configs, a gaitswarm-sim of its own for replays, the real-server trial."""
import copy
import csv
import gzip
import json
import os
import shutil
import re
import signal
import subprocess
import sys
import time

from exp_common import ROOT, TRIAL_LINE, read_history, read_json, say, write_json

sys.path.insert(0, os.path.join(ROOT, "scripts", "lib"))
import gs_agent  # noqa: E402  (scripts/lib: the agent's JSON lines)
import gs_formats  # noqa: E402  (scripts/lib: the trial result's versions)
import servers  # noqa: E402  (scripts/lib: a real rcssserver3d per trial)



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
    c.pop("refine", None)  # run.sh's second stage: an experiment's budget is its iterations alone
    c.pop("validate", None)  # run.sh's validation stage: an experiment reports its search's best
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
        return gs_agent.json_lines(self.agent, sub, extra + self.args(), "experiment", ok=ok)[0]

    def trial(self, gait):
        return gs_formats.trial(self.json_lines("trial", ["--gait", gait])[-1])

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
    if rdir is None:
        return None
    server = servers.start_rcss(rdir, "free")
    try:
        cmd = [os.path.join(build, "agent", "gaitswarm-agent"), "trial", "--gait", gait, "--duration", "10", "--json",
               "--log-level", "warn",
               *server.agent_flags()]
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
        rows = [json.loads(x) for x in p.stdout.splitlines() if x.startswith("{")]
        return gs_formats.trial(rows[-1]) if rows else {"error": (p.stderr.strip().splitlines() or ["no output"])[-1][:200]}
    finally:
        server.stop()
