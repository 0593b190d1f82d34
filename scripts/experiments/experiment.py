#!/usr/bin/python3
"""The paper's three experiments (scripts/experiments/experiment.sh is the entry point; see its --help).

usage: scripts/experiments/experiment.py N [--quick] [--out DIR] [--build DIR]

Reads configs/exp/expN.json, runs the optimisations with scripts/run.sh (the project's own cluster:
one gaitswarm-sim, the master, a swap per swarm, a particle client per particle), replays the
best gaits on a gaitswarm-sim of its own (gaitswarm-agent trial, goto, plan), and writes into
the output folder: runs/<arm>-s<seed>/ (history.jsonl, best.json, run_config.json, the master's
log gzipped), table*.json/.csv/.md and fig*.png.

This file holds the experiments themselves; what they are made of is in its neighbours:
exp_runner.py (running an optimisation, the arms' configs, replays on a gaitswarm-sim of its own,
the real-server trial), exp_tables.py (tables and results/README.md), exp_figures.py (figures),
exp_common.py (paths, the paper's figures, run files), over scripts/lib/ (gs_agent.py, servers.py).
"""
import argparse
import copy
import json
import os
import shutil
import subprocess
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from exp_common import EXPERIMENTS, PAPER_SPEEDS, PAPER_TABLE2, ROOT, best_of, gs_formats, read_best, read_history, read_json, say, walk_config, write_json  # noqa: E402
from exp_runner import Sim, arm_config, evaluations_to_speed, plan_csv, real_server_trial, run_optimisation  # noqa: E402
from exp_figures import convergence_by_evaluations, convergence_figure, finish, swing_of  # noqa: E402
from exp_tables import write_readme, write_table  # noqa: E402
import refine  # noqa: E402  (scripts/lib: the box around a gait)



