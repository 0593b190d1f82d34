#!/usr/bin/python3
"""The validation stage of scripts/run.sh (a run config's "validate" key): the run's best few gaits
walked again, each in many disturbed trials on seeds the search never saw, and the one that walks
best there chosen. A search keeps the best of thousands of noisy scores: its gBest is as much the
luckiest as the best (a gait that falls in one start of five can pass a 3-trial evaluation), and
its walk on a real server starts in states the search did not try.

  validate.py check CONFIG            exit 0 when CONFIG has a valid "validate", 1 when it has none;
                                      a bad one: exit 2 naming the key
  validate.py run CONFIG RUN BUILD    the candidates of RUN (the distinct gBests of its searches:
                                      each stage's and start's best first, then the rest by F),
                                      their trials on fresh gaitswarm-sims
                                      of BUILD, RUN/validation/ (a gait file per candidate and its
                                      trials), RUN/validation.jsonl (a line per candidate) and
                                      RUN/validated.json (the chosen one, gaitswarm.best with
                                      "validation")

"validate": {"candidates": 12, "trials": 30, "seed": 5000, "start": "move", "jobs": 2}
  candidates  how many of the run's distinct gBests to walk again (1..50, default 12)
  trials      disturbed trials per candidate (1..200, default 30)
  seed        the first trial's perturbation seed (trial i uses seed + i; default 5000: the
              search's own seeds are objective_config.trial.perturb.seed + repeat)
  start       "move" (default: set down while moving, as a real rcssserver3d places a robot) or
              "reset" (standing still, gaitswarm-sim's trainer reset)
  jobs        candidates walked at once, each on its own server (default 2)
The trials take the evaluation's perturbation (objective_config.trial.perturb: heading_deg, delay,
gyro_jitter_deg, jolt, clock_step), settle, duration, start pose and fitness weights, so that their
F is the evaluation's F on other seeds. The chosen candidate has the highest mean F (falls weigh
in through f_falling); validation.jsonl gives each one's mean F, speed, slowest walk and falls.
"""
import concurrent.futures
import json
import os
import statistics as st
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import servers  # noqa: E402

KEYS = {"candidates", "trials", "seed", "start", "jobs", "comment"}
# objective_config.trial keys that a trial on the command line takes as --key (their units agree)
TRIAL_FLAGS = ("duration", "settle", "x", "y", "gamma1", "gamma2", "gamma3", "shake_threshold", "shake_penalty",
               "fall_penalty", "infeasible_penalty", "overspeed_penalty", "overspeed_limit", "limit_penalty",
               "zmp_miss_penalty", "zmp_miss_allowed", "kp", "start_hold", "start_shift", "ramp_steps", "forward",
               "lateral")
PERTURB_FLAGS = {"heading_deg": "--perturb-heading", "delay": "--perturb-delay", "jolt": "--perturb-jolt",
                 "gyro_jitter_deg": "--perturb-gyro-jitter", "clock_step": "--perturb-clock-step"}


def fail(msg):
    print(f"validate: {msg}", file=sys.stderr)
    sys.exit(2)


def whole(v, lo, hi):
    return isinstance(v, int) and not isinstance(v, bool) and lo <= v <= hi


def read_validate(config):
    v = config.get("validate")
    if v is None:
        return None
    if not isinstance(v, dict):
        fail("\"validate\" must be an object {candidates, trials, seed, start, jobs}")
    for k in v:
        if k not in KEYS:
            fail(f"validate.{k}: unknown key (candidates, trials, seed, start, jobs, comment)")
    if "candidates" in v and not whole(v["candidates"], 1, 50):
        fail(f"validate.candidates = {v['candidates']!r} must be a whole number in 1..50")
    if "trials" in v and not whole(v["trials"], 1, 200):
        fail(f"validate.trials = {v['trials']!r} must be a whole number in 1..200")
    if "seed" in v and not whole(v["seed"], 1, 2**53):
        fail(f"validate.seed = {v['seed']!r} must be a whole number >= 1")
    if v.get("start", "move") not in ("move", "reset"):
        fail(f"validate.start = {v['start']!r} must be \"move\" or \"reset\"")
    if "jobs" in v and not whole(v["jobs"], 1, 16):
        fail(f"validate.jobs = {v['jobs']!r} must be a whole number in 1..16")
    if config.get("objective") != "walk_forward":
        fail(f"validate walks gaits: objective '{config.get('objective')}' is not walk_forward")
    trial = (config.get("objective_config") or {}).get("trial") or {}
    for k in ("targets", "hold_line", "turn_deg", "heading_deg"):
        if trial.get(k):
            fail(f"validate walks the plain forward trial: objective_config.trial.{k} is not supported")
    return {"candidates": 12, "trials": 30, "seed": 5000, "start": "move", "jobs": 2, **v}


