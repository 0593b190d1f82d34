#!/usr/bin/python3
"""Waypoint courses beyond Table 3: `gaitswarm-agent goto` walks a gait through a course of via
points (--via, passed without slowing or stopping) to its last point, several times per course
with seeded start disturbances, on gaitswarm-sim or on a real rcssserver3d (a fresh server per
walk, free-running sync mode), in play mode PlayOn.

usage: scripts/experiments/waypoint-course.py [--gait FILE] [--courses square,eight] [--repeats 5]
                                              [--seed 1] [--server ours|rcss] [--rcss DIR] [--idle S]
                                              [--out DIR] [--goto-args "..."] [--max-time S]

The courses (beside the centre spot, where rcssserver3d keeps the ball):
  square  4 m sides around (0, 4): from the corner (-2, 2) facing +x, a 90 deg turn at each of the
          other three corners, back to (-2, 2); 16 m
  eight   a figure of eight of two 1.5 m circles through (0, 3), each drawn as 12 points (chords
          of 0.78 m, 3 cm inside the circle): from (0, 3) facing -y, the right circle anticlockwise,
          the left one clockwise, back to (0, 3); 18.6 m of chords
Walk i of course c draws its disturbances (`goto --perturb-seed`) from seed * 100000 + c * 1000 + i
(c = 1 square, 2 eight): the start heading in +-3 deg, up to 0.3 s more standing, GYR noise of one
unit of its last printed digit every cycle. Writes into --out (default results/exp3/course):
  course.jsonl      every walk's summary (goto --json's): time, path length, deviation (the
                    largest distance of the torso from the course's straight legs), via_times
  course.md         per course: completed/N, fallen, mean and worst time, speed (course length /
                    time), path length, mean and worst deviation
  course.json       the same rows
  course-paths.png  every walk's torso path over the course (x: fell)
"""
import argparse
import json
import math
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "scripts", "lib"))
import goto_runs  # noqa: E402


def square():
    pts = [(-2.0, 2.0), (2.0, 2.0), (2.0, 6.0), (-2.0, 6.0), (-2.0, 2.0)]
    return {"start": pts[0], "heading": 0.0, "points": pts[1:]}


def eight(radius=1.5, per_circle=12, centre=(0.0, 3.0)):
    cx, cy = centre
    right = [(cx + radius + radius * math.cos(math.pi + 2 * math.pi * k / per_circle),
              cy + radius * math.sin(math.pi + 2 * math.pi * k / per_circle)) for k in range(1, per_circle + 1)]
    left = [(cx - radius + radius * math.cos(-2 * math.pi * k / per_circle),
             cy + radius * math.sin(-2 * math.pi * k / per_circle)) for k in range(1, per_circle + 1)]
    # the right circle from its leftmost point anticlockwise starts facing -y, and so does the left
    # circle from its rightmost point clockwise: the crossing is smooth
    return {"start": (cx, cy), "heading": -90.0, "points": right + left}


COURSES = {"square": (1, square), "eight": (2, eight)}


def length(course):
    pts = [course["start"]] + course["points"]
    return sum(math.dist(pts[i - 1], pts[i]) for i in range(1, len(pts)))


def walk(agent, gait, server, course, seed, max_time, extra, timeout):
    via = []
    for x, y in course["points"][:-1]:
        via += ["--via", f"{x:.6f}", f"{y:.6f}"]
    tx, ty = course["points"][-1]
    args = ["--gait", gait, "--target", f"{tx:.6f}", f"{ty:.6f}", *via, "--x", course["start"][0],
            "--y", course["start"][1], "--heading", course["heading"], "--max-time", max_time, "--perturb-seed", seed,
            "--perturb-heading", 3, "--perturb-delay", 0.3, "--perturb-gyro-jitter", 0.01, *extra]
    return goto_runs.walk(agent, args, server, "waypoint-course", timeout)


def table(rows, names):
    out = []
    mean = lambda v: sum(v) / len(v) if v else None
    for name in names:
        rs = [r for r in rows if r["course"] == name]
        ok = [r for r in rs if r.get("reached")]
        out.append({"course": name, "length_m": round(length(COURSES[name][1]()), 3), "walks": len(rs),
                    "completed": len(ok), "fell": sum(1 for r in rs if r.get("fell")),
                    "failed": sum(1 for r in rs if "error" in r),
                    "mean_time_s": mean([r["time"] for r in ok]), "worst_time_s": max((r["time"] for r in ok), default=None),
                    "mean_speed": mean([r["speed"] for r in ok]), "worst_speed": min((r["speed"] for r in ok), default=None),
                    "mean_path_m": mean([r["path_length"] for r in ok]),
                    "mean_deviation_m": mean([r["deviation"] for r in ok]),
                    "worst_deviation_m": max((r["deviation"] for r in ok), default=None)})
    return out