def experiment1(cfg, cfg_path, out, quick, build):
    walk_path, walk = walk_config(cfg, cfg_path)
    iterations = cfg["iterations"]["quick" if quick else "full"]
    arms = {}
    for arm, over in cfg["arms"].items():
        for seed in cfg["seeds"]:
            c = arm_config(walk, over, seed, iterations)
            arms.setdefault(arm, []).append(
                run_optimisation(f"exp1 {arm} seed {seed}", c, os.path.join(out, "runs", f"{arm}-s{seed}"), build))

    # replays: each run's best gait walks a trial (the best of each arm's trial gives x_f at each
    # double support, Fig. 5) and is planned (Figs. 6-7)
    sim = Sim(build, out)
    rows, xf, plans = [], {}, {}
    try:
        for arm, runs in arms.items():
            replays = {}
            for r in runs:
                h = read_history(r)[-1]
                t = replays[r] = sim.trial(os.path.join(r, "best.json"))
                rows.append({"arm": arm, "seed": read_json(os.path.join(r, "run_config.json"))["seed"],
                             "algorithm": read_json(os.path.join(r, "run_config.json"))["algorithm"],
                             "swarms": h.get("swarms", len(h.get("lbest_fitness", [])) or None),
                             "positions": h["positions"], "evaluations": h["evaluations"],
                             "gbest_F": h["gbest_fitness"], "replay_F": t["F"], "replay_speed": t["speed"],
                             "replay_fell": t["fell"], "paper_speed": PAPER_SPEEDS[arm],
                             "run": os.path.relpath(r, out)})
                say(f"exp1 replay {arm} {os.path.basename(r)}: F {t['F']:.3f}, speed {t['speed']:.3f} m/s")
            best = best_of(runs)
            xf[arm] = replays[best]
            plans[arm] = plan_csv(build, os.path.join(best, "best.json"), os.path.join(out, f"plan-{arm}.csv"))
    finally:
        sim.close()

    # table: per run, then per arm (mean and spread over seeds)
    cols = [("arm", "arm"), ("seed", "seed"), ("algorithm", "algorithm"), ("positions", "positions (budget)"),
            ("evaluations", "evaluations"), ("gbest_F", "gBest F"), ("replay_F", "replay F"),
            ("replay_speed", "replay speed m/s"), ("replay_fell", "replay fell"), ("paper_speed", "paper speed m/s"),
            ("run", "run folder")]
    write_table(out, "table-runs", rows, cols, "Experiment 1: every run")
    summary = []
    for arm in arms:
        rs = [r for r in rows if r["arm"] == arm]
        sp = [r["replay_speed"] for r in rs]
        fs = [r["gbest_F"] for r in rs]
        summary.append({"arm": arm, "seeds": len(rs), "positions": rs[0]["positions"],
                        "evaluations_mean": sum(r["evaluations"] for r in rs) / len(rs),
                        "gbest_F_mean": sum(fs) / len(fs), "gbest_F_min": min(fs), "gbest_F_max": max(fs),
                        "speed_mean": sum(sp) / len(sp), "speed_best": max(sp), "paper_speed": PAPER_SPEEDS[arm]})
    if "pso" in arms and "pclpso" in arms:
        a = next(s for s in summary if s["arm"] == "pso")
        b = next(s for s in summary if s["arm"] == "pclpso")
        gain = (b["speed_best"] / a["speed_best"] - 1) * 100 if a["speed_best"] > 0 else None
        for s in summary:
            s["best_speed_gain_pclpso_over_pso_pct"] = gain
            s["paper_gain_pct"] = 16.0
    write_table(out, "table-speeds", summary,
                [("arm", "arm"), ("seeds", "seeds"), ("positions", "positions per run"),
                 ("evaluations_mean", "evaluations (mean)"), ("gbest_F_mean", "gBest F mean"),
                 ("gbest_F_min", "min"), ("gbest_F_max", "max"), ("speed_mean", "speed mean m/s"),
                 ("speed_best", "best speed m/s"), ("paper_speed", "paper m/s"),
                 ("best_speed_gain_pclpso_over_pso_pct", "gain % (ours)"), ("paper_gain_pct", "gain % (paper)")],
                "Experiment 1: PSO against multi-swarm PCLPSO, equal budgets")

    convergence_figure(os.path.join(out, "fig4-convergence.png"), arms,
                       "Fig. 4: gBest F, PSO vs PCLPSO (band: min-max over seeds)")
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    for arm, t in xf.items():
        v = t.get("x_f", [])
        fell = f", fell after {t['walked']:.1f} s" if t["fell"] else ""
        ax.plot(range(1, len(v) + 1), v, marker=".", label=f"{arm} best gait ({t['speed']:.2f} m/s{fell})")
    ax.axhline(0.03, color="grey", ls=":", lw=1)
    ax.axhline(-0.03, color="grey", ls=":", lw=1, label="th of Eq. 22")
    finish(fig, ax, "double support", "x_f (Eq. 21), m", "Fig. 5: x_f over a 10 s walk", os.path.join(out, "fig5-xf.png"))
    for fig_no, axis, label in ((6, "z", "height"), (7, "x", "forward position")):
        fig, ax = plt.subplots(figsize=(6.4, 3.6))
        for arm, cols_ in plans.items():
            t, x, z = swing_of(cols_)
            ax.plot(t, z if axis == "z" else x, ".", ms=2, label=f"{arm} best gait")
        finish(fig, ax, "t, s", f"swing foot {axis}, m", f"Fig. {fig_no}: swing foot {label} (planned, 8 steps)", os.path.join(out, f"fig{fig_no}-swing-{axis}.png"))
    write_json(os.path.join(out, "meta.json"), {"experiment": 1, "quick": quick, "walk_config": os.path.relpath(walk_path, ROOT),
                                                "iterations": iterations, "seeds": cfg["seeds"]})


# ---- experiment 1b: PCLPSO against pagmo2's CMA-ES, xNES and SaDE ------------------------------

EXP1B_TARGET_SPEED = 0.74  # m/s: the paper's best (variable CoM height); evaluations each arm needed to reach it