def histories(run):
    """RUN's searches as (stage, start, history path): a refine run's stage-1/start-k/ (or stage-1/)
    and stage-2/ folders, each its own search (the merged history.jsonl carries an earlier start's
    gBest on over a later start's own); else RUN/history.jsonl."""
    found = []
    s1 = os.path.join(run, "stage-1")
    if os.path.isdir(s1):
        starts = sorted((int(d[len("start-"):]), d) for d in os.listdir(s1)
                        if d.startswith("start-") and d[len("start-"):].isdigit())
        if starts:
            found += [(1, k, os.path.join(s1, d, "history.jsonl")) for k, d in starts]
        else:
            found.append((1, None, os.path.join(s1, "history.jsonl")))
        found.append((2, None, os.path.join(run, "stage-2", "history.jsonl")))
    else:
        found.append((None, None, os.path.join(run, "history.jsonl")))
    return [f for f in found if os.path.exists(f[2])]


def candidates(run, n):
    """The distinct gBests of RUN's searches, n in all: each search's best first (so that a refine
    stage's chain of near copies does not crowd out the other starts), best by F first, then the
    rest by F. Each: {"position", "F", "speed", "falls", "stage", "start", "round"}."""
    seen = {}
    for stage, start, path in histories(run):
        with open(path) as f:
            rows = [json.loads(l) for l in f if l.strip()]
        for h in rows:
            pos = h.get("gbest_position")
            if not pos or tuple(pos) in seen:
                continue
            m = h.get("gbest_measures") or {}
            seen[tuple(pos)] = {"position": pos, "F": h["gbest_fitness"], "speed": m.get("speed"),
                                "falls": m.get("falls"), "stage": stage, "start": start, "round": h.get("round")}
    ranked = sorted(seen.values(), key=lambda c: -c["F"])
    heads, rest, groups = [], [], set()
    for c in ranked:
        g = (c["stage"], c["start"])
        (rest if g in groups else heads).append(c)
        groups.add(g)
    return (heads + rest)[:n]


def trial_flags(config, v):
    """The trial command's flags that make its F the evaluation's (objective_config.trial)."""
    trial = (config.get("objective_config") or {}).get("trial") or {}
    flags = []
    for k in TRIAL_FLAGS:
        if k in trial and trial[k] is not None:
            flags += ["--" + k.replace("_", "-"), repr(float(trial[k]))]
    perturb = trial.get("perturb") or {}
    for k, flag in PERTURB_FLAGS.items():
        # the trial command's own defaults are not the evaluation's: every amplitude is given
        flags += [flag, repr(float(perturb.get(k, 0.0)))]
    if v["start"] == "move":
        flags.append("--move-start")
    return flags


def walk(build, gait, flags, v, out):
    """One candidate's trials on a fresh gaitswarm-sim: its rows (gaitswarm.trial JSON)."""
    server = servers.start_sim(build, "free")
    try:
        agent = os.path.join(build, "agent", "gaitswarm-agent")
        cmd = [agent, "trial", "--gait", gait, "--trials", str(v["trials"]), "--perturb-seed", str(v["seed"]),
               "--json", "--log-level", "warn", *flags, *server.agent_flags()]
        timeout = 60 + 10 * v["trials"]
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, check=False)
    finally:
        server.stop()
    rows = [json.loads(l) for l in r.stdout.splitlines() if l.startswith("{")]
    with open(out, "w") as f:
        for row in rows:
            f.write(json.dumps(row) + "\n")
    if len(rows) != v["trials"]:
        err = (r.stderr.strip().splitlines() or ["no output"])[-1][:300]
        raise RuntimeError(f"{gait}: {len(rows)} of {v['trials']} trials ({err})")
    return rows


