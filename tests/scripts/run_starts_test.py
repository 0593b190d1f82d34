#!/usr/bin/python3
"""scripts/run.sh end to end with a refine stage whose first stage has two starts (refine.starts):
the fast walk cut to 2 x 2 particles, 2 s trials and a few iterations, no wall budget (each stage
runs its iterations), then the validation stage. What must hold: each start its own folder and
seed, the refine box around the better start's best, one history over all three searches counted
on from one to the next, the run's best the best of them; and the validation's trials, on the
evaluation's own seeds here, give the run's best its evaluation's F again on a fresh server (the
move start included; to the last digits of a walk), validated.json the better-walking candidate.
usage: run_starts_test.py BUILD_DIR"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = sys.argv.pop(1) if len(sys.argv) > 1 else os.path.join(ROOT, "build")


def read(path):
    with open(path) as f:
        return json.load(f)


class RunStarts(unittest.TestCase):
    def test_two_starts_then_the_refine_stage(self):
        with tempfile.TemporaryDirectory() as d:
            c = read(os.path.join(ROOT, "configs", "walk_fast.json"))
            c.update({"swarms": 2, "particles": 2, "iterations": 2, "seed": 5,
                      "stop": {"target_fitness": None, "wall_seconds": None},
                      "refine": {"after": 0.5, "box": 0.3, "iterations": 1, "seed": 9, "starts": 2},
                      "validate": {"candidates": 2, "trials": 1, "seed": 1000, "start": "move", "jobs": 1}})
            c["objective_config"]["trial"].update({"duration": 2, "repeats": 1, "settle": 0.5, "start": "move"})
            self.assertEqual(c["objective_config"]["trial"]["perturb"]["seed"], 1000)
            config = os.path.join(d, "config.json")
            with open(config, "w") as f:
                json.dump(c, f)
            out = os.path.join(d, "run")
            r = subprocess.run([os.path.join(ROOT, "scripts", "run.sh"), "--config", config, "--out", out],
                               env=dict(os.environ, BUILD_DIR=BUILD), capture_output=True, text=True, timeout=900)
            self.assertEqual(r.returncode, 0, r.stdout[-3000:] + r.stderr[-2000:])
            self.assertIn("stage 1 of 2, start 2 of 2", r.stdout)
            # each start a search of its own with its own seed
            starts = [os.path.join(out, "stage-1", f"start-{k}") for k in (1, 2)]
            self.assertEqual([read(s + ".json")["seed"] for s in starts], [5, 105])
            bests = [read(os.path.join(s, "best.json")) for s in starts]
            better = max((0, 1), key=lambda k: bests[k]["fitness"])
            self.assertIn(f"the best start is start-{better + 1}", r.stdout)
            # the refine stage's box: 0.3 of each range around the better start's best
            s2 = read(os.path.join(out, "stage-2.json"))
            self.assertEqual((s2["seed"], s2["iterations"]), (9, 1))
            at = dict(zip(bests[better]["names"], bests[better]["position"]))
            full = {p["name"]: p for p in c["parameters"]}
            for p in s2["parameters"]:
                width = full[p["name"]]["upper"] - full[p["name"]]["lower"]
                self.assertAlmostEqual(p["upper"] - p["lower"], 0.3 * width, places=9)
                self.assertLessEqual(p["lower"], at[p["name"]] + 1e-12)
                self.assertGreaterEqual(p["upper"], at[p["name"]] - 1e-12)
            # and its particle 0 of swarm 0 starts at that best (the master took the config: the stage ran)
            self.assertEqual(s2["start_position"], at)
            # one history: start 1, start 2, the refine stage, counters rising throughout
            with open(os.path.join(out, "history.jsonl")) as f:
                h = [json.loads(l) for l in f]
            tags = [(x["stage"], x.get("start")) for x in h]
            self.assertEqual(sorted(set(tags)), [(1, 1), (1, 2), (2, None)])
            self.assertEqual(tags, sorted(tags, key=lambda t: (t[0], t[1] or 0)))
            evaluations = [x["evaluations"] for x in h]
            self.assertEqual(evaluations, sorted(evaluations))
            self.assertGreater(evaluations[-1], max(b["evaluations"] for b in bests))
            gbest = [x["gbest_fitness"] for x in h]
            self.assertEqual(gbest, sorted(gbest))
            # the run's best is the best of the three searches
            run_best = read(os.path.join(out, "best.json"))
            s2_best = read(os.path.join(out, "stage-2", "best.json"))
            self.assertEqual(run_best["fitness"], max(bests[better]["fitness"], s2_best["fitness"]))
            self.assertEqual(run_best["fitness"], gbest[-1])
            for k in (1, 2):
                self.assertTrue(os.path.exists(os.path.join(out, "logs", f"master-stage-1-start-{k}.log")))
            self.assertTrue(os.path.exists(os.path.join(out, "convergence.png")))
            # the validation stage: the run's best first (the best of its search), then another search's best
            with open(os.path.join(out, "validation.jsonl")) as f:
                v = [json.loads(l) for l in f]
            self.assertEqual(sorted(x["candidate"] for x in v), [1, 2])
            first = next(x for x in v if x["candidate"] == 1)
            self.assertEqual(read(os.path.join(out, first["gait"]))["position"], run_best["position"])
            # its one trial on seed 1000 is the evaluation's trial: the same F but for the last
            # digits of a walk (a client's first trial on its connection differs from its later ones
            # by about 1e-3 of F; under load the order of the evaluations changes which one that is)
            self.assertLess(abs(first["F"] - run_best["fitness"]), 0.05 * abs(run_best["fitness"]) + 0.01)
            chosen = read(os.path.join(out, "validated.json"))
            best_v = max(v, key=lambda x: x["F"])
            self.assertEqual(chosen["validation"]["candidate"], best_v["candidate"])
            self.assertEqual(chosen["validation"]["F"], best_v["F"])
            self.assertEqual(chosen["position"], read(os.path.join(out, best_v["gait"]))["position"])
            self.assertEqual(chosen["format"]["name"], "gaitswarm.best")
            self.assertEqual(chosen["speed"], chosen["measures"]["speed"])  # its own, not the search best's
            self.assertIn("validated:", r.stdout)
            self.assertTrue(os.path.exists(os.path.join(out, "validation.png")))


if __name__ == "__main__":
    unittest.main()