EXP1B_TARGET_SPEED = 0.74  # m/s: the paper's best (variable CoM height); evaluations each arm needed to reach it
EXP1B_SECOND_SPEED = 0.644  # m/s: experiment 1's PCLPSO (mean of its replays), a target every arm can reach



def experiment1b(cfg, cfg_path, out, quick, build, only_arms=None, no_run=False):
    walk_path, walk = walk_config(cfg, cfg_path)
    mode = "quick" if quick else "full"
    # equal budgets: every arm gets the rounds whose positions come closest to the experiment's
    # (positions_per_iteration x (iterations + 1)), half up: two swarms of 8 run half the rounds
    budget = cfg["positions_per_iteration"] * (cfg["iterations"][mode] + 1)
    arms, budgets = {}, {}
    for arm, over in cfg["arms"].items():
        per_round = over["swarms"] * over["particles"]
        iterations = max(2, int(budget / per_round + 0.5)) - 1
        budgets[arm] = per_round * (iterations + 1)
        if only_arms and arm not in only_arms:
            continue
        for seed in cfg["seeds"]:
            c = arm_config(walk, over, seed, iterations)
            run_dir = os.path.join(out, "runs", f"{arm}-s{seed}")
            if no_run:
                # tables only: the runs that finished (their config is this one, the run cleaned up after)
                done = (os.path.exists(os.path.join(run_dir, "trials.jsonl"))
                        and not os.path.exists(os.path.join(run_dir, "checkpoint.json"))
                        and os.path.exists(os.path.join(run_dir, "run_config.json"))
                        and read_json(os.path.join(run_dir, "run_config.json")) == c)
                if done:
                    arms.setdefault(arm, []).append(run_dir)
                else:
                    say(f"exp1b {arm} seed {seed}: not run (--no-run), left out of the tables")
                continue
            arms.setdefault(arm, []).append(run_optimisation(f"exp1b {arm} seed {seed}", c, run_dir, build))

    # replays: each run's best gait on a gaitswarm-sim of our own, and on a fresh real rcssserver3d
    sys.path.insert(0, os.path.join(ROOT, "scripts", "lib"))
    import servers  # noqa: E402
    rdir = servers.rcss_dir()
    if rdir is None:
        say("exp1b: no rcssserver3d build ($RCSS_DIR or ~/rcss, ../shared/tools/build-rcssserver3d.sh): "
            "the real-server column stays empty")
    sim = Sim(build, out)
    rows = []
    try:
        for arm, runs in arms.items():
            for r in runs:
                h = read_history(r)[-1]
                rc = read_json(os.path.join(r, "run_config.json"))
                gait = os.path.join(r, "best.json")
                # a run's replays are kept beside it (replays.json) and reused while its best.json is the
                # same (compared in today's version: a file only rewritten in a newer format is the same)
                cache = os.path.join(r, "replays.json")
                best_text = open(gait).read()
                kept = read_json(cache) if os.path.exists(cache) else {}
                same = "best" in kept and (gs_formats.upgrade(json.loads(kept["best"]), gs_formats.BEST, cache)
                                           == gs_formats.upgrade(json.loads(best_text), gs_formats.BEST, gait))
                if same and (kept.get("rcss") is not None or rdir is None):
                    t, real = kept["sim"], kept["rcss"]
                else:
                    t = sim.trial(gait)
                    real = real_server_trial(build, gait, rdir)
                    write_json(cache, {"best": best_text, "sim": t, "rcss": real})
                rows.append({"arm": arm, "seed": rc["seed"], "algorithm": rc["algorithm"], "swarms": rc["swarms"],
                             "particles": rc["particles"], "iterations": rc["iterations"], "positions": h["positions"],
                             "evaluations": h["evaluations"], "gbest_F": h["gbest_fitness"], "replay_F": t["F"],
                             "replay_speed": t["speed"], "replay_fell": t["fell"],
                             "rcss_speed": real.get("speed") if real else None,
                             "rcss_fell": real.get("fell") if real else None,
                             "evaluations_to_target": evaluations_to_speed(r, EXP1B_TARGET_SPEED),
                             "evaluations_to_second": evaluations_to_speed(r, EXP1B_SECOND_SPEED),
                             "run": os.path.relpath(r, out)})
                say(f"exp1b replay {arm} {os.path.basename(r)}: F {t['F']:.3f}, speed {t['speed']:.3f} m/s"
                    + (f", rcssserver3d {real.get('speed', float('nan')):.3f} m/s" if real else ""))
    finally:
        sim.close()

    cols = [("arm", "arm"), ("seed", "seed"), ("algorithm", "algorithm"), ("swarms", "swarms"),
            ("particles", "particles"), ("iterations", "iterations"), ("positions", "positions (budget)"),
            ("evaluations", "evaluations"), ("gbest_F", "gBest F"), ("replay_speed", "gaitswarm-sim m/s"),
            ("replay_fell", "fell"), ("rcss_speed", "rcssserver3d m/s"), ("rcss_fell", "fell (rcss)"),
            ("evaluations_to_target", f"evaluations to {EXP1B_TARGET_SPEED} m/s"),
            ("evaluations_to_second", f"evaluations to {EXP1B_SECOND_SPEED} m/s"), ("run", "run folder")]
    write_table(out, "table-runs", rows, cols, "Experiment 1b: every run")
    summary = []
    for arm in arms:
        rs = [r for r in rows if r["arm"] == arm]

        def mean(key):
            v = [r[key] for r in rs if r[key] is not None]
            return sum(v) / len(v) if v else None
        reached = [r["evaluations_to_target"] for r in rs if r["evaluations_to_target"] is not None]
        reached2 = [r["evaluations_to_second"] for r in rs if r["evaluations_to_second"] is not None]
        summary.append({"arm": arm, "algorithm": rs[0]["algorithm"], "swarms": rs[0]["swarms"],
                        "particles": rs[0]["particles"], "seeds": len(rs), "positions": budgets[arm],
                        "gbest_F_mean": mean("gbest_F"), "gbest_F_min": min(r["gbest_F"] for r in rs),
                        "gbest_F_max": max(r["gbest_F"] for r in rs), "speed_mean": mean("replay_speed"),
                        "speed_best": max(r["replay_speed"] for r in rs), "rcss_speed_mean": mean("rcss_speed"),
                        "reached_target": f"{len(reached)}/{len(rs)}",
                        "evaluations_to_target_mean": sum(reached) / len(reached) if reached else None,
                        "reached_second": f"{len(reached2)}/{len(rs)}",
                        "evaluations_to_second_mean": sum(reached2) / len(reached2) if reached2 else None})
    best = max(summary, key=lambda x: x["gbest_F_mean"])
    for x in summary:
        x["gbest_F_vs_best_pct"] = (x["gbest_F_mean"] / best["gbest_F_mean"] - 1) * 100 if best["gbest_F_mean"] else None
    write_table(out, "table-speeds", summary,
                [("arm", "arm"), ("algorithm", "algorithm"), ("swarms", "swarms"), ("particles", "particles"),
                 ("seeds", "seeds"), ("positions", "positions per run"), ("gbest_F_mean", "gBest F mean"),
                 ("gbest_F_min", "min"), ("gbest_F_max", "max"), ("gbest_F_vs_best_pct", "F vs best arm %"),
                 ("speed_mean", "gaitswarm-sim m/s mean"), ("speed_best", "best"),
                 ("rcss_speed_mean", "rcssserver3d m/s mean"), ("reached_target", f"runs reaching {EXP1B_TARGET_SPEED} m/s"),
                 ("evaluations_to_target_mean", "evaluations to it (mean of those)"),
                 ("reached_second", f"runs reaching {EXP1B_SECOND_SPEED} m/s"),
                 ("evaluations_to_second_mean", "evaluations to it (mean of those)")],
                "Experiment 1b: PCLPSO against CMA-ES, xNES and SaDE at equal budgets",
                f"Best arm by mean gBest F: {best['arm']} ({best['algorithm']}).")
    convergence_by_evaluations(os.path.join(out, "fig-convergence.png"), arms,
                               "gBest F against evaluations (band: min-max over seeds)")
    write_json(os.path.join(out, "meta.json"), {"experiment": "1b", "quick": quick,
                                                "walk_config": os.path.relpath(walk_path, ROOT),
                                                "iterations": cfg["iterations"][mode], "seeds": cfg["seeds"],
                                                "seeds_per_arm": {a: [read_json(os.path.join(r, "run_config.json"))["seed"]
                                                                      for r in rs] for a, rs in arms.items()},
                                                "budgets": budgets, "best_arm": best["arm"]})


