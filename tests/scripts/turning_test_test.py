#!/usr/bin/python3
"""scripts/experiments/turning-test.py end to end on gaitswarm-sim: two angles, two seeded walks each,
the outputs' shape, the figures against the paper's, and bad arguments refused.
usage: turning_test_test.py BUILD_DIR"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "scripts", "experiments", "turning-test.py")
BUILD = sys.argv.pop(1) if len(sys.argv) > 1 else os.path.join(ROOT, "build")


def run(*args):
    return subprocess.run(["/usr/bin/python3", SCRIPT, "--build", BUILD, *args], capture_output=True, text=True,
                          timeout=600)


class TurningTest(unittest.TestCase):
    def test_two_angles_two_walks(self):
        with tempfile.TemporaryDirectory() as out:
            r = run("--angles", "90,-45", "--repeats", "2", "--out", out)
            self.assertEqual(r.returncode, 0, r.stderr[-2000:])
            rows = [json.loads(l) for l in open(os.path.join(out, "turning.jsonl"))]
            self.assertEqual([(x["angle"], x["server"]) for x in rows], [(90, "gaitswarm-sim")] * 2 + [(-45, "gaitswarm-sim")] * 2)
            # every walk its own seed: 100000 + 100 |angle| + i, the right side's offset by 50
            self.assertEqual([x["seed"] for x in rows], [109001, 109002, 104551, 104552])
            for x in rows:
                # the drawn start heading is within 3 deg of the angle (start_bearing: minus the heading)
                angle = x["angle"]
                self.assertLess(abs(-x["start_bearing_deg"] - angle), 3.5, x)
                self.assertAlmostEqual(x["start_distance"], 15.0, delta=0.1)
            table = json.load(open(os.path.join(out, "table3-repeats.json")))
            self.assertEqual(table["server"], "gaitswarm-sim")
            self.assertEqual(table["gait"], "configs/gaits/omni.json")
            by = {t["angle_deg"]: t for t in table["rows"]}
            self.assertEqual(sorted(by), [-45, 90])
            # the omni gait reaches both without a fall, faster than the paper's 90 deg (0.669 m/s);
            # measured with 5 seeds at 90 deg: 0.871-0.882 m/s
            self.assertEqual((by[90]["reached"], by[90]["fell"], by[90]["walks"]), (2, 0, 2))
            self.assertEqual((by[-45]["reached"], by[-45]["fell"]), (2, 0))
            self.assertGreater(by[90]["worst_speed"], 0.8)
            self.assertLessEqual(by[90]["worst_speed"], by[90]["mean_speed"])
            self.assertAlmostEqual(by[90]["mean_speed"],
                                   sum(15.0 / x["time"] for x in rows if x["angle"] == 90) / 2, places=9)
            self.assertEqual(by[90]["paper_speed"], 0.669)
            self.assertIsNone(by[-45]["paper_speed"])
            md = open(os.path.join(out, "table3-repeats.md")).read()
            self.assertIn("| 90 | 2/2 | 0 |", md)
            self.assertIn("4 of 4 walks reached the target, 0 fell", md)
            png = open(os.path.join(out, "turning-paths.png"), "rb").read(8)
            self.assertEqual(png, b"\x89PNG\r\n\x1a\n")

    def test_bad_arguments_are_named(self):
        for args, says in ((["--angles", "thirty"], "--angles 'thirty'"), (["--angles", "200"], "-180..180"),
                           (["--repeats", "0"], "--repeats"), (["--gait", "/nonexistent.json"], "no gait file")):
            r = run(*args)
            self.assertNotEqual(r.returncode, 0, args)
            self.assertIn(says, r.stderr, args)


if __name__ == "__main__":
    unittest.main()
