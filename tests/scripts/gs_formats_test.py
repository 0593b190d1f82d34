#!/usr/bin/python3
"""scripts/lib/gs_formats.py and scripts/analysis/upgrade-run-files.py: old records cut from the
committed results/ (tests/data/formats/) come out in today's version with the numbers worked out
by hand, the same as common/formats.cpp gives (tests/common/formats_test.cpp checks the same
numbers); newer versions and foreign records are refused, naming file, version and what is read;
the upgrade script rewrites a run folder once, atomically, and then finds nothing to do.
Run by ctest (tests/scripts/CMakeLists.txt) or by hand.
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DATA = os.path.join(ROOT, "tests", "data", "formats")
UPGRADE = os.path.join(ROOT, "scripts", "analysis", "upgrade-run-files.py")
sys.path.insert(0, os.path.join(ROOT, "scripts", "lib"))
import gs_formats  # noqa: E402

HISTORY3 = {"name": "gaitswarm.history", "version": 3}


def read(path):
    with open(path) as f:
        return f.read()


def lines(name):
    with open(os.path.join(DATA, name)) as f:
        return [json.loads(line) for line in f if line.strip()]


class History(unittest.TestCase):
    def test_version_1_walk_history_reads_as_F_maximised(self):
        # results/walk_fast/history.jsonl rounds 1-3 and 134: the core's -F in gbest_fitness
        old = lines("history_v1_walk.jsonl")
        h = gs_formats.read_history(os.path.join(DATA, "history_v1_walk.jsonl"))
        self.assertEqual(len(h), 4)
        for r in h:
            self.assertEqual(r["format"], HISTORY3)
            self.assertEqual((r["quantity"], r["sense"]), ("F", "maximised"))
            self.assertEqual(r["gbest_F"], r["gbest_fitness"])
            self.assertIsNone(r["out_of_range"])
            self.assertIsNone(r["positions"])
            self.assertEqual(r["failed"], 0)
        self.assertEqual(h[0]["gbest_fitness"], -1.3536263748002735)
        self.assertEqual(h[0]["lbest_fitness"], [-5.470345416993301, -1.3536263748002735])
        self.assertEqual(h[1]["gbest_fitness"], 5.154991077331481)
        self.assertEqual(h[1]["lbest_fitness"], [5.154991077331481, 3.5625242033077753])
        self.assertAlmostEqual(h[1]["gbest_change"], 1.3536263748002735 + 5.154991077331481, places=14)
        self.assertEqual(h[3]["gbest_fitness"], 9.320728058240853)
        # best.json of the same run (version 1) says the same F
        self.assertEqual(gs_formats.read_best(os.path.join(DATA, "best_v1_walk.json"))["fitness"], h[3]["gbest_fitness"])
        # the old file is read, not changed; a second conversion changes nothing
        self.assertEqual(old[0]["gbest_fitness"], 1.3536263748002735)
        self.assertEqual(gs_formats.upgrade(h[2], gs_formats.HISTORY, "again"), h[2])

    def test_version_2_history_keeps_its_values(self):
        old = lines("history_v2_walk.jsonl")
        h = gs_formats.read_history(os.path.join(DATA, "history_v2_walk.jsonl"))
        self.assertEqual(h[1]["gbest_fitness"], 4.468010503019389)
        self.assertEqual((h[1]["out_of_range"], h[1]["positions"], h[1]["failed"]), (37, 80, 0))
        rest = {k: v for k, v in h[1].items() if k not in ("format", "failed", "failed_total", "wall_time")}
        self.assertEqual(rest, old[1])

    def test_benchmark_version_1_keeps_f_minimised(self):
        h = gs_formats.upgrade({"round": 1, "gbest_fitness": 12.5, "lbest_fitness": [12.5, None]}, gs_formats.HISTORY, "h")
        self.assertEqual((h["quantity"], h["sense"], h["gbest_fitness"], h["lbest_fitness"]),
                         ("f", "minimised", 12.5, [12.5, None]))


class Records(unittest.TestCase):
    def test_best_versions_1_and_2(self):
        b1 = gs_formats.read_best(os.path.join(DATA, "best_v1_walk.json"))
        self.assertEqual(b1["format"], {"name": "gaitswarm.best", "version": 3})
        self.assertEqual((b1["fitness"], b1["quantity"], b1["sense"]), (9.320728058240853, "F", "maximised"))
        self.assertNotIn("minimised", b1)
        b2 = gs_formats.read_best(os.path.join(DATA, "best_v2_walk.json"))
        self.assertEqual((b2["fitness"], b2["out_of_range"], b2["failed"]), (4.617014977927848, 60, 0))

    def test_version_1_checkpoint_in_F(self):
        v1 = {"version": 1, "walk": True, "round": 1,
              "gbest": {"round": 4, "position": [0.08, 0.2], "fitness": -1.75},
              "best": {"position": [0.08, 0.2], "fitness": -1.75, "round": 1, "iteration": 4},
              "history_line": {"round": 1, "gbest_fitness": -1.75, "gbest_F": 1.75, "lbest_fitness": [-1.75, -1.5]}}
        c = gs_formats.upgrade(v1, gs_formats.CHECKPOINT, "checkpoint.json")
        self.assertNotIn("version", c)
        self.assertEqual((c["gbest"]["fitness"], c["best"]["fitness"], c["sense"]), (1.75, 1.75, "maximised"))
        self.assertEqual(c["history_line"]["lbest_fitness"], [1.75, 1.5])
        self.assertEqual(v1["best"]["fitness"], -1.75)  # the caller's record is not changed

    def test_trial_version_1(self):
        t = gs_formats.trial({"F": 5.5, "speed": 0.61})
        self.assertEqual(t, {"F": 5.5, "speed": 0.61, "format": {"name": "gaitswarm.trial", "version": 2}})

    def test_refusals_name_file_version_and_what_is_read(self):
        newer = {"format": {"name": "gaitswarm.history", "version": 4}, "round": 1}
        with self.assertRaises(gs_formats.FormatError) as e:
            gs_formats.upgrade(newer, gs_formats.HISTORY, "run/history.jsonl line 7")
        self.assertEqual(str(e.exception), "run/history.jsonl line 7: gaitswarm.history version 4 is newer than this "
                                           "program reads gaitswarm.history versions 1-3 (written by a newer gaitswarm?)")
        best = dict(lines("history_v2_walk.jsonl")[0], format={"name": "gaitswarm.best", "version": 3})
        with self.assertRaises(gs_formats.FormatError) as e:
            gs_formats.upgrade(best, gs_formats.CHECKPOINT, "run/checkpoint.json")
        self.assertEqual(str(e.exception), "run/checkpoint.json: a gaitswarm.best record, not gaitswarm.checkpoint "
                                           "(this program reads gaitswarm.checkpoint versions 1-3)")
        with self.assertRaises(gs_formats.FormatError):
            gs_formats.upgrade([1, 2], gs_formats.BEST, "x")
        with self.assertRaises(gs_formats.FormatError):
            gs_formats.upgrade({"hello": 1}, gs_formats.TRIAL, "t")


class UpgradeScript(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="gs-upgrade-")
        run = os.path.join(self.dir, "walk_fast")
        os.makedirs(os.path.join(run, "ablation"))
        shutil.copy(os.path.join(DATA, "history_v1_walk.jsonl"), os.path.join(run, "history.jsonl"))
        shutil.copy(os.path.join(DATA, "best_v1_walk.json"), os.path.join(run, "best.json"))
        shutil.copy(os.path.join(DATA, "history_v2_walk.jsonl"), os.path.join(run, "ablation", "a.history.jsonl"))
        shutil.copy(os.path.join(DATA, "best_v2_walk.json"), os.path.join(run, "ablation", "a.best.json"))
        self.run_dir = run

    def tearDown(self):
        shutil.rmtree(self.dir)

    def upgrade(self, *args):
        return subprocess.run([sys.executable, UPGRADE, self.run_dir, *args], capture_output=True, text=True)

    def test_lists_without_in_place_then_rewrites_once(self):
        before = read(os.path.join(self.run_dir, "history.jsonl"))
        p = self.upgrade()
        self.assertEqual(p.returncode, 1, p.stdout + p.stderr)  # something to do, nothing written
        self.assertIn("would rewrite 4 files", p.stdout)
        self.assertIn("gaitswarm.history version 1 -> 3", p.stdout)
        self.assertEqual(read(os.path.join(self.run_dir, "history.jsonl")), before)

        p = self.upgrade("--in-place")
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertIn("rewrote 4 files", p.stdout)
        files = sorted(os.listdir(self.run_dir))
        self.assertEqual(files, ["ablation", "best.json", "history.jsonl"])  # no temporary, no backup left
        # what the programs write: one compact line a round, keys sorted, today's numbers
        text = read(os.path.join(self.run_dir, "history.jsonl")).splitlines()
        rows = [json.loads(line) for line in text]
        self.assertEqual([r["format"]["version"] for r in rows], [3, 3, 3, 3])
        self.assertEqual(rows[3]["gbest_fitness"], 9.320728058240853)
        self.assertEqual(text[0], json.dumps(rows[0], sort_keys=True, separators=(",", ":")))
        best = json.loads(read(os.path.join(self.run_dir, "best.json")))
        self.assertEqual((best["fitness"], best["format"]["version"]), (9.320728058240853, 3))

        # idempotent: the second run finds every file current and touches none
        stamp = os.stat(os.path.join(self.run_dir, "history.jsonl")).st_mtime_ns
        p = self.upgrade("--in-place")
        self.assertEqual(p.returncode, 0)
        self.assertIn("rewrote 0 files, 4 already current", p.stdout)
        self.assertEqual(os.stat(os.path.join(self.run_dir, "history.jsonl")).st_mtime_ns, stamp)
        self.assertEqual(self.upgrade().returncode, 0)

    def test_backup_keeps_the_old_file(self):
        old = read(os.path.join(self.run_dir, "best.json"))
        self.assertEqual(self.upgrade("--in-place", "--backup").returncode, 0)
        self.assertEqual(read(os.path.join(self.run_dir, "best.json.bak")), old)

    def test_a_newer_file_is_named_and_left_alone(self):
        path = os.path.join(self.run_dir, "best.json")
        text = json.dumps({"format": {"name": "gaitswarm.best", "version": 9}, "position": []})
        with open(path, "w") as f:
            f.write(text)
        p = self.upgrade("--in-place")
        self.assertEqual(p.returncode, 2)
        self.assertIn(f"{path}: gaitswarm.best version 9 is newer than this program reads gaitswarm.best versions 1-3",
                      p.stderr)
        self.assertEqual(read(path), text)
        self.assertIn("rewrote 3 files", p.stdout)  # the others still are


if __name__ == "__main__":
    unittest.main(verbosity=2)
