#!/usr/bin/python3
"""scripts/lib/refine.py (run.sh's refine stage) on hand-made run folders: the second stage's box
worked out by hand, the merged history counted on from the first stage, the better best chosen by
the run's sense, bad "refine" keys named. No server, no build.
usage: refine_test.py"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "scripts", "lib", "refine.py")


def run(*args):
    return subprocess.run(["/usr/bin/python3", SCRIPT, *map(str, args)], capture_output=True, text=True, timeout=60)


def read(path):
    with open(path) as f:
        return json.load(f)


def read_lines(path):
    with open(path) as f:
        return [json.loads(l) for l in f]


def write(path, obj):
    with open(path, "w") as f:
        json.dump(obj, f)


def history_line(stage_round, iteration, evaluations, seconds, f, sense="maximised"):
    return {"round": stage_round, "iteration": iteration, "evaluations": evaluations, "positions": evaluations,
            "seconds": seconds, "gbest_fitness": f, "gbest_F": f, "gbest_position": [f], "sense": sense}


CONFIG = {"swarms": 2, "particles": 4, "iterations": 400, "seed": 1, "algorithm": "clpso", "objective": "walk_forward",
          "parameters": [{"name": "Ds", "lower": 0.09, "upper": 0.14},
                         {"name": "kp", "lower": 25.0, "upper": 50.0, "init_lower": 30.0, "init_upper": 40.0},
                         {"name": "a2", "lower": -6.0, "upper": 0.0}],
          "stop": {"target_fitness": None, "wall_seconds": 1680},
          "refine": {"after": 0.45, "box": 0.3, "iterations": 150}}


class Refine(unittest.TestCase):
    def test_stage2_box_around_the_best(self):
        with tempfile.TemporaryDirectory() as d:
            write(os.path.join(d, "config.json"), CONFIG)
            os.makedirs(os.path.join(d, "s1"))
            # Ds near its upper bound, kp inside, a2 on its lower bound
            write(os.path.join(d, "s1", "best.json"), {"names": ["Ds", "kp", "a2"], "position": [0.138, 40.0, -6.0],
                                                        "fitness": 8.17, "sense": "maximised"})
            r = run("stage2", os.path.join(d, "config.json"), os.path.join(d, "s1"), os.path.join(d, "s2.json"), 900)
            self.assertEqual(r.returncode, 0, r.stderr)
            c = read(os.path.join(d, "s2.json"))
            self.assertNotIn("refine", c)
            p = {q["name"]: q for q in c["parameters"]}
            # box 0.3: Ds 0.015 wide, moved inside at the upper bound: [0.125, 0.14]
            self.assertAlmostEqual(p["Ds"]["lower"], 0.125, places=12)
            self.assertAlmostEqual(p["Ds"]["upper"], 0.14, places=12)
            # kp 7.5 wide around 40: [36.25, 43.75], its initialisation range dropped
            self.assertAlmostEqual(p["kp"]["lower"], 36.25, places=12)
            self.assertAlmostEqual(p["kp"]["upper"], 43.75, places=12)
            self.assertNotIn("init_lower", p["kp"])
            # a2 1.8 wide from its lower bound: [-6, -4.2]
            self.assertAlmostEqual(p["a2"]["lower"], -6.0, places=12)
            self.assertAlmostEqual(p["a2"]["upper"], -4.2, places=12)
            self.assertEqual((c["iterations"], c["seed"], c["stop"]["wall_seconds"]), (150, 2, 900.0))
            self.assertEqual(c["swarms"], 2)
            # the first stage's best is where the second's particle 0 of swarm 0 starts (inside its box)
            self.assertEqual(c["start_position"], {"Ds": 0.138, "kp": 40.0, "a2": -6.0})
            for name, x in c["start_position"].items():
                self.assertTrue(p[name]["lower"] <= x <= p[name]["upper"], name)
            # keep_best false: all particles fresh
            write(os.path.join(d, "config.json"), dict(CONFIG, refine=dict(CONFIG["refine"], keep_best=False)))
            r = run("stage2", os.path.join(d, "config.json"), os.path.join(d, "s1"), os.path.join(d, "s2.json"), 900)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertNotIn("start_position", read(os.path.join(d, "s2.json")))
            write(os.path.join(d, "config.json"), CONFIG)
            # no wall budget: none in the second stage either
            r = run("stage2", os.path.join(d, "config.json"), os.path.join(d, "s1"), os.path.join(d, "s2.json"), 0)
            self.assertIsNone(read(os.path.join(d, "s2.json"))["stop"]["wall_seconds"])

    def test_stage2_trials_of_its_own(self):
        with tempfile.TemporaryDirectory() as d:
            base = dict(CONFIG, objective_config={"trial": {"repeats": 3, "duration": 10,
                                                            "perturb": {"seed": 1000, "heading_deg": 3}}})
            write(os.path.join(d, "config.json"),
                  dict(base, refine=dict(CONFIG["refine"], trial={"repeats": 6, "perturb": {"seed": 2000}})))
            os.makedirs(os.path.join(d, "s1"))
            write(os.path.join(d, "s1", "best.json"), {"names": ["Ds", "kp", "a2"], "position": [0.1, 40.0, -3.0],
                                                        "fitness": 8.0, "sense": "maximised"})
            r = run("stage2", os.path.join(d, "config.json"), os.path.join(d, "s1"), os.path.join(d, "s2.json"), 900)
            self.assertEqual(r.returncode, 0, r.stderr)
            # its keys over the first stage's, perturb's key by key; the rest as the first stage's
            self.assertEqual(read(os.path.join(d, "s2.json"))["objective_config"],
                             {"trial": {"repeats": 6, "duration": 10, "perturb": {"seed": 2000, "heading_deg": 3}}})
            # without it the second stage's trials are the first's
            write(os.path.join(d, "config.json"), dict(base, refine=CONFIG["refine"]))
            r = run("stage2", os.path.join(d, "config.json"), os.path.join(d, "s1"), os.path.join(d, "s2.json"), 900)
            self.assertEqual(read(os.path.join(d, "s2.json"))["objective_config"], base["objective_config"])
            for bad, named in (([6], "refine.trial = [6] must be an object"),
                               ({"perturb": 2000}, "refine.trial.perturb = 2000 must be an object")):
                write(os.path.join(d, "config.json"), dict(base, refine=dict(CONFIG["refine"], trial=bad)))
                r = run("check", os.path.join(d, "config.json"))
                self.assertEqual(r.returncode, 2)
                self.assertIn(named, r.stderr)

    def test_merge_counts_on_and_keeps_the_better(self):
        with tempfile.TemporaryDirectory() as d:
            s1, s2 = os.path.join(d, "s1"), os.path.join(d, "s2")
            os.makedirs(s1)
            os.makedirs(s2)
            with open(os.path.join(s1, "history.jsonl"), "w") as f:
                for h in (history_line(1, 4, 40, 10.0, 3.0), history_line(2, 9, 80, 20.0, 8.0)):
                    f.write(json.dumps(h) + "\n")
            with open(os.path.join(s2, "history.jsonl"), "w") as f:
                for h in (history_line(1, 4, 40, 11.0, 7.5), history_line(2, 9, 80, 21.0, 8.5)):
                    f.write(json.dumps(h) + "\n")
            write(os.path.join(s1, "best.json"), {"fitness": 8.0, "sense": "maximised", "round": 2, "iteration": 9,
                                                   "evaluations": 80})
            write(os.path.join(s2, "best.json"), {"fitness": 8.5, "sense": "maximised", "round": 2, "iteration": 9,
                                                   "evaluations": 80})
            r = run("merge", d, s1, s2)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("stage 2's", r.stdout)
            h = read_lines(os.path.join(d, "history.jsonl"))
            self.assertEqual([x["stage"] for x in h], [1, 1, 2, 2])
            self.assertEqual([x["round"] for x in h], [1, 2, 3, 4])
            self.assertEqual([x["iteration"] for x in h], [4, 9, 13, 18])
            self.assertEqual([x["evaluations"] for x in h], [40, 80, 120, 160])
            self.assertEqual([x["seconds"] for x in h], [10.0, 20.0, 31.0, 41.0])
            # gBest over the run: stage 2's first line (7.5) still has stage 1's 8.0
            self.assertEqual([x["gbest_fitness"] for x in h], [3.0, 8.0, 8.0, 8.5])
            self.assertEqual(h[2]["gbest_position"], [8.0])
            b = read(os.path.join(d, "best.json"))
            self.assertEqual((b["stage"], b["fitness"], b["round"], b["evaluations"]), (2, 8.5, 4, 160))
            # minimised (a benchmark's f): the lower is the better
            write(os.path.join(s1, "best.json"), {"fitness": 1.0, "sense": "minimised"})
            write(os.path.join(s2, "best.json"), {"fitness": 2.0, "sense": "minimised"})
            self.assertEqual(run("merge", d, s1, s2).returncode, 0)
            self.assertEqual(read(os.path.join(d, "best.json"))["stage"], 1)
            # a second stage that left nothing: the first's
            write(os.path.join(s1, "best.json"), {"fitness": 8.0, "sense": "maximised"})
            self.assertEqual(run("merge", d, s1, os.path.join(d, "none")).returncode, 0)
            self.assertEqual(read(os.path.join(d, "best.json"))["stage"], 1)

    def test_several_starts_their_seeds_the_best_and_the_merge(self):
        with tempfile.TemporaryDirectory() as d:
            write(os.path.join(d, "config.json"), dict(CONFIG, seed=7, refine=dict(CONFIG["refine"], starts=2)))
            # start K's config: no refine key, seed + 100 (K - 1), the rest unchanged
            self.assertEqual(run("start", os.path.join(d, "config.json"), 2, os.path.join(d, "s.json")).returncode, 0)
            c = read(os.path.join(d, "s.json"))
            self.assertNotIn("refine", c)
            self.assertEqual((c["seed"], c["iterations"], c["parameters"]), (107, 400, CONFIG["parameters"]))
            a, b, s2 = (os.path.join(d, x) for x in ("a", "b", "s2"))
            for folder, f, lines in ((a, 7.0, ((1, 4, 40, 10.0, 6.0), (2, 9, 80, 20.0, 7.0))),
                                     (b, 7.8, ((1, 4, 40, 12.0, 7.8), (2, 9, 80, 22.0, 7.8), (3, 14, 120, 33.0, 7.8))),
                                     (s2, 7.9, ((1, 4, 40, 11.0, 7.5), (2, 9, 80, 21.0, 7.9)))):
                os.makedirs(folder)
                with open(os.path.join(folder, "history.jsonl"), "w") as out:
                    for h in lines:
                        out.write(json.dumps(history_line(*h)) + "\n")
                write(os.path.join(folder, "best.json"), {"fitness": f, "sense": "maximised", "round": 1,
                                                          "iteration": 4, "evaluations": 40})
            # the better start is b (7.8); nothing better than 7.0 without it
            self.assertEqual(run("best", a, b).stdout.strip(), b)
            self.assertEqual(run("best", a, os.path.join(d, "none")).stdout.strip(), a)
            self.assertEqual(run("best", os.path.join(d, "none")).returncode, 2)
            r = run("merge", d, a, b, s2)
            self.assertEqual(r.returncode, 0, r.stderr)
            h = read_lines(os.path.join(d, "history.jsonl"))
            self.assertEqual([(x["stage"], x.get("start")) for x in h],
                             [(1, 1), (1, 1), (1, 2), (1, 2), (1, 2), (2, None), (2, None)])
            # each folder counted on from the end of the one before: a ends at 2 / 80, b at 5 / 200
            self.assertEqual([x["round"] for x in h], [1, 2, 3, 4, 5, 6, 7])
            self.assertEqual([x["evaluations"] for x in h], [40, 80, 120, 160, 200, 240, 280])
            self.assertEqual([x["seconds"] for x in h], [10.0, 20.0, 32.0, 42.0, 53.0, 64.0, 74.0])
            self.assertEqual([x["gbest_fitness"] for x in h], [6.0, 7.0, 7.8, 7.8, 7.8, 7.8, 7.9])
            bj = read(os.path.join(d, "best.json"))
            # stage 2's best, found in its round 1 after the 5 rounds and 200 evaluations before it
            self.assertEqual((bj["stage"], bj["fitness"], bj["round"], bj["evaluations"]), (2, 7.9, 6, 240))
            self.assertNotIn("start", bj)
            # a second stage worse than start b: b's, named by its start
            write(os.path.join(s2, "best.json"), {"fitness": 7.5, "sense": "maximised", "round": 1})
            r = run("merge", d, a, b, s2)
            self.assertIn("stage 1's, start 2", r.stdout)
            bj = read(os.path.join(d, "best.json"))
            self.assertEqual((bj["stage"], bj["start"], bj["round"], bj["evaluations"]), (1, 2, 3, 120))

    def test_check_names_bad_keys(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "c.json")
            write(path, {k: v for k, v in CONFIG.items() if k != "refine"})
            self.assertEqual(run("check", path).returncode, 1)  # none: one stage
            write(path, CONFIG)
            self.assertEqual(run("check", path).returncode, 0)
            for refine, says in (({"after": 1.0, "box": 0.3, "iterations": 5}, "refine.after = 1.0"),
                                 ({"after": 0.5, "box": 0, "iterations": 5}, "refine.box = 0"),
                                 ({"after": 0.5, "box": 0.3, "iterations": 2.5}, "refine.iterations = 2.5"),
                                 ({"after": 0.5, "box": 0.3, "iterations": 5, "boxx": 1}, "refine.boxx: unknown key"),
                                 ({"after": 0.5, "box": 0.3, "iterations": 5, "starts": 0}, "refine.starts = 0"),
                                 ({"after": 0.5, "box": 0.3, "iterations": 5, "starts": 2.0}, "refine.starts = 2.0"),
                                 ({"after": 0.5, "box": 0.3, "iterations": 5, "start_seconds": -1}, "refine.start_seconds = -1"),
                                 ({"after": 0.5, "box": 0.3, "iterations": 5, "keep_best": 1}, "refine.keep_best = 1"),
                                 ("yes", "must be an object")):
                write(path, dict(CONFIG, refine=refine))
                r = run("check", path)
                self.assertEqual(r.returncode, 2, refine)
                self.assertIn(says, r.stderr, refine)
            write(path, dict(CONFIG, algorithm="cmaes"))
            r = run("check", path)
            self.assertEqual(r.returncode, 2)
            self.assertIn("particle algorithms", r.stderr)

    def test_the_shipped_fast_walk_config_refines(self):
        self.assertEqual(run("check", os.path.join(ROOT, "configs", "walk_fast.json")).returncode, 0)

    def test_budget_and_the_first_stage_share(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "c.json")
            write(path, CONFIG)
            # the config's 1680 s, 0.45 of them first; --minutes 5 instead: 300 s, 135 first
            self.assertEqual(run("budget", path).stdout.split(), ["1680", "756", "1"])
            self.assertEqual(run("budget", path, "5").stdout.split(), ["300", "135", "1"])
            write(path, dict(CONFIG, refine=dict(CONFIG["refine"], starts=3)))
            self.assertEqual(run("budget", path).stdout.split(), ["1680", "756", "3"])
            # at least 300 s a start: 756 s hold 2 of the 3; 5 minutes (135 s first) hold one
            write(path, dict(CONFIG, refine=dict(CONFIG["refine"], starts=3, start_seconds=300)))
            self.assertEqual(run("budget", path).stdout.split(), ["1680", "756", "2"])
            self.assertEqual(run("budget", path, "5").stdout.split(), ["300", "135", "1"])
            # no wall budget at all: 0 (each stage runs its iterations)
            write(path, dict(CONFIG, stop={"target_fitness": None, "wall_seconds": None}))
            self.assertEqual(run("budget", path, "").stdout.split(), ["0", "0", "1"])


if __name__ == "__main__":
    unittest.main()
