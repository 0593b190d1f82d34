#!/usr/bin/python3
"""The refine stage of scripts/run.sh (a run config's "refine" key): a second search in a smaller
box around the first stage's best, with fresh particles, after the first has converged.

  refine.py check CONFIG                       exit 0 when CONFIG has a valid "refine", 1 when it has
                                               none; a bad one: exit 2 naming the key
  refine.py budget CONFIG [MINUTES]           prints the wall budget (MINUTES, else stop.wall_seconds;
                                               0: none) and the first stage's share of it, s
  refine.py stage2 CONFIG STAGE1 OUT SECONDS   writes the second stage's config to OUT: CONFIG without
                                               "refine", each parameter's range box * its width around
                                               STAGE1/best.json's value (clipped to the range), the
                                               stage's iterations and seed, SECONDS of wall time
                                               (0: none)
  refine.py merge OUT STAGE1 STAGE2            OUT/history.jsonl: both stages' lines, the second's
                                               round, iteration, evaluations, positions and seconds
                                               counted on from the first's end, each with "stage";
                                               OUT/best.json: the better stage's (with "stage")

"refine": {"after": 0.45, "box": 0.3, "iterations": 150, "seed": 2}
  after       the first stage's share of the wall budget (stop.wall_seconds or run.sh --minutes), (0, 1)
  box         the second stage's range per parameter, as a fraction of the first's, (0, 1]
  iterations  the second stage's iterations (its inertia falls w0 -> w1 over them)
  seed        the second stage's run seed (default: the first's + 1)
"""
import json
import os
import sys

KEYS = {"after", "box", "iterations", "seed", "comment"}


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
            fail(f"refine.{k}: unknown key (after, box, iterations, seed, comment)")
    num = lambda v: isinstance(v, (int, float)) and not isinstance(v, bool)
    if not (num(r.get("after")) and 0 < r["after"] < 1):
        fail(f"refine.after = {r.get('after')!r} must be a number in (0, 1): the first stage's share of the wall time")
    if not (num(r.get("box")) and 0 < r["box"] <= 1):
        fail(f"refine.box = {r.get('box')!r} must be a number in (0, 1]: the second stage's range per parameter")
    if not (isinstance(r.get("iterations"), int) and not isinstance(r["iterations"], bool) and r["iterations"] >= 1):
        fail(f"refine.iterations = {r.get('iterations')!r} must be a whole number >= 1")
    if "seed" in r and not (isinstance(r["seed"], int) and r["seed"] >= 0):
        fail(f"refine.seed = {r['seed']!r} must be a whole number >= 0")
    if config.get("algorithm", "clpso") not in ("clpso", "pso"):
        fail(f"refine works with the particle algorithms (clpso, pso), not '{config.get('algorithm')}'")
    return r


def stage2(config, stage1, seconds):
    r = read_refine(config)
    best = json.load(open(os.path.join(stage1, "best.json")))
    at = dict(zip(best["names"], best["position"]))
    c = {k: v for k, v in config.items() if k != "refine"}
    c["parameters"] = []
    for p in config["parameters"]:
        lo, hi = p["lower"], p["upper"]
        half = 0.5 * r["box"] * (hi - lo)
        x = at[p["name"]]
        # the box keeps its width at a bound: it is moved inside rather than cut
        a = min(max(lo, x - half), hi - 2 * half)
        q = {k: v for k, v in p.items() if k not in ("init_lower", "init_upper")}
        q["lower"], q["upper"] = a, a + 2 * half
        c["parameters"].append(q)
    c["iterations"] = r["iterations"]
    c["seed"] = r.get("seed", config.get("seed", 1) + 1)
    c["stop"] = dict(config.get("stop", {}))
    c["stop"]["wall_seconds"] = seconds if seconds > 0 else None
    c["comment"] = (f"the refine stage of {config.get('comment', 'a run')[:60]}...: each range {r['box']} of the "
                    f"first stage's around its best (F {best['fitness']:.4g})")
    return c


def merge(out, s1, s2):
    lines = []
    last = {"round": 0, "iteration": 0, "evaluations": 0, "positions": 0, "seconds": 0.0}
    for stage, d in ((1, s1), (2, s2)):
        path = os.path.join(d, "history.jsonl")
        if not os.path.exists(path):
            continue
        offset = dict(last)
        rows = [json.loads(l) for l in open(path) if l.strip()]
        for h in rows:
            for k in ("round", "iteration", "evaluations", "positions", "seconds"):
                if k in h and isinstance(h[k], (int, float)):
                    h[k] = h[k] + offset[k]
            h["stage"] = stage
            lines.append(h)
        if rows:
            last = {k: rows[-1].get(k, last[k]) for k in last}
    # gBest over the whole run: the second stage starts afresh, so its lines carry the better
    # gBest of both (a walk's F is maximised, a benchmark's f minimised: "sense")
    def better(a, b, sense):
        return a > b if sense == "maximised" else a < b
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
    bests = []
    for stage, d in ((1, s1), (2, s2)):
        p = os.path.join(d, "best.json")
        if os.path.exists(p):
            b = json.load(open(p))
            b["stage"] = stage
            bests.append(b)
    if not bests:
        fail(f"neither {s1} nor {s2} has a best.json")
    b = bests[0]
    for other in bests[1:]:
        if better(other["fitness"], b["fitness"], other.get("sense")):
            b = other
    if b["stage"] == 2 and len(bests) == 2:
        # counted over the whole run, as the history's lines
        first = bests[0]
        for k in ("round", "iteration", "evaluations"):
            if isinstance(b.get(k), int) and isinstance(first.get(k), int):
                b[k] += first[k]
    with open(os.path.join(out, "best.json"), "w") as f:
        json.dump(b, f, indent=1)
    return b


def main():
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
        print(f"{float(budget):g} {float(budget) * (r['after'] if r else 1.0):g}")
        return
    if cmd == "stage2" and len(sys.argv) == 6:
        c = stage2(json.load(open(sys.argv[2])), sys.argv[3], float(sys.argv[5]))
        with open(sys.argv[4], "w") as f:
            json.dump(c, f, indent=1)
        return
    if cmd == "merge" and len(sys.argv) == 5:
        b = merge(sys.argv[2], sys.argv[3], sys.argv[4])
        print(f"refine: the best is stage {b['stage']}'s (F {b['fitness']:.6g})")
        return
    print(__doc__, file=sys.stderr)
    sys.exit(2)


if __name__ == "__main__":
    main()
