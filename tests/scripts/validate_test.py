#!/usr/bin/python3
"""scripts/lib/validate.py (run.sh's validation stage) without a server: the candidates of a
hand-made refine run (each search's best first, then the rest by F; an earlier start's gBest that
the merged history carries on does not hide a later start's own), the trial flags that make a
trial's F the evaluation's, and bad "validate" keys named. The trials themselves: run_starts_test.py.
usage: validate_test.py"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "scripts", "lib", "validate.py")
sys.path.insert(0, os.path.dirname(SCRIPT))
import validate  # noqa: E402


def check(config):
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        json.dump(config, f)
    try:
        return subprocess.run(["/usr/bin/python3", SCRIPT, "check", f.name], capture_output=True, text=True, timeout=60)
    finally:
        os.unlink(f.name)


def line(r, f, pos):
    return {"round": r, "gbest_fitness": f, "gbest_F": f, "gbest_position": pos,
            "gbest_measures": {"speed": f / 10, "falls": 0.0}}


def write_history(path, rows):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        for r in rows:
            f.write(json.dumps(r) + "\n")


CONFIG = {"objective": "walk_forward",
          "objective_config": {"trial": {"duration": 10, "settle": 1, "gamma2": 0.01, "overspeed_limit": 3.5,
                                         "repeats": 3, "start": "move",
                                         "perturb": {"seed": 1000, "heading_deg": 3, "delay": 0.3,
                                                     "gyro_jitter_deg": 0.01}}},
          "validate": {"candidates": 4, "trials": 20}}


class Validate(unittest.TestCase):
    def test_candidates_each_search_first(self):
        with tempfile.TemporaryDirectory() as run:
            # start 1 climbs to 6; start 2 to 5 (the merged history would show start 1's 6 over it);
            # the refine stage from start 1's best to 8 through 7 and 7.5
            write_history(os.path.join(run, "stage-1", "start-1", "history.jsonl"),
                          [line(1, 2.0, [1]), line(2, 6.0, [2]), line(3, 6.0, [2])])
            write_history(os.path.join(run, "stage-1", "start-2", "history.jsonl"),
                          [line(1, 4.0, [3]), line(2, 5.0, [4])])
            write_history(os.path.join(run, "stage-2", "history.jsonl"),
                          [line(1, 6.0, [2]), line(2, 7.0, [5]), line(3, 7.5, [6]), line(4, 8.0, [7])])
            c = validate.candidates(run, 5)
            # the best of each search by F (8: stage 2, 6: start 1, 5: start 2), then 7.5 and 7;
            # start 1's best, carried into stage 2's first line, keeps start 1 as its source
            self.assertEqual([x["position"] for x in c], [[7], [2], [4], [6], [5]])
            self.assertEqual([(x["stage"], x["start"], x["round"]) for x in c[:3]], [(2, None, 4), (1, 1, 2), (1, 2, 2)])
            self.assertEqual(c[0]["speed"], 0.8)
            self.assertEqual(len(validate.candidates(run, 2)), 2)
            self.assertEqual(len(validate.candidates(run, 50)), 7)

    def test_a_run_of_one_search(self):
        with tempfile.TemporaryDirectory() as run:
            write_history(os.path.join(run, "history.jsonl"), [line(1, 1.0, [1]), line(2, 3.0, [2])])
            c = validate.candidates(run, 12)
            self.assertEqual([(x["position"], x["stage"]) for x in c], [([2], None), ([1], None)])

    def test_trial_flags_are_the_evaluations(self):
        v = validate.read_validate(CONFIG)
        self.assertEqual((v["candidates"], v["trials"], v["seed"], v["start"], v["jobs"]), (4, 20, 5000, "move", 2))
        self.assertEqual(validate.trial_flags(CONFIG, v),
                         ["--duration", "10.0", "--settle", "1.0", "--gamma2", "0.01", "--overspeed-limit", "3.5",
                          "--perturb-heading", "3.0", "--perturb-delay", "0.3", "--perturb-jolt", "0.0",
                          "--perturb-gyro-jitter", "0.01", "--perturb-clock-step", "0.0", "--move-start"])
        v["start"] = "reset"
        self.assertNotIn("--move-start", validate.trial_flags(CONFIG, v))

    def test_check_names_what_is_wrong(self):
        self.assertEqual(check(CONFIG).returncode, 0)
        self.assertEqual(check({k: x for k, x in CONFIG.items() if k != "validate"}).returncode, 1)
        for bad, named in ((({"trials": 0}), "validate.trials"), (({"candidates": 51}), "validate.candidates"),
                           (({"start": "drop"}), "validate.start"), (({"trails": 30}), "validate.trails: unknown key"),
                           (({"jobs": 1.5}), "validate.jobs"), (({"seed": -1}), "validate.seed")):
            r = check(dict(CONFIG, validate=bad))
            self.assertEqual(r.returncode, 2, bad)
            self.assertIn(named, r.stderr)
        r = check(dict(CONFIG, objective="command"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("not walk_forward", r.stderr)
        held = json.loads(json.dumps(CONFIG))
        held["objective_config"]["trial"]["hold_line"] = True
        r = check(held)
        self.assertEqual(r.returncode, 2)
        self.assertIn("objective_config.trial.hold_line", r.stderr)
        r = check(dict(CONFIG, validate=[1]))
        self.assertEqual(r.returncode, 2)
        self.assertIn("must be an object", r.stderr)


if __name__ == "__main__":
    unittest.main()