# ---- experiment 2 -------------------------------------------------------------------------------

def layered_base(spec, results):
    """The best gait of an earlier experiment ("exp1:pclpso": one arm, "exp2": any arm; a list:
    the first that has one) that walked without falling (F > 0), or None."""
    if not spec:
        return None
    for one in ([spec] if isinstance(spec, str) else spec):
        exp, _, arm = one.partition(":")
        runs_dir = os.path.join(results, exp, "runs")
        if not os.path.isdir(runs_dir):
            continue
        runs = [os.path.join(runs_dir, d) for d in sorted(os.listdir(runs_dir))
                if d.startswith(arm) and os.path.exists(os.path.join(runs_dir, d, "best.json"))]
        runs = [r for r in runs if read_history(r)[-1]["gbest_fitness"] > 0]
        if runs:
            return best_of(runs)
    return None



def experiment2(cfg, cfg_path, out, quick, build, results):
    walk_path, walk = walk_config(cfg, cfg_path)
    iterations = cfg["iterations"]["quick" if quick else "full"]
    seeds = cfg["seeds_quick"] if quick else cfg["seeds"]
    base_run = layered_base(cfg.get("base_gait_from"), results)
    base = walk["objective_config"].get("gait", "default")
    if base_run:
        base = read_best(base_run)["gait"]
        say(f"exp2: base gait = the best of {os.path.relpath(base_run, ROOT)}")
    else:
        say(f"exp2: base gait = {base} (no {cfg.get('base_gait_from')} results found)")
    arms = {}
    for arm, spec in cfg["arms"].items():
        over = dict(cfg["optimizer"])
        over["parameters"] = copy.deepcopy(walk["parameters"]) + copy.deepcopy(spec["add"])
        oc = copy.deepcopy(walk["objective_config"])
        g = copy.deepcopy(base) if isinstance(base, dict) else base
        if arm == "constant" and isinstance(g, dict):
            g.update({"a1": 0.0, "a2": 0.0, "a3": 0.0, "a4": 0.0})
        oc["gait"] = g
        over["objective_config"] = oc
        for seed in seeds:
            c = arm_config(walk, over, seed, iterations)
            arms.setdefault(arm, []).append(
                run_optimisation(f"exp2 {arm} seed {seed}", c, os.path.join(out, "runs", f"{arm}-s{seed}"), build))

    sim = Sim(build, out)
    rows, plans = [], {}
    try:
        for arm, runs in arms.items():
            for r in runs:
                h = read_history(r)[-1]
                t = sim.trial(os.path.join(r, "best.json"))
                rows.append({"arm": arm, "seed": read_json(os.path.join(r, "run_config.json"))["seed"],
                             "positions": h["positions"], "evaluations": h["evaluations"],
                             "gbest_F": h["gbest_fitness"], "replay_F": t["F"], "replay_speed": t["speed"],
                             "replay_fell": t["fell"], "paper_speed": PAPER_SPEEDS[arm], "run": os.path.relpath(r, out)})
                say(f"exp2 replay {arm} {os.path.basename(r)}: F {t['F']:.3f}, speed {t['speed']:.3f} m/s")
            plans[arm] = plan_csv(build, os.path.join(best_of(runs), "best.json"), os.path.join(out, f"plan-{arm}.csv"))
    finally:
        sim.close()
    write_table(out, "table-speeds", rows,
                [("arm", "arm"), ("seed", "seed"), ("positions", "positions (budget)"), ("evaluations", "evaluations"),
                 ("gbest_F", "gBest F"), ("replay_F", "replay F"), ("replay_speed", "replay speed m/s"),
                 ("replay_fell", "replay fell"), ("paper_speed", "paper m/s"), ("run", "run folder")],
                "Experiment 2: constant against variable CoM height and ZMP ramp",
                "Paper: 0.65 m/s (constant, from experiment 1) and 0.74 m/s (variable).")
    best_var = read_best(best_of(arms["variable"]))["gait"]
    t2 = [{"parameter": k, "ours": best_var.get(k), "paper": v} for k, v in PAPER_TABLE2.items()]
    t2 += [{"parameter": k, "ours": best_var.get(k), "paper": None} for k in ("Dw", "x_f", "p_xmin", "p_xmax", "Zmp_off")]
    write_table(out, "table2", t2, [("parameter", "parameter"), ("ours", "ours (best variable gait)"), ("paper", "paper Table 2")],
                "Table 2: the optimized forward-walk parameters (SI units: m, s)")
    convergence_figure(os.path.join(out, "fig-convergence.png"), arms, "gBest F, constant vs variable CoM height")
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    for arm, c in plans.items():
        ax.plot(c["t"], c["com_z"], label=f"{arm} best gait")
    finish(fig, ax, "t, s", "pendulum CoM height, m", "Fig. 8: vertical CoM (planned)", os.path.join(out, "fig8-com-z.png"))
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    c = plans["variable"]
    ax.plot(c["t"], c["com_x"], label="CoM x")
    ax.plot(c["t"], c["zmp_ref_x"], label="ZMP reference x")
    ax.plot(c["t"], c["zmp_x"], ":", label="ZMP of the CoM (Eq. 3)")
    finish(fig, ax, "t, s", "x, m", "Fig. 9: CoM and ZMP in x, best variable gait (planned)", os.path.join(out, "fig9-com-zmp-x.png"))
    write_json(os.path.join(out, "meta.json"), {"experiment": 2, "quick": quick, "walk_config": os.path.relpath(walk_path, ROOT),
                                                "iterations": iterations, "seeds": seeds,
                                                "base_gait_from": os.path.relpath(base_run, ROOT) if base_run else base})


