#!/usr/bin/python3
"""Table 3's turning test with repeats: `gaitswarm-agent goto` walks a gait to a target 15 m away
from (-7.5, 3), the robot turned away from it by each initial angle, several times per angle with
seeded start disturbances, on gaitswarm-sim or on a real rcssserver3d (a fresh server per walk), in
play mode PlayOn (set with the trainer's playMode).

usage: scripts/experiments/turning-test.py [--gait FILE] [--angles 30,45,60,90] [--repeats 5]
                                           [--seed 1] [--server ours|rcss] [--rcss DIR] [--idle S]
                                           [--out DIR] [--goto-args "..."] [--max-time S]

Each walk i of angle A draws its disturbances (`goto --perturb-seed`) from seed * 100000 + A * 100
+ i: the start heading in +-3 deg around A, up to 0.3 s more standing, GYR noise of one unit of its
last printed digit every cycle (what configs/walk_fast.json's evaluations have). goto runs with its
default flags unless --goto-args says otherwise. Writes into --out (default results/exp3/turning):
  turning.jsonl        every walk's summary line (goto --json's), with angle, seed and server
  table3-repeats.md    per angle: reached/N, fallen, mean and worst time and speed, the paper's
  table3-repeats.json  the same rows
  turning-paths.png    every walk's torso path (reached, fallen, out of time)
speed = 15 m / time, as the paper's (15 / 21.27 = 0.705). A walk that reached the target and fell
afterwards (in the stop) counts as reached and as fallen.
"""
import argparse
import json
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "scripts", "lib"))
import goto_runs  # noqa: E402

PAPER = {30: (21.27, 0.705), 45: (21.45, 0.699), 60: (21.78, 0.689), 90: (22.42, 0.669)}
# 3 m beside the centre spot, where rcssserver3d holds the ball before kick-off; and the game in
# PlayOn (servers.play_on): before kick-off rcssserver3d moves a player that crosses into the other
# half 2.5 m back (every walk of the 15 m test was thrown back at x = 0, 8.3 s in, and fell)
START, TARGET = (-7.5, 3.0), (7.5, 3.0)


def walk(agent, gait, server, angle, seed, max_time, extra, timeout):
    args = ["--gait", gait, "--target", TARGET[0], TARGET[1], "--x", START[0], "--y", START[1], "--heading", angle,
            "--max-time", max_time, "--perturb-seed", seed, "--perturb-heading", 3, "--perturb-delay", 0.3,
            "--perturb-gyro-jitter", 0.01, *extra]
    return goto_runs.walk(agent, args, server, "turning-test", timeout)


def table(rows, angles, repeats):
    out = []
    for a in angles:
        rs = [r for r in rows if r["angle"] == a]
        ok = [r for r in rs if r.get("reached")]
        speeds = [15.0 / r["time"] for r in ok]
        times = [r["time"] for r in ok]
        paper = PAPER.get(a)
        out.append({"angle_deg": a, "walks": len(rs), "reached": len(ok), "fell": sum(1 for r in rs if r.get("fell")),
                    "failed": sum(1 for r in rs if "error" in r),
                    "mean_time_s": sum(times) / len(times) if ok else None, "worst_time_s": max(times) if ok else None,
                    "mean_speed": sum(speeds) / len(speeds) if ok else None, "worst_speed": min(speeds) if ok else None,
                    "paper_time_s": paper[0] if paper else None, "paper_speed": paper[1] if paper else None})
    return out


def markdown(rows, title):
    f = lambda v, d=3: "-" if v is None else f"{v:.{d}f}"
    lines = [f"### {title}", "",
             "| initial angle deg | reached | fell | mean time s | worst time s | mean speed m/s | worst speed m/s "
             "| paper time s | paper speed m/s |", "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['angle_deg']} | {r['reached']}/{r['walks']} | {r['fell']} | {f(r['mean_time_s'], 2)} | "
                     f"{f(r['worst_time_s'], 2)} | {f(r['mean_speed'])} | {f(r['worst_speed'])} | "
                     f"{f(r['paper_time_s'], 2)} | {f(r['paper_speed'])} |")
    total = sum(r["walks"] for r in rows)
    lines += ["", f"{sum(r['reached'] for r in rows)} of {total} walks reached the target, "
                  f"{sum(r['fell'] for r in rows)} fell (a fall after reaching counts in both)."]
    return "\n".join(lines) + "\n"


