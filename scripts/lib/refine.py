#!/usr/bin/python3
"""The refine stage of scripts/run.sh (a run config's "refine" key): a second search in a smaller
box around the first stage's best (that best one of its particles, the others fresh), after the first
has converged.

  refine.py check CONFIG                       exit 0 when CONFIG has a valid "refine", 1 when it has
                                               none; a bad one: exit 2 naming the key
  refine.py budget CONFIG [MINUTES]           prints the wall budget (MINUTES, else stop.wall_seconds;
                                               0: none), the first stage's share of it, s, and its
                                               number of starts (starts_within)
  refine.py start CONFIG K OUT                 writes start K's config (of refine.starts, 1-based) to
                                               OUT: CONFIG without "refine", its seed + 100 (K - 1)
  refine.py best DIR...                        prints the DIR whose best.json is the best (by sense)
  refine.py stage2 CONFIG STAGE1 OUT SECONDS   writes the second stage's config to OUT: CONFIG without
                                               "refine", each parameter's range box * its width around
                                               STAGE1/best.json's value (clipped to the range), the
                                               stage's iterations and seed, SECONDS of wall time
                                               (0: none)
  refine.py merge OUT STAGE1... STAGE2         OUT/history.jsonl: the stages' lines one after the
                                               other (the first stage's starts, then the second),
                                               each folder's round, iteration, evaluations, positions
                                               and seconds counted on from the end of the one before,
                                               each line with "stage" (and "start", of several);
                                               OUT/best.json: the best of them (with "stage")

"refine": {"after": 0.45, "box": 0.3, "iterations": 150, "seed": 2, "starts": 1, "start_seconds": 0, "keep_best": true}
  after       the first stage's share of the wall budget (stop.wall_seconds or run.sh --minutes), (0, 1)
  box         the second stage's range per parameter, as a fraction of the first's, (0, 1]
  iterations  the second stage's iterations (its inertia falls w0 -> w1 over them)
  seed        the second stage's run seed (default: the first's + 1)
  starts      searches in the first stage, one after another, each with its share of the first stage's
              time and its own seed (the config's + 100 per start); the second stage refines around the
              best of them (1..6, default 1: a run's first minutes decide much of where it converges)
  start_seconds  the least time a start gets: fewer starts when the first stage is shorter than
              starts * start_seconds (run.sh --minutes 5 with configs/walk_fast.json: one), default 0
  keep_best   the second stage's particle 0 of swarm 0 starts at the first stage's best (the run
              config's "start_position"), the others fresh in the box (default true; false: all fresh)
  trial       objective_config.trial keys of the second stage's own (perturb's merged key by key),
              e.g. {"repeats": 6, "perturb": {"seed": 2000}}: more trials on seeds the first stage's
              best was not chosen on, so that the refine stage climbs walks, not lucky scores
"""
import json
import os
import sys

KEYS = {"after", "box", "iterations", "seed", "starts", "start_seconds", "keep_best", "trial", "comment"}


def fail(msg):
    print(f"refine: {msg}", file=sys.stderr)
    sys.exit(2)


def read_refine(config):
    r = config.get("refine")
    if r is None:
        return None
    if not isinstance(r, dict):
        fail("\"refine\" must be an object {after, box, iterations[, seed]}")
    for k in r:
        if k not in KEYS:
            fail(f"refine.{k}: unknown key (after, box, iterations, seed, starts, start_seconds, keep_best, trial, comment)")
    num = lambda v: isinstance(v, (int, float)) and not isinstance(v, bool)
    if not (num(r.get("after")) and 0 < r["after"] < 1):
        fail(f"refine.after = {r.get('after')!r} must be a number in (0, 1): the first stage's share of the wall time")
    if not (num(r.get("box")) and 0 < r["box"] <= 1):
        fail(f"refine.box = {r.get('box')!r} must be a number in (0, 1]: the second stage's range per parameter")
    if not (isinstance(r.get("iterations"), int) and not isinstance(r["iterations"], bool) and r["iterations"] >= 1):
        fail(f"refine.iterations = {r.get('iterations')!r} must be a whole number >= 1")
    if "seed" in r and not (isinstance(r["seed"], int) and r["seed"] >= 0):
        fail(f"refine.seed = {r['seed']!r} must be a whole number >= 0")
    if "starts" in r and not (isinstance(r["starts"], int) and not isinstance(r["starts"], bool) and 1 <= r["starts"] <= 6):
        fail(f"refine.starts = {r['starts']!r} must be a whole number in 1..6")
    if "start_seconds" in r and not (num(r["start_seconds"]) and r["start_seconds"] >= 0):
        fail(f"refine.start_seconds = {r['start_seconds']!r} must be a number of seconds >= 0")
    if "keep_best" in r and not isinstance(r["keep_best"], bool):
        fail(f"refine.keep_best = {r['keep_best']!r} must be true or false")
    if "trial" in r:
        if not isinstance(r["trial"], dict):
            fail(f"refine.trial = {r['trial']!r} must be an object of objective_config.trial keys")
        if "perturb" in r["trial"] and not isinstance(r["trial"]["perturb"], dict):
            fail(f"refine.trial.perturb = {r['trial']['perturb']!r} must be an object")
    if config.get("algorithm", "clpso") not in ("clpso", "pso"):
        fail(f"refine works with the particle algorithms (clpso, pso), not '{config.get('algorithm')}'")
    return r