# ---- experiment 3 -------------------------------------------------------------------------------

def experiment3(cfg, cfg_path, out, quick, build, results):
    walk_path, walk = walk_config(cfg, cfg_path)
    iterations = cfg["iterations"]["quick" if quick else "full"]
    # the base gait: a gait file of the config's ("base_gait"), else an earlier experiment's best
    base_file = os.path.normpath(os.path.join(os.path.dirname(cfg_path), cfg["base_gait"])) if cfg.get("base_gait") else None
    base_run = None if base_file else layered_base(cfg.get("base_gait_from"), results)
    gait = walk["objective_config"].get("gait", "default")
    if base_file:
        g = read_json(base_file)
        gait = g.get("gait", g)
        say(f"exp3: layer 1 starts from {os.path.relpath(base_file, ROOT)}")
    elif base_run:
        gait = read_best(base_run)["gait"]
        say(f"exp3: layer 1 starts from the best of {os.path.relpath(base_run, ROOT)}")
    # overlapping layered learning: each layer searches the parameters of the layer before (the
    # config's "parameters" for the first) and adds its own; with the layer's "box" the inherited
    # ones are searched in that fraction of their range around the gait the layer starts from (the
    # new ones over their whole range)
    searched = []
    layer_runs = []
    for n, layer in enumerate(cfg["layers"]):
        inherited = copy.deepcopy(cfg["parameters"]) if n == 0 else searched
        added = copy.deepcopy(layer.get("add", []))
        box = layer.get("box")
        params = []
        for p in inherited:
            if box and isinstance(gait, dict) and p["name"] in gait:
                params.append(refine.box_around(p, gait[p["name"]], box))
            else:
                params.append(copy.deepcopy(p))
        params += copy.deepcopy(added)
        searched = [copy.deepcopy(p) for p in inherited] + added
        over = dict(cfg["optimizer"])
        over["parameters"] = params
        over["objective"] = layer.get("objective", walk.get("objective", "walk_forward"))
        oc = copy.deepcopy(walk["objective_config"])
        oc["gait"] = gait
        trial = oc.setdefault("trial", {})
        # walk_fast.json's trials start as a real server's (issue 20's "start": "move"); experiment 3's
        # figures were measured with gaitswarm-sim's reset start, and keep it unless a layer asks
        trial.pop("start", None)
        if over["objective"] == "walk_targets":
            # a walk to targets takes the start disturbances only, and none of a straight trial's keys
            for k in ("duration", "repeats", "perturb"):
                trial.pop(k, None)
        trial.update(copy.deepcopy(layer["trial"]))
        over["objective_config"] = oc
        c = arm_config(walk, over, cfg["seed"], iterations)
        r = run_optimisation(f"exp3 layer {layer['name']}", c, os.path.join(out, "runs", f"layer-{layer['name']}"), build)
        best = read_best(r)
        layer_runs.append((layer["name"], r, best))
        gait = best["gait"]
    final = os.path.join(layer_runs[-1][1], "best.json")
    layer_rows = []
    for (name, r, best), layer in zip(layer_runs, cfg["layers"]):
        h = read_history(r)[-1]
        layer_rows.append({"layer": name, "objective": layer.get("objective", walk.get("objective")),
                           "walks": len(layer["trial"].get("targets", [])) * layer["trial"].get("repeats", 1),
                           "parameters": len(best["names"]), "positions": h["positions"],
                           "evaluations": h["evaluations"], "gbest_F": h["gbest_fitness"],
                           "gbest_speed": h.get("gbest_speed"), "run": os.path.relpath(r, out)})

    # Table 3: the turning test with seeded repeats (scripts/experiments/turning-test.py with goto's
    # default flags), the layered gait from (-7.5, 3) to a target 15 m away
    tt = cfg["turning_test"]
    repeats = tt["repeats"]["quick" if quick else "full"]
    tdir = os.path.join(out, "turning-layered")
    cmd = [sys.executable, os.path.join(ROOT, "scripts", "experiments", "turning-test.py"), "--gait", final,
           "--angles", ",".join(str(a) for a in tt["angles_deg"]), "--repeats", str(repeats),
           "--max-time", str(tt["max_time"]), "--seed", str(tt.get("seed", 1)), "--build", build, "--out", tdir]
    say(f"exp3: the turning test, {repeats} walk(s) per angle: {' '.join(os.path.relpath(x, ROOT) if x.startswith(ROOT) else x for x in cmd[1:])}")
    done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    for line in done.stderr.splitlines():
        say("exp3 " + line)
    if done.returncode != 0:
        sys.exit(f"experiment: the turning test failed (exit {done.returncode})")
    t3 = read_json(os.path.join(tdir, "table3-repeats.json"))
    rows = [{"angle_deg": r["angle_deg"], "walks": r["walks"], "reached": r["reached"], "fell": r["fell"],
             "mean_time_s": r["mean_time_s"], "worst_time_s": r["worst_time_s"], "mean_speed": r["mean_speed"],
             "worst_speed": r["worst_speed"], "paper_time_s": r["paper_time_s"], "paper_speed": r["paper_speed"]}
            for r in t3["rows"]]
    write_table(out, "table3", rows,
                [("angle_deg", "initial angle deg"), ("walks", "walks"), ("reached", "reached"), ("fell", "fell"),
                 ("mean_time_s", "mean time s"), ("worst_time_s", "worst time s"), ("mean_speed", "mean speed m/s"),
                 ("worst_speed", "worst speed m/s"), ("paper_time_s", "time s (paper)"),
                 ("paper_speed", "speed m/s (paper)")],
                "Table 3: turning test (gaitswarm-agent goto with the layered gait, gaitswarm-sim)",
                f"{repeats} seeded walks per angle (start heading +-3 deg around it, up to 0.3 s more standing, GYR "
                "noise of one last digit) with goto's default flags, from (-7.5, 3) to a target 15 m away; speed = 15 m "
                "/ time, as the paper's (15 / 21.27 = 0.705). Every walk: turning-layered/turning.jsonl; paths: "
                "fig-turning-paths.png. On rcssserver3d: scripts/experiments/turning-test.py --gait "
                "results/exp3/runs/layer-" + layer_runs[-1][0] + "/best.json --server rcss --out "
                "results/exp3/turning-layered-rcss (docs/omni-walk.md).")
    write_table(out, "table-layers", layer_rows,
                [("layer", "layer"), ("objective", "objective"), ("walks", "walks per evaluation"),
                 ("parameters", "parameters searched"), ("positions", "positions"), ("evaluations", "evaluations"),
                 ("gbest_F", "gBest F"), ("gbest_speed", "gBest speed m/s"), ("run", "run")],
                "Experiment 3: the layers",
                "a walk_targets layer's F is its walks' mean target score: distance / time for a walk that reached "
                "its target (and, with stop_radius, stood within it) in time, else distance made good / time allowed, "
                "less the fall penalty after a fall (agent/runtime/fitness.hpp)")
    if os.path.exists(os.path.join(tdir, "turning-paths.png")):
        shutil.copyfile(os.path.join(tdir, "turning-paths.png"), os.path.join(out, "fig-turning-paths.png"))
    write_json(os.path.join(out, "meta.json"), {"experiment": 3, "quick": quick, "walk_config": os.path.relpath(walk_path, ROOT),
                                                "iterations": iterations, "turning_repeats": repeats,
                                                "layers": [name for name, _, _ in layer_runs],
                                                "base_gait_from": os.path.relpath(base_file or base_run, ROOT) if (base_file or base_run) else "walk config"})