def plot(paths, out):
    plt = goto_runs.pyplot("turning-test")
    if plt is None:
        return
    fig, ax = plt.subplots(figsize=(10, 4.5))
    colours = {30: "tab:blue", 45: "tab:orange", 60: "tab:green", 90: "tab:red", 180: "tab:purple"}
    seen = set()
    for angle, summary, path in paths:
        xs, ys = [p["x"] for p in path], [p["y"] for p in path]
        c = colours.get(angle, "tab:gray")
        label = f"{angle} deg" if angle not in seen else None
        seen.add(angle)
        ax.plot(xs, ys, color=c, lw=0.9, alpha=0.8, label=label)
        if summary.get("fell"):
            ax.plot(xs[-1:], ys[-1:], "x", color=c, ms=8, mew=2)
    ax.plot(*START, "ko", ms=5)
    ax.plot(*TARGET, "k*", ms=12)
    ax.add_patch(plt.Circle(TARGET, 0.2, fill=False, ls="--", color="k"))
    ax.set_xlabel("x, m")
    ax.set_ylabel("y, m (scale stretched)")
    ax.set_title("turning test: torso paths (x: fell)")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower center", fontsize=8, ncol=5)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__.split("\n\n", 1)[1])
    ap.add_argument("--gait", default=os.path.join(ROOT, "configs", "gaits", "omni.json"))
    ap.add_argument("--angles", default="30,45,60,90", help="initial angles, degrees (comma-separated)")
    ap.add_argument("--repeats", type=int, default=5, help="walks per angle")
    ap.add_argument("--max-time", type=float, default=40.0)
    goto_runs.add_arguments(ap, ROOT)
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "exp3", "turning"))
    a = ap.parse_args()
    try:
        angles = [int(x) for x in a.angles.split(",") if x.strip()]
    except ValueError:
        sys.exit(f"turning-test: --angles '{a.angles}' is not a comma-separated list of whole degrees")
    if not angles or any(not -180 <= x <= 180 for x in angles):
        sys.exit("turning-test: --angles: each angle in -180..180 degrees")
    agent, rdir, label = goto_runs.check(a, "turning-test")
    os.makedirs(a.out, exist_ok=True)
    extra = a.goto_args.split()
    rows, paths = [], []
    with open(os.path.join(a.out, "turning.jsonl"), "w") as jsonl, goto_runs.walk_servers(a, rdir) as server_for_walk:
        for angle in angles:
            for i in range(1, a.repeats + 1):
                seed = a.seed * 100000 + abs(angle) * 100 + i + (50 if angle < 0 else 0)
                t0 = time.time()
                with server_for_walk() as srv:
                    path, s = walk(agent, a.gait, srv, angle, seed, a.max_time, extra, timeout=60 + 6 * a.max_time)
                row = {"angle": angle, "seed": seed, "server": label, "wall_s": round(time.time() - t0, 1)}
                row.update({k: v for k, v in s.items() if k not in ("x_f", "summary")})
                rows.append(row)
                jsonl.write(json.dumps(row) + "\n")
                jsonl.flush()
                if path:
                    paths.append((angle, s, path))
                state = s.get("error") or (f"{s['time']:.2f} s, {15.0 / s['time']:.3f} m/s" if s["reached"] else
                                           "not reached") + (" FELL" if s.get("fell") else "")
                print(f"turning-test {label} {angle} deg #{i} (seed {seed}): {state}", file=sys.stderr, flush=True)
    t = table(rows, angles, a.repeats)
    with open(os.path.join(a.out, "table3-repeats.json"), "w") as f:
        json.dump({"gait": os.path.relpath(a.gait, ROOT), "server": label, "repeats": a.repeats, "seed": a.seed,
                   "goto_args": a.goto_args, "rows": t}, f, indent=1)
    md = markdown(t, f"Table 3 with repeats: {os.path.relpath(a.gait, ROOT)} on {label}, {a.repeats} seeded walks per angle")
    with open(os.path.join(a.out, "table3-repeats.md"), "w") as f:
        f.write(md)
    plot(paths, os.path.join(a.out, "turning-paths.png"))
    print(md)


if __name__ == "__main__":
    main()
