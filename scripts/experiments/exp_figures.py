"""The experiments' figures (matplotlib, headless)."""
import json
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from exp_common import ROOT, read_history, say  # noqa: E402


# ---- figures ------------------------------------------------------------------------------------

def save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)
    say(f"wrote {os.path.relpath(path, ROOT)}")



def finish(fig, ax, xlabel, ylabel, title, path, legend_size=None):
    """Labels, a light grid and the legend on `ax`, then `fig` saved to `path` (save)."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=legend_size)
    save(fig, path)


def best_so_far(run):
    """(evaluations, best F so far) after every trial of a run, from its trials.jsonl."""
    xs, ys, best = [], [], -math.inf
    with open(os.path.join(run, "trials.jsonl")) as f:
        for i, line in enumerate(f, 1):
            best = max(best, json.loads(line)["F"])
            xs.append(i)
            ys.append(best)
    return xs, ys



def convergence_figure(path, arms, title):
    """Best F so far against trials run, per arm: the mean over seeds and the min-max band (Fig. 4)."""
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for arm, runs in arms.items():
        series = [best_so_far(r) for r in runs]
        n = min(len(s[0]) for s in series)
        if n == 0:
            continue
        x = series[0][0][:n]
        ys = [[s[1][i] for s in series] for i in range(n)]
        mean = [sum(v) / len(v) for v in ys]
        ax.plot(x, mean, label=f"{arm} (mean of {len(runs)} seeds)")
        ax.fill_between(x, [min(v) for v in ys], [max(v) for v in ys], alpha=0.25)
    ax.set_xlabel("walk trials (evaluations)")
    ax.set_ylabel("best F so far (Eq. 23, maximised)")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend()
    save(fig, path)



def swing_of(cols):
    """The swing foot of each sample: the foot that is higher (z > 1 mm), as (t, x, z)."""
    t, x, z = [], [], []
    for i in range(len(cols["t"])):
        lz, rz = cols["lfoot_z"][i], cols["rfoot_z"][i]
        if max(lz, rz) > 0.001:
            left = lz > rz
            t.append(cols["t"][i])
            x.append(cols["lfoot_x" if left else "rfoot_x"][i])
            z.append(lz if left else rz)
    return t, x, z



def history_curve(run):
    """(evaluations, gBest F) at every report round of a run."""
    h = read_history(run)
    return [r["evaluations"] for r in h], [r["gbest_fitness"] for r in h]



def convergence_by_evaluations(path, arms, title):
    """gBest F against evaluations per arm: the mean over seeds and the min-max band, each run's
    curve a step function of its report rounds sampled on a common grid."""
    fig, ax = plt.subplots(figsize=(6.8, 4.2))
    for arm, runs in arms.items():
        curves = [history_curve(r) for r in runs]
        top = min(c[0][-1] for c in curves)
        grid = [top * i / 100 for i in range(1, 101)]

        def at(curve, e):
            xs, ys = curve
            v = ys[0]
            for x, y in zip(xs, ys):
                if x <= e:
                    v = y
            return v
        vals = [[at(c, e) for c in curves] for e in grid]
        ax.plot(grid, [sum(v) / len(v) for v in vals], label=f"{arm} (mean of {len(runs)} seeds)")
        ax.fill_between(grid, [min(v) for v in vals], [max(v) for v in vals], alpha=0.2)
    ax.set_xlabel("evaluations (walk trials of the run)")
    ax.set_ylabel("gBest F (Eq. 23, maximised)")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, path)