def main():
    ap = argparse.ArgumentParser(description="the paper's experiments (see scripts/experiments/experiment.sh --help)")
    ap.add_argument("n", choices=EXPERIMENTS)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--results", default=os.path.join(ROOT, "results"),
                    help="where earlier experiments' results are read from (layered learning)")
    ap.add_argument("--seeds", help="comma-separated seeds instead of the config's")
    ap.add_argument("--iterations", type=int, help="iterations instead of the mode's")
    ap.add_argument("--arms", help="experiment 1b: comma-separated arms of the config to run (default: all)")
    ap.add_argument("--no-run", action="store_true",
                    help="experiment 1b: start no run; replay and table the runs of the seeds and arms that finished")
    a = ap.parse_args()
    cfg_path = os.path.join(ROOT, "configs", "exp", f"exp{a.n}.json")
    cfg = read_json(cfg_path)
    if a.seeds:
        seeds = [int(x) for x in a.seeds.split(",")]
        cfg["seeds"] = cfg["seeds_quick"] = seeds
        cfg["seed"] = seeds[0]
    if a.iterations:
        cfg["iterations"] = {"quick": a.iterations, "full": a.iterations}
    out = os.path.abspath(a.out or os.path.join(ROOT, "results", f"exp{a.n}"))
    os.makedirs(out, exist_ok=True)
    build = os.path.abspath(a.build)
    t0 = time.time()
    say(f"experiment {a.n} ({'quick' if a.quick else 'full'}) into {out}")
    if a.n == "1":
        experiment1(cfg, cfg_path, out, a.quick, build)
    elif a.n == "1b":
        experiment1b(cfg, cfg_path, out, a.quick, build,
                     only_arms=a.arms.split(",") if a.arms else None, no_run=a.no_run)
    elif a.n == "2":
        experiment2(cfg, cfg_path, out, a.quick, build, os.path.abspath(a.results))
    else:
        experiment3(cfg, cfg_path, out, a.quick, build, os.path.abspath(a.results))
    if os.path.dirname(out) == os.path.abspath(a.results):
        write_readme(os.path.abspath(a.results))
    say(f"experiment {a.n} done in {time.time() - t0:.0f} s; tables and figures in {out}")



if __name__ == "__main__":
    main()
