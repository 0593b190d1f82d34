"""The experiments' tables (json, csv, markdown) and results/README.md."""
import csv
import os

from exp_common import EXPERIMENTS, read_json, say, write_json



def write_table(out, stem, rows, columns, title, note=""):
    """rows as JSON, CSV and a Markdown table (columns: [(key, heading)])."""
    write_json(os.path.join(out, stem + ".json"), rows)
    with open(os.path.join(out, stem + ".csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow([k for k, _ in columns])
        for r in rows:
            w.writerow([r.get(k, "") for k, _ in columns])

    def fmt(v):
        if v is None or v == "":
            return "-"
        if isinstance(v, float):
            return f"{v:.4g}" if abs(v) < 1000 else f"{v:.1f}"
        return str(v)
    lines = [f"### {title}", ""]
    if note:
        lines += [note, ""]
    lines.append("| " + " | ".join(h for _, h in columns) + " |")
    lines.append("|" + "---|" * len(columns))
    for r in rows:
        lines.append("| " + " | ".join(fmt(r.get(k)) for k, _ in columns) + " |")
    with open(os.path.join(out, stem + ".md"), "w") as f:
        f.write("\n".join(lines) + "\n")


# ---- results/README.md ------------------------------------------------------------------------

README_HEAD = """# Results: the paper's three experiments

Made by `scripts/experiments/experiment.sh N [--quick]` (its `--help` gives the budgets and times); the
budgets, seeds and arms are in `configs/exp/expN.json`. Each folder holds the runs
(`runs/*/history.jsonl`, `best.json`, `run_config.json`, `trials.jsonl`: every trial's F from the
clients' logs, `master.log.gz`), the tables as JSON, CSV and Markdown, and the figures.
This file is rewritten by every experiment run from what the folders hold.

**Walk used:** every run's walk layer (objective, optimized parameters and bounds, base gait,
trial) comes from `%(walk)s`: the fast walk of issue 12 (docs/fast-walk.md: latency-compensated
joint targets, torso attitude feedback, kp and start timing in the search; an evaluation is the
mean F of 3 seeded perturbed 10 s trials after a 1 s stand, a fall ends a trial). Experiments 1
and 2 take a1 and a2 out of its search (`"drop"` in `configs/exp/expN.json`: constant CoM height
unless the arm adds them). The walk runs use CLPSO's `code` variant (Liang et al.'s published
code; `--variant paper` is the paper's text).

**Replays:** the speeds are those of each run's `best.json` walked again in a trial of its own
(`gaitswarm-agent trial`, one robot on a fresh `gaitswarm-sim`); a replay can fall where the run's
trial did not (the trial is not bit-identical: another robot slot and start cycle), and it is
shown so; the speed of a replay that fell is its distance over the time it walked.
"""



def md_of(path):
    return open(path).read().strip() if os.path.exists(path) else "(not made yet)"



def summary_table(results, modes):
    """The headline speeds, ours beside the paper's, from the experiments' tables."""
    rows = []

    def load(n, stem):
        path = os.path.join(results, f"exp{n}", stem + ".json")
        return read_json(path) if os.path.exists(path) else None

    def spread(vals):
        return f"{sum(vals) / len(vals):.3f} ({min(vals):.3f}-{max(vals):.3f})"

    t1 = load(1, "table-speeds")
    if t1:
        for r in t1:
            rows.append((f"1 ({modes['1']})", {"pso": "single-swarm PSO", "pclpso": "multi-swarm PCLPSO"}.get(r["arm"], r["arm"]),
                         f"{r['speed_mean']:.3f} (best {r['speed_best']:.3f})", f"{r['paper_speed']:.2f}"))
    t1b = load("1b", "table-speeds")
    if t1b:
        for r in t1b:
            rows.append((f"1b ({modes['1b']})", f"{r['arm']} ({r['algorithm']} {r['swarms']} x {r['particles']})",
                         f"{r['speed_mean']:.3f} (best {r['speed_best']:.3f}), gBest F {r['gbest_F_mean']:.3f}", "-"))
    t2 = load(2, "table-speeds")
    if t2:
        for arm, paper in (("constant", 0.65), ("variable", 0.74)):
            v = [r["replay_speed"] for r in t2 if r["arm"] == arm]
            if v:
                rows.append((f"2 ({modes['2']})", f"{arm} CoM height", f"{spread(v)}", f"{paper:.2f}"))
    # Table 3 with repeats: the omni gait (turning-test.py) and experiment 3's layered gait, either server
    for sub, what in (("turning", "omni gait, gaitswarm-sim"), ("turning-rcss", "omni gait, rcssserver3d"),
                      ("turning-layered", f"{modes['3']}, layered gait, gaitswarm-sim"),
                      ("turning-layered-rcss", f"{modes['3']}, layered gait, rcssserver3d")):
        path = os.path.join(results, "exp3", sub, "table3-repeats.json")
        if not os.path.exists(path):
            continue
        rep = read_json(path)
        for r in rep["rows"]:
            if r.get("paper_speed") is None:
                continue
            ours = (f"{r['mean_speed']:.3f} ({r['mean_time_s']:.2f} s), {r['reached']}/{r['walks']} reached, {r['fell']} fell"
                    if r.get("mean_speed") else f"0/{r['walks']} reached")
            rows.append((f"3, {what}", f"turning test, {r['angle_deg']} deg", ours,
                         f"{r['paper_speed']:.3f} ({r['paper_time_s']:.2f} s)"))
    if not rows:
        return ""
    lines = ["## Summary: ours beside the paper's", "",
             "Speeds in m/s of the replayed best gaits (experiments 1-2: mean over seeds, range or best in "
             "brackets; experiment 3: 15 m over the time to reach the target).", "",
             "| experiment | what | ours | paper |", "|---|---|---|---|"]
    lines += [f"| {a} | {b} | {c} | {d} |" for a, b, c, d in rows]
    return "\n".join(lines)



def repeated_walks(results, subs, stem, png, heading, intro):
    """The tables of a series of seeded walks (turning-test.py, waypoint-course.py) in
    results/exp3/SUB/ for each of `subs` that was run: `stem`.md and .json, the `png` of the paths."""
    out = []
    for sub in subs:
        d = os.path.join(results, "exp3", sub)
        if not os.path.exists(os.path.join(d, stem + ".md")):
            continue
        rep = read_json(os.path.join(d, stem + ".json"))
        if not out:
            out += [heading, intro]
        out.append(md_of(os.path.join(d, stem + ".md")) + f"\n\n(gait `{rep['gait']}`, seed {rep['seed']}"
                   + (f", goto {rep['goto_args']}" if rep.get("goto_args") else "") + ")")
        if os.path.exists(os.path.join(d, png)):
            out.append(f'<img src="exp3/{sub}/{png}" width="720" alt="{sub}/{png}">')
    return out


def turning_repeats(results):
    """Table 3 with repeats (scripts/experiments/turning-test.py), on either server, when it was run."""
    return repeated_walks(results, ("turning", "turning-rcss"), "table3-repeats", "turning-paths.png",
                          "### Table 3 with repeats: the omnidirectional walk of issue 22 (`configs/gaits/omni.json`)",
                          "`scripts/experiments/turning-test.py [--server rcss --rcss DIR --idle 2] --angles "
                          "30,45,60,90,180 --repeats 5`: `gaitswarm-agent goto` with its default flags walks "
                          "`configs/gaits/omni.json` (the shipped fast gait with the paper's step limits, docs/omni-walk.md) "
                          "15 m from (-7.5, 3) to (7.5, 3), the robot turned away by the initial angle, 5 times per angle "
                          "with seeded start disturbances (heading +-3 deg, up to 0.3 s more standing, GYR noise of one "
                          "last digit), the game in PlayOn; on rcssserver3d a fresh free-running sync server per walk. "
                          "Every walk's summary is in `turning.jsonl`, the paths in `turning-paths.png`.")


def layered_rcss(results):
    """Table 3 of experiment 3's layered gait on rcssserver3d (turning-test.py --server rcss), when run."""
    return repeated_walks(results, ("turning-layered-rcss",), "table3-repeats", "turning-paths.png",
                          "### Table 3 of the layered gait on rcssserver3d",
                          "`scripts/experiments/turning-test.py --gait results/exp3/runs/layer-stop/best.json --server "
                          "rcss --rcss DIR --idle 2 --out results/exp3/turning-layered-rcss`: the same walks as Table 3 "
                          "above, each on a fresh free-running sync rcssserver3d 0.7.3.")


def waypoint_courses(results):
    """The waypoint courses (scripts/experiments/waypoint-course.py), on either server, when run."""
    return repeated_walks(results, ("course", "course-rcss"), "course", "course-paths.png",
                          "### Waypoint courses: a 4 m square and a figure of eight (issue 22)",
                          "`scripts/experiments/waypoint-course.py [--server rcss --rcss DIR --idle 2]`: `gaitswarm-agent "
                          "goto` with its default flags walks `configs/gaits/omni.json` through a course of via points "
                          "(`--via X Y`, passed without stopping; corners of more than 50 deg approached at half speed) "
                          "to its last point, several times per course (each table says how many) with seeded start "
                          "disturbances, the game in PlayOn. The "
                          "square: 4 m sides around (0, 4), a 90 deg turn at each corner, 16 m; the eight: two 1.5 m "
                          "circles through (0, 3), 12 points each, 18.6 m. Deviation: the torso's largest distance from "
                          "the course's straight legs. Every walk's summary is in `course.jsonl`.")


def write_readme(results):
    parts = []
    walk = "configs/walk_forward.json"
    for n in EXPERIMENTS:
        meta_path = os.path.join(results, f"exp{n}", "meta.json")
        if os.path.exists(meta_path):
            walk = read_json(meta_path)["walk_config"]
            break
    parts.append(README_HEAD % {"walk": walk})
    modes = {}
    for n in EXPERIMENTS:
        mp = os.path.join(results, f"exp{n}", "meta.json")
        modes[n] = ("quick" if read_json(mp)["quick"] else "full") if os.path.exists(mp) else "not run"
    status = ", ".join(f"experiment {n}: {m}" for n, m in modes.items())
    missing = [n for n, m in modes.items() if m != "full"]
    parts.append(f"**Status:** {status}." + (
        " The quick runs are a check that the pipeline works end to end with budgets of a few dozen trials, "
        "not a reproduction of the paper: their numbers are far from converged. Full runs not made yet: "
        + ", ".join(f"`scripts/experiments/experiment.sh {n}`" for n in missing) + " (in this order: 2 and 3 build on 1)."
        if missing else ""))
    summary = summary_table(results, modes)
    if summary:
        parts.append(summary)
    titles = {"1": "Experiment 1: single-swarm PSO against multi-swarm PCLPSO (paper §4.1, Figs. 4-7)",
              "1b": "Experiment 1b: PCLPSO against CMA-ES, xNES and SaDE (pagmo2) at equal budgets (issue 24)",
              "2": "Experiment 2: variable against constant CoM height and ZMP (paper §4.2, Figs. 8-9, Table 2)",
              "3": "Experiment 3: layered learning of the omnidirectional walk, Table 3's turning test (paper §4.3)"}
    tables = {"1": ["table-speeds.md", "table-runs.md"], "1b": ["table-speeds.md", "table-runs.md"],
              "2": ["table-speeds.md", "table2.md"], "3": ["table3.md", "table-layers.md"]}
    notes = {
        "1b": "Experiment 1's fast walk search (the same walk, parameters, bounds, trial, and 8 positions per "
              "iteration for 60 iterations: 488 a run), seeds 1-3 per arm as far as they were run (the tables' seeds "
              "column; meta.json seeds_per_arm): PCLPSO 2 x 4 (migration every 5), "
              "CLPSO 1 x 8, and pagmo2's CMA-ES (population 8, one swarm, and two swarms of 8 for 30 iterations: "
              "496 positions, two independent CMA-ES runs, which take no migrants), xNES and SaDE (population 8), "
              "each with the defaults of docs/optimizers.md, one generation a round in the swap. Speeds: each run's "
              "best gait replayed on gaitswarm-sim and in one trial on a fresh real rcssserver3d (sync mode); "
              "evaluations to 0.74 m/s (the paper's best) and to 0.644 m/s (experiment 1's PCLPSO): the first "
              "evaluation of a run (trials.jsonl, in time order) whose last trial (of its 3) walked that fast "
              "without falling. The figure's x is evaluations: CLPSO does not evaluate positions outside the "
              "search range, so its curves end before 488. "
              "Measured 2026-12-20 (full budget, seeds 1-3 of every arm): CMA-ES 1 x 8 wins, gBest F 6.547 (6.445-6.727) against "
              "PCLPSO's 6.122 (6.008-6.248), +6.9 % at equal positions, and 0.690 against 0.646 m/s replayed "
              "(+6.7 %; rcssserver3d 0.693 against 0.646); its worst seed beats PCLPSO's best. At equal "
              "evaluations (PCLPSO's 356-396) the lead is smaller: CMA-ES's mean gBest F at 392 evaluations is "
              "6.328, +3.4 %. The walk's trials are not bit-identical from run to run (robot slot, start cycle): "
              "experiment 1's pclpso-s2, the same config as here, ended at 5.925 against 6.248, so one seed's "
              "difference of 5 % is within the noise, and three seeds each are a small sample. No arm reached "
              "0.74 m/s in any evaluation (the fastest: CMA-ES seed 1, 0.715). Two CMA-ES swarms of 8 for 30 "
              "iterations (cmaes2, 6.089), SaDE (5.874) and xNES (5.862) did worse than one CMA-ES of 60 "
              "generations, and worse than PCLPSO; single-swarm CLPSO 1 x 8 was last (5.385). So for a walk: "
              "CMA-ES 1 x 8 (\"algorithm\": \"cmaes\", README), by about 7 % in F over PCLPSO at equal "
              "positions, 3 % at equal evaluations.",
        "1": "Both arms: the same walk, parameters, bounds, CLPSO/PSO coefficients of the swarm core and the same "
           "budget of positions (8 particles per iteration: PSO 1 x 8, PCLPSO 2 x 4, migration every 5 "
           "iterations). Positions outside the search range are counted but not evaluated (as in CLPSO), "
           "so evaluations can differ a little between arms. Paper: 0.56 m/s (PSO) and 0.65 m/s "
           "(multi-swarm), +16 %. Fig. 5 is x_f of Eq. 21 at every double support of the replay trial of each "
           "arm's best gait (`gaitswarm-agent trial --json`, a straight 10 s walk); Figs. 6-7 are "
           "the planned swing foot of each arm's best gait (`gaitswarm-agent plan`).",
        "2": "Both arms start from experiment 1's best multi-swarm gait (layered learning) with the same budget; "
           "the variable arm adds a1-a4 of Eq. 1 and the ends of the Eq. 2 ZMP ramp (p_xmin, p_xmax) to "
           "the optimized parameters. a1 and a2 keep the fast walk's bounds (configs/transfer/walk_fast_issue12.json, where its "
           "0.96 m/s gait was found); a3 and a4 are bounded so that each term alone moves the height by at most "
           "about 1 cm over a step. The paper's Table 2 polynomial lies outside these bounds (and is infeasible in the "
           "pendulum model near the step ends: c_z''(0) = 2 a2 = -17.6 m/s^2, so g + c_z'' < 0 there), so our Table 2 is not "
           "expected to resemble the paper's in a1-a4. Paper: 0.74 m/s.",
        "3": "Overlapping layered learning (configs/exp/exp3.json): each layer is a PCLPSO run whose base gait is "
           "the previous layer's best (the first's: the shipped fast walk `configs/gaits/omni.json`; experiment 2's "
           "best gait, the paper's base, reached the 15 m target in 8 of 12 seeded turning-test walks, the omni "
           "gait in 25 of 25), searching the parameters of the layer before in a box of 0.3 of their range around "
           "that gait and adding its own. Every layer's objective is `walk_targets`: an evaluation is 4 walks of "
           "`gaitswarm-agent goto`'s controller with its default steering (the walk the test runs) from a stand, "
           "each to a target point placed by a seeded draw (the course turned by up to 8-10 deg about the start, "
           "its length changed by up to 0.3-0.5 m) under seeded start disturbances (heading +-3 deg, up to 0.3 s "
           "more standing, GYR noise of one last digit); F is their mean target score (m/s toward the targets, "
           "less 5 after a fall). Layers: *start*, turning away from standing at the test's initial angles "
           "(targets 6 m off at 30, -45, 60 and -90 deg of the start heading), adding S_theta up to the paper's "
           "15 deg per step; *curves*, the paper's two target points (8 m at 45 and -60 deg) and two more, each "
           "through a via point (turning while walking), adding the balance feedback gains within about +-0.1 "
           "of the base gait's; *stop*, standing within 0.15 m of points 8 m off at 30 and -90 deg (twice each), "
           "adding D_lat up to the paper's 0.04 m. Table 3 walks the final gait with "
           "`scripts/experiments/turning-test.py` (goto's default flags) 5 times per angle from (-7.5, 3) to a "
           "target 15 m away, the robot turned away by the initial angle, with seeded start disturbances; speed "
           "= 15 m / time as in the paper; every walk's line is in `turning-layered/turning.jsonl`. The full run "
           "took 34 min (start 8.1, curves 13.6, stop 12.1, Table 3 under 1). Two designs before this one failed "
           "the 15 m test although their layers scored well (docs/omni-walk.md): layers of 2.5-4 m walks on experiment 2's gait (4 of 20 "
           "reached: the gaits fell 3-11 s into the long walk, at a speed the short walks never held), and "
           "feedback gains searched over their whole range (the curves layer's gait: 4 of 12).",
    }
    for n in EXPERIMENTS:
        d = os.path.join(results, f"exp{n}")
        parts.append(f"## {titles[n]}")
        if not os.path.exists(os.path.join(d, "meta.json")):
            parts.append(f"Not run yet: `scripts/experiments/experiment.sh {n} --quick` (quick) or `scripts/experiments/experiment.sh {n}` (full).")
            continue
        meta = read_json(os.path.join(d, "meta.json"))
        mode = "QUICK run (small budget; not a reproduction of the paper's numbers)" if meta["quick"] else "full run"
        parts.append(f"**{mode}.** Command: `scripts/experiments/experiment.sh {n}{' --quick' if meta['quick'] else ''}`; "
                     f"{meta.get('iterations')} iterations per run"
                     + (f", seeds {meta['seeds']}" if "seeds" in meta else "")
                     + (f", base gait from `{meta['base_gait_from']}`" if "base_gait_from" in meta else "")
                     + ". " + ("Full run not made yet: `scripts/experiments/experiment.sh %s` (see its --help for the time)." % n
                               if meta["quick"] else ""))
        parts.append(notes[n])
        for t in tables[n]:
            parts.append(md_of(os.path.join(d, t)))
        pngs = sorted(f for f in os.listdir(d) if f.endswith(".png"))
        if pngs:
            parts.append(" ".join(f'<img src="exp{n}/{f}" width="360" alt="{f}">' for f in pngs))
        if n == "3":
            parts += layered_rcss(results)
            parts += turning_repeats(results)
            parts += waypoint_courses(results)
    with open(os.path.join(results, "README.md"), "w") as f:
        f.write("\n\n".join(parts) + "\n")
    say(f"wrote {os.path.join(results, 'README.md')}")
