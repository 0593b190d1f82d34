#!/usr/bin/python3
"""scripts/experiments/waypoint-course.py end to end on gaitswarm-sim: both courses, two seeded walks
each, the outputs' shape and figures against the courses' own geometry, bad arguments refused.
usage: waypoint_course_test.py BUILD_DIR"""
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "scripts", "experiments", "waypoint-course.py")
BUILD = sys.argv.pop(1) if len(sys.argv) > 1 else os.path.join(ROOT, "build")


def run(*args):
    return subprocess.run(["/usr/bin/python3", SCRIPT, "--build", BUILD, *args], capture_output=True, text=True,
                          timeout=600)


class WaypointCourse(unittest.TestCase):
    def test_both_courses_two_walks(self):
        with tempfile.TemporaryDirectory() as out:
            r = run("--repeats", "2", "--out", out)
            self.assertEqual(r.returncode, 0, r.stderr[-2000:])
            with open(os.path.join(out, "course.jsonl")) as f:
                rows = [json.loads(l) for l in f]
            self.assertEqual([(x["course"], x["seed"]) for x in rows],
                             [("square", 101001), ("square", 101002), ("eight", 102001), ("eight", 102002)])
            for x in rows:
                # 4 x 4 m; two circles of 12 chords of 2 * 1.5 * sin(15 deg)
                want = 16.0 if x["course"] == "square" else 24 * 3.0 * math.sin(math.pi / 12)
                self.assertAlmostEqual(x["course_length"], want, delta=0.02, msg=x)
                # every via point passed, in order, before the end (3 corners; 23 points of the eight)
                self.assertEqual(len(x["via_times"]), 3 if x["course"] == "square" else 23, x)
                self.assertEqual(x["via_times"], sorted(x["via_times"]))
                self.assertLess(x["via_times"][-1], x["time"])
                # NOTE: measured over 30 seeded walks of the square (seeds 1-3): 0.735-0.79 m/s, at most
                # 0.24-0.39 m from the course; 30 of the eight: 0.63-0.66 m/s, 0.33-0.52 m; none fell
                self.assertTrue(x["reached"], x)
                self.assertFalse(x["fell"], x)
                self.assertAlmostEqual(x["speed"], x["course_length"] / x["time"], places=9)
                self.assertGreater(x["speed"], 0.55)
                self.assertGreater(x["deviation"], 0.05)
                self.assertLess(x["deviation"], 0.7)
                self.assertGreater(x["path_length"], 0.9 * x["course_length"])
                self.assertLess(x["path_length"], 1.3 * x["course_length"])
            with open(os.path.join(out, "course.json")) as f:
                table = json.load(f)
            self.assertEqual(table["server"], "gaitswarm-sim")
            by = {t["course"]: t for t in table["rows"]}
            self.assertEqual((by["square"]["completed"], by["square"]["fell"], by["square"]["walks"]), (2, 0, 2))
            self.assertAlmostEqual(by["eight"]["mean_speed"],
                                   sum(x["speed"] for x in rows if x["course"] == "eight") / 2, places=9)
            self.assertEqual(by["square"]["worst_deviation_m"],
                             max(x["deviation"] for x in rows if x["course"] == "square"))
            with open(os.path.join(out, "course.md")) as f:
                md = f.read()
            self.assertIn("| square | 16.00 | 2/2 | 0 |", md)
            self.assertIn("4 of 4 walks completed their course, 0 fell", md)
            with open(os.path.join(out, "course-paths.png"), "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")

    def test_bad_arguments_are_named(self):
        for args, says in ((["--courses", "circle"], "--courses 'circle'"), (["--repeats", "0"], "--repeats"),
                           (["--gait", "/nonexistent.json"], "no gait file")):
            r = run(*args)
            self.assertNotEqual(r.returncode, 0, args)
            self.assertIn(says, r.stderr, args)


if __name__ == "__main__":
    unittest.main()