def markdown(rows, title):
    f = lambda v, d=3: "-" if v is None else f"{v:.{d}f}"
    lines = [f"### {title}", "",
             "| course | length m | completed | fell | mean time s | worst time s | mean speed m/s | worst speed m/s "
             "| mean path m | mean deviation m | worst deviation m |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['course']} | {f(r['length_m'], 2)} | {r['completed']}/{r['walks']} | {r['fell']} | "
                     f"{f(r['mean_time_s'], 2)} | {f(r['worst_time_s'], 2)} | {f(r['mean_speed'])} | "
                     f"{f(r['worst_speed'])} | {f(r['mean_path_m'], 2)} | {f(r['mean_deviation_m'], 2)} | "
                     f"{f(r['worst_deviation_m'], 2)} |")
    lines += ["", f"{sum(r['completed'] for r in rows)} of {sum(r['walks'] for r in rows)} walks completed their "
                  f"course, {sum(r['fell'] for r in rows)} fell (a fall after the last point counts in both). "
                  "Deviation: the torso's largest distance from the course's straight legs."]
    return "\n".join(lines) + "\n"


def plot(paths, names, out):
    plt = goto_runs.pyplot("waypoint-course")
    if plt is None:
        return
    fig, axes = plt.subplots(1, len(names), figsize=(5.2 * len(names), 5.0), squeeze=False)
    for ax, name in zip(axes[0], names):
        c = COURSES[name][1]()
        pts = [c["start"]] + c["points"]
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "k--", lw=1.0, label="course")
        ax.plot([p[0] for p in pts[1:-1]], [p[1] for p in pts[1:-1]], "k.", ms=4)
        ax.plot(*c["start"], "ko", ms=6)
        k = 0
        for cname, summary, path in paths:
            if cname != name or not path:
                continue
            xs, ys = [p["x"] for p in path], [p["y"] for p in path]
            ax.plot(xs, ys, lw=0.9, alpha=0.85, label=f"walk {k + 1}" + (" (fell)" if summary.get("fell") else ""))
            if summary.get("fell"):
                ax.plot(xs[-1:], ys[-1:], "rx", ms=9, mew=2)
            k += 1
        ax.set_aspect("equal")
        ax.set_xlabel("x, m")
        ax.set_ylabel("y, m")
        ax.set_title(f"{name}: torso paths (x: fell)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__.split("\n\n", 1)[1])
    ap.add_argument("--gait", default=os.path.join(ROOT, "configs", "gaits", "omni.json"))
    ap.add_argument("--courses", default="square,eight", help="comma-separated: square, eight")
    ap.add_argument("--repeats", type=int, default=5, help="walks per course")
    ap.add_argument("--max-time", type=float, default=60.0)
    goto_runs.add_arguments(ap, ROOT)
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "exp3", "course"))
    a = ap.parse_args()
    names = [x.strip() for x in a.courses.split(",") if x.strip()]
    if not names or any(n not in COURSES for n in names):
        sys.exit(f"waypoint-course: --courses '{a.courses}': each one of {', '.join(COURSES)}")
    agent, rdir, label = goto_runs.check(a, "waypoint-course")
    os.makedirs(a.out, exist_ok=True)
    extra = a.goto_args.split()
    rows, paths = [], []
    with open(os.path.join(a.out, "course.jsonl"), "w") as jsonl, goto_runs.walk_servers(a, rdir) as server_for_walk:
        for name in names:
            number, make = COURSES[name]
            course = make()
            for i in range(1, a.repeats + 1):
                seed = a.seed * 100000 + number * 1000 + i
                t0 = time.time()
                with server_for_walk() as srv:
                    path, s = walk(agent, a.gait, srv, course, seed, a.max_time, extra, timeout=60 + 6 * a.max_time)
                row = {"course": name, "seed": seed, "server": label, "wall_s": round(time.time() - t0, 1)}
                row.update({k: v for k, v in s.items() if k not in ("x_f", "summary", "via")})
                rows.append(row)
                jsonl.write(json.dumps(row) + "\n")
                jsonl.flush()
                paths.append((name, s, path))
                state = s.get("error") or ((f"{s['time']:.2f} s, {s['speed']:.3f} m/s, at most {s['deviation']:.2f} m "
                                            "off the course") if s["reached"] else "not completed") + (
                                                " FELL" if s.get("fell") else "")
                print(f"waypoint-course {label} {name} #{i} (seed {seed}): {state}", file=sys.stderr, flush=True)
    t = table(rows, names)
    with open(os.path.join(a.out, "course.json"), "w") as f:
        json.dump({"gait": os.path.relpath(a.gait, ROOT), "server": label, "repeats": a.repeats, "seed": a.seed,
                   "goto_args": a.goto_args, "rows": t}, f, indent=1)
    md = markdown(t, f"Waypoint courses: {os.path.relpath(a.gait, ROOT)} on {label}, {a.repeats} seeded walks each")
    with open(os.path.join(a.out, "course.md"), "w") as f:
        f.write(md)
    plot(paths, names, os.path.join(a.out, "course-paths.png"))
    print(md)


if __name__ == "__main__":
    main()