def run(config_path, run_dir, build):
    with open(config_path) as f:
        config = json.load(f)
    v = read_validate(config)
    if v is None:
        fail(f"{config_path} has no \"validate\"")
    with open(os.path.join(run_dir, "best.json")) as f:
        best = json.load(f)
    names = best["names"]
    cands = candidates(run_dir, v["candidates"])
    if not cands:
        fail(f"{run_dir}/history.jsonl has no gBest to validate")
    folder = os.path.join(run_dir, "validation")
    os.makedirs(folder, exist_ok=True)
    flags = trial_flags(config, v)
    gaits = []
    for k, c in enumerate(cands):
        g = dict(best["gait"])
        g.update(zip(names, c["position"]))
        path = os.path.join(folder, f"candidate-{k + 1}.json")
        with open(path, "w") as f:
            json.dump({"gait": g, "names": names, "position": c["position"]}, f, indent=1)
        gaits.append(path)
    print(f"validate: {len(cands)} candidates x {v['trials']} disturbed trials (seeds {v['seed']}.., "
          f"{v['start']} start), {v['jobs']} at a time", flush=True)
    results = [None] * len(cands)
    with concurrent.futures.ThreadPoolExecutor(max_workers=v["jobs"]) as pool:
        futures = {pool.submit(walk, build, g, flags, v, g.replace(".json", "-trials.jsonl")): k
                   for k, g in enumerate(gaits)}
        for fut in concurrent.futures.as_completed(futures):
            k = futures[fut]
            c = cands[k]
            try:
                rows = fut.result()
            except (RuntimeError, subprocess.TimeoutExpired) as e:
                print(f"validate: candidate {k + 1} failed: {e}", file=sys.stderr)
                continue
            sp = [r["speed"] for r in rows]
            results[k] = {"candidate": k + 1, "gait": os.path.relpath(gaits[k], run_dir),
                          "search": {key: c[key] for key in ("F", "speed", "falls", "stage", "start", "round")},
                          "trials": len(rows), "seed": v["seed"], "start": v["start"],
                          "F": st.mean(r["F"] for r in rows), "speed": st.mean(sp), "speed_min": min(sp),
                          "falls": sum(1 for r in rows if r.get("fell"))}
            r = results[k]
            where = f"stage {c['stage']}" + (f" start {c['start']}" if c["start"] else "") if c["stage"] else "the search"
            print(f"validate: candidate {k + 1:2d} ({where}, round {c['round']}, search F {c['F']:.3f}): "
                  f"F {r['F']:.3f}, {r['speed']:.3f} m/s (slowest {r['speed_min']:.3f}), falls {r['falls']}/{r['trials']}",
                  flush=True)
    done = [r for r in results if r]
    if not done:
        fail("no candidate finished its trials")
    with open(os.path.join(run_dir, "validation.jsonl"), "w") as f:
        for r in done:
            f.write(json.dumps(r) + "\n")
    chosen = max(done, key=lambda r: r["F"])
    c = cands[chosen["candidate"] - 1]
    out = dict(best)
    out["position"] = c["position"]
    with open(gaits[chosen["candidate"] - 1]) as f:
        out["gait"] = json.load(f)["gait"]
    out["fitness"] = c["F"]
    out["measures"] = {"speed": c["speed"], "falls": c["falls"]}
    out["speed"] = c["speed"]  # its speed in the search's trials, as best.json's (the validation's below)
    for key in ("stage", "start", "round"):
        out.pop(key, None)
        if c[key] is not None:
            out[key] = c[key]
    for key in ("iteration", "evaluations"):
        out.pop(key, None)  # those of the search's best, not of this one
    out["validation"] = {k: chosen[k] for k in ("candidate", "trials", "seed", "start", "F", "speed", "speed_min", "falls")}
    out["validation"]["of"] = len(done)
    with open(os.path.join(run_dir, "validated.json"), "w") as f:
        json.dump(out, f, indent=1)
    print(f"validate: chose candidate {chosen['candidate']}: F {chosen['F']:.3f}, {chosen['speed']:.3f} m/s, "
          f"falls {chosen['falls']}/{chosen['trials']} (the search's best: F {best['fitness']:.3f})")


def main():
    if len(sys.argv) == 2 and sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        return
    if len(sys.argv) == 3 and sys.argv[1] == "check":
        with open(sys.argv[2]) as f:
            config = json.load(f)
        sys.exit(0 if read_validate(config) else 1)
    if len(sys.argv) == 5 and sys.argv[1] == "run":
        run(*sys.argv[2:])
        return
    print(__doc__, file=sys.stderr)
    sys.exit(2)


if __name__ == "__main__":
    main()
