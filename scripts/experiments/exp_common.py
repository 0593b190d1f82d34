"""What the experiment scripts share: paths, the paper's figures, reading and writing run files
(history.jsonl and best.json through scripts/lib/gs_formats.py, in today's version whatever wrote them)."""
import json
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "lib"))
import gs_formats  # noqa: E402  (scripts/lib: the run files' versions)



TRIAL_LINE = re.compile(r"trial (\d+) as robot .*?: F ([-+0-9.eE]+|nan|-?inf), speed ([-+0-9.eE]+) m/s")


TRIAL_LINE = re.compile(r"trial (\d+) as robot .*?: F ([-+0-9.eE]+|nan|-?inf), speed ([-+0-9.eE]+) m/s")
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PAPER_SPEEDS = {"pso": 0.56, "pclpso": 0.65, "constant": 0.65, "variable": 0.74}


PAPER_SPEEDS = {"pso": 0.56, "pclpso": 0.65, "constant": 0.65, "variable": 0.74}
EXPERIMENTS = ("1", "1b", "2", "3")


EXPERIMENTS = ("1", "1b", "2", "3")
PAPER_TABLE2 = {"a0": 0.1954, "a1": 0.0831, "a2": -8.7899, "a3": 98.7102, "a4": -293.648,
                "Ds": 0.141, "Hsw": 0.083, "Ts": 0.168, "Td": 0.016}



def say(msg):
    print(f"experiment: {msg}", flush=True)



def read_json(path):
    with open(path) as f:
        return json.load(f)



def write_json(path, obj):
    with open(path, "w") as f:
        json.dump(obj, f, indent=2)
        f.write("\n")



def read_history(run_dir):
    """The rounds of run_dir/history.jsonl in today's version (exits naming the file for one it cannot read)."""
    try:
        return gs_formats.read_history(os.path.join(run_dir, "history.jsonl"))
    except gs_formats.FormatError as e:
        sys.exit(f"experiment: {e}")


def read_best(run_dir):
    """run_dir/best.json in today's version (exits naming the file for one it cannot read)."""
    try:
        return gs_formats.read_best(os.path.join(run_dir, "best.json"))
    except gs_formats.FormatError as e:
        sys.exit(f"experiment: {e}")


# ---- the cluster: one optimisation through scripts/run.sh ---------------------------------------

def walk_config(exp_cfg, cfg_path):
    """The run config an experiment's arms build on, with the parameters named in the experiment's
    "drop" list taken out of the search (they keep the base gait's value)."""
    path = os.path.normpath(os.path.join(os.path.dirname(cfg_path), exp_cfg["walk"]))
    walk = read_json(path)
    drop = set(exp_cfg.get("drop", []))
    unknown = drop - {p["name"] for p in walk["parameters"]}
    if unknown:
        sys.exit(f"experiment: {cfg_path}: \"drop\" names {sorted(unknown)}, which {path} does not optimize")
    walk["parameters"] = [p for p in walk["parameters"] if p["name"] not in drop]
    return path, walk


# ---- experiment 1 -------------------------------------------------------------------------------

def best_of(runs):
    return max(runs, key=lambda r: read_history(r)[-1]["gbest_fitness"])