def starts_within(r, first):
    """The first stage's starts: refine.starts, fewer when its time `first` (s; 0: none) gives
    each less than refine.start_seconds, at least 1."""
    starts, least = r.get("starts", 1), r.get("start_seconds", 0)
    if first > 0 and least > 0:
        starts = min(starts, int(first // least))
    return max(1, starts)


def box_around(p, x, fraction):
    """Parameter `p` ({"name", "lower", "upper", ...}) with its range cut to `fraction` of its width
    around the value x; the box keeps its width at a bound: it is moved inside rather than cut."""
    lo, hi = p["lower"], p["upper"]
    half = 0.5 * fraction * (hi - lo)
    a = min(max(lo, x - half), hi - 2 * half)
    q = {k: v for k, v in p.items() if k not in ("init_lower", "init_upper")}
    q["lower"], q["upper"] = a, a + 2 * half
    return q


def stage2(config, stage1, seconds):
    r = read_refine(config)
    best = json.load(open(os.path.join(stage1, "best.json")))
    at = dict(zip(best["names"], best["position"]))
    c = {k: v for k, v in config.items() if k != "refine"}
    c["parameters"] = []
    for p in config["parameters"]:
        c["parameters"].append(box_around(p, at[p["name"]], r["box"]))
    if r.get("keep_best", True):
        # inside its box by construction (box_around keeps x within it), so the master takes it
        c["start_position"] = {p["name"]: at[p["name"]] for p in config["parameters"]}
    c["iterations"] = r["iterations"]
    c["seed"] = r.get("seed", config.get("seed", 1) + 1)
    if "trial" in r:
        # the refine stage's own trials (e.g. more repeats on other seeds): its keys over
        # objective_config.trial's, perturb's key by key (the master checks them)
        oc = json.loads(json.dumps(config.get("objective_config") or {}))
        trial = oc.setdefault("trial", {})
        for k, v in r["trial"].items():
            if k == "perturb":
                trial["perturb"] = {**(trial.get("perturb") or {}), **v}
            else:
                trial[k] = v
        c["objective_config"] = oc
    c["stop"] = dict(config.get("stop", {}))
    c["stop"]["wall_seconds"] = seconds if seconds > 0 else None
    c["comment"] = (f"the refine stage of {config.get('comment', 'a run')[:60]}...: each range {r['box']} of the "
                    f"first stage's around its best (F {best['fitness']:.4g})")
    return c


def better(a, b, sense):
    """Whether fitness a beats b: a walk's F is maximised, a benchmark's f minimised ("sense")."""
    return a > b if sense == "maximised" else a < b


def read_best(d):
    p = os.path.join(d, "best.json")
    return json.load(open(p)) if os.path.exists(p) else None


def best_dir(dirs):
    """The folder of `dirs` whose best.json is the best, or None when none has one."""
    found = None
    for d in dirs:
        b = read_best(d)
        if b is not None and (found is None or better(b["fitness"], found[1]["fitness"], b.get("sense"))):
            found = (d, b)
    return found[0] if found else None


def merge(out, firsts, s2):
    """Merges the first stage's folders `firsts` (its starts, in order) and the second stage's."""
    folders = [(1, k + 1, d) for k, d in enumerate(firsts)] + [(2, None, s2)]
    several = len(firsts) > 1
    lines = []
    keys = ("round", "iteration", "evaluations", "positions", "seconds")
    last = {k: 0 for k in keys}
    offsets = []
    for stage, start, d in folders:
        offset = dict(last)
        offsets.append(offset)
        path = os.path.join(d, "history.jsonl")
        if not os.path.exists(path):
            continue
        rows = [json.loads(l) for l in open(path) if l.strip()]
        for h in rows:
            for k in keys:
                if k in h and isinstance(h[k], (int, float)):
                    h[k] = h[k] + offset[k]
            h["stage"] = stage
            if several and start is not None:
                h["start"] = start
            lines.append(h)
        if rows:
            last = {k: rows[-1].get(k, last[k]) for k in keys}
    # gBest over the whole run: each start and the second stage begin afresh, so a line carries
    # the best gBest of all lines up to it
    best_line = None
    for h in lines:
        if best_line is None or better(h["gbest_fitness"], best_line["gbest_fitness"], h.get("sense")):
            best_line = h
        elif h is not best_line:
            for k in [k for k in best_line if k.startswith("gbest_") and k != "gbest_change"]:
                h[k] = best_line[k]
    with open(os.path.join(out, "history.jsonl"), "w") as f:
        for h in lines:
            f.write(json.dumps(h) + "\n")
    chosen = None
    for (stage, start, d), offset in zip(folders, offsets):
        b = read_best(d)
        if b is None:
            continue
        b["stage"] = stage
        if several and start is not None:
            b["start"] = start
        # counted over the whole run, as the history's lines
        for k in ("round", "iteration", "evaluations"):
            if isinstance(b.get(k), int):
                b[k] += int(offset[k])
        if chosen is None or better(b["fitness"], chosen["fitness"], b.get("sense")):
            chosen = b
    if chosen is None:
        fail(f"none of {', '.join(d for _, _, d in folders)} has a best.json")
    with open(os.path.join(out, "best.json"), "w") as f:
        json.dump(chosen, f, indent=1)
    return chosen


def main():
    if len(sys.argv) == 2 and sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        return
    if len(sys.argv) < 3:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    cmd = sys.argv[1]
    if cmd == "check":
        sys.exit(0 if read_refine(json.load(open(sys.argv[2]))) else 1)
    if cmd == "budget" and len(sys.argv) in (3, 4):
        config = json.load(open(sys.argv[2]))
        r = read_refine(config)
        minutes = sys.argv[3] if len(sys.argv) == 4 else ""
        budget = float(minutes) * 60 if minutes else ((config.get("stop") or {}).get("wall_seconds") or 0)
        first = float(budget) * (r["after"] if r else 1.0)
        print(f"{float(budget):g} {first:g} {starts_within(r or {}, first)}")
        return
    if cmd == "start" and len(sys.argv) == 5:
        config = json.load(open(sys.argv[2]))
        read_refine(config)
        k = int(sys.argv[3])
        c = {key: v for key, v in config.items() if key != "refine"}
        c["seed"] = config.get("seed", 1) + 100 * (k - 1)
        with open(sys.argv[4], "w") as f:
            json.dump(c, f, indent=1)
        return
    if cmd == "best" and len(sys.argv) >= 3:
        d = best_dir(sys.argv[2:])
        if d is None:
            fail(f"none of {', '.join(sys.argv[2:])} has a best.json")
        print(d)
        return
    if cmd == "stage2" and len(sys.argv) == 6:
        c = stage2(json.load(open(sys.argv[2])), sys.argv[3], float(sys.argv[5]))
        with open(sys.argv[4], "w") as f:
            json.dump(c, f, indent=1)
        return
    if cmd == "merge" and len(sys.argv) >= 5:
        b = merge(sys.argv[2], sys.argv[3:-1], sys.argv[-1])
        start = f", start {b['start']}" if "start" in b else ""
        print(f"refine: the best is stage {b['stage']}'s{start} (F {b['fitness']:.6g})")
        return
    print(__doc__, file=sys.stderr)
    sys.exit(2)


if __name__ == "__main__":
    main()
