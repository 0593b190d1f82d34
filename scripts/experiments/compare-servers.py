#!/usr/bin/python3
"""Walks the same gaits on gaitswarm-sim and on a real rcssserver3d, side by side, in each server setting.

usage: scripts/experiments/compare-servers.py [--rcss DIR | --other HOST:AGENT_PORT:MONITOR_PORT]
                                  [--modes free,sync-rt,rt] [--ours exact,float32] [--start reset|move] [--gait FILE ...]
                                  [--trials N] [--duration S] [--agent EXE] [--build DIR]
                                  [--jsonl FILE] [--markdown]

For each gait (default: configs/gaits/forward_fast.json and forward_fast_robust.json) and each
mode it runs N unperturbed trials (`gaitswarm-agent trial --json`, --duration s of walking), each
on a FRESH server started for it and stopped after it:
  free     sync mode with real time off (rcssserver3d's profile-sync; gaitswarm-sim --sync)
  sync-rt  sync mode with real-time pacing (profile-sync with $enableRealTimeMode on; ours has no
           paced sync mode: --sync)
  rt       real-time mode, the agent without (syn) (profile-rt; gaitswarm-sim --real-time)
On gaitswarm-sim in free mode each clock of --ours runs: exact (the default) and float32
(rcssserver3d's float clock, `--clock float32 --clock-origin random --seed i`, docs/transfer.md).
The real server comes from --rcss DIR (build-rcssserver3d.sh's folder; default $RCSS_DIR or ~/rcss)
or, with --other, is one already running (it is not restarted; its mode is --modes' only entry).
It must send ground truth (SenseMyPos/SenseMyOrien: the built profiles do). Prints per gait, server
and mode the mean speed, its range, falls and failed trials; --jsonl keeps every trial's result.
Real-time trials need the cycles they are promised: run them on an otherwise quiet machine.
"""
import argparse
import json
import os
import statistics as st
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'lib'))  # gs_agent, servers
import servers
import gs_formats

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def one_trial(agent, gait, server, duration, timeout, extra=()):
    cmd = [agent, "trial", "--gait", gait, "--json", "--duration", str(duration), "--log-level", "warn",
           *extra, *server.agent_flags()]
    try:
        out = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, check=False)
    except subprocess.TimeoutExpired:
        return {"error": f"no result within {timeout:.0f} s"}
    rows = [gs_formats.trial(json.loads(l)) for l in out.stdout.splitlines() if l.startswith("{")]
    if not rows:
        return {"error": (out.stderr.strip().splitlines() or ["no output"])[-1][:300]}
    return rows[-1]


def idle_for(spec, i):
    """--idle: a number, or MIN-MAX drawn from a generator seeded with the trial's index."""
    import random
    try:
        if "-" in spec:
            lo, hi = (float(x) for x in spec.split("-", 1))
            return random.Random(1000 + i).uniform(lo, hi)
        return float(spec)
    except ValueError:
        sys.exit(f"compare-servers: --idle '{spec}' is neither seconds nor MIN-MAX")


def summary(rows):
    ok = [r for r in rows if "speed" in r and not r.get("error")]
    sp = [r["speed"] for r in ok]
    return {"n": len(rows), "ok": len(ok), "failed": len(rows) - len(ok),
            "speed": st.mean(sp) if sp else float("nan"), "low": min(sp) if sp else float("nan"),
            "high": max(sp) if sp else float("nan"), "sd": st.stdev(sp) if len(sp) > 1 else 0.0,
            "falls": sum(1 for r in ok if r["fell"])}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0], epilog=__doc__.split("\n", 2)[2],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rcss", help="build-rcssserver3d.sh's folder (default: $RCSS_DIR or ~/rcss)")
    ap.add_argument("--other", help="HOST:AGENT_PORT:MONITOR_PORT of a real server already running")
    ap.add_argument("--modes", default="free,sync-rt,rt", help="comma-separated: free, sync-rt, rt")
    ap.add_argument("--ours", default="exact,float32", help="gaitswarm-sim's clocks in free mode")
    ap.add_argument("--gait", action="append", help="a gait file (repeatable)")
    ap.add_argument("--trials", type=int, default=5, help="trials per gait, server and mode")
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--agent", help="the agent to run (default: BUILD/agent/gaitswarm-agent)")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--only", choices=("ours", "real"), help="run one side only")
    ap.add_argument("--idle", default="2-20",
                    help="seconds a fresh real server runs before the agent connects, or MIN-MAX drawn per trial "
                         "(seeded); a free-running one spins idle meanwhile and its float clock reaches "
                         "100-600 s per idle second here, as when a user starts the server and then the agent")
    ap.add_argument("--start", choices=("reset", "move"), default="reset",
                    help="how a trial on gaitswarm-sim puts the robot down: its trainer's reset (standing still), or "
                         "the reset and then a move while the joints still move (--move-start: the start a real "
                         "rcssserver3d gives, which has no reset; docs/transfer.md section 6)")
    ap.add_argument("--jsonl", help="append every trial's result as a JSON line to this file")
    ap.add_argument("--markdown", action="store_true")
    a = ap.parse_args()
    modes = [m for m in a.modes.split(",") if m]
    for m in modes:
        if m not in servers.MODES:
            sys.exit(f"compare-servers: mode '{m}' is not one of {', '.join(servers.MODES)}")
    clocks = [c for c in a.ours.split(",") if c]
    for c in clocks:
        if c not in ("exact", "float32"):
            sys.exit(f"compare-servers: --ours '{c}' is not one of exact, float32")
    if a.trials < 1:
        sys.exit("compare-servers: --trials must be at least 1")
    other = None
    if a.other:
        try:
            host, port, mport = a.other.rsplit(":", 2)
            other = (host, int(port), int(mport))
        except ValueError:
            sys.exit(f"compare-servers: --other '{a.other}' is not HOST:AGENT_PORT:MONITOR_PORT")
        if len(modes) != 1:
            sys.exit("compare-servers: with --other, --modes names the one mode that server runs in")
    rdir = None
    if a.only != "ours" and not other:
        rdir = servers.rcss_dir(a.rcss)
        if not rdir:
            sys.exit("compare-servers: no real server: build one with ../shared/tools/build-rcssserver3d.sh DIR ... "
                     "and pass --rcss DIR (or set RCSS_DIR), or give --other HOST:PORT:MPORT (docs/transfer.md)")
    gaits = a.gait or [os.path.join(ROOT, "configs", "gaits", g) for g in ("forward_fast.json", "forward_fast_robust.json")]
    agent = a.agent or os.path.join(a.build, "agent", "gaitswarm-agent")
    if not os.access(agent, os.X_OK):
        sys.exit(f"compare-servers: {agent} is missing: build first (cmake --build {a.build})")
    timeout = 60 + (a.duration + 10) * 3
    log = open(a.jsonl, "a") if a.jsonl else None

    # the runs: (gait, side, mode, clock) -> results
    plan = []
    for g in gaits:
        for m in modes:
            if a.only != "real":
                for c in (clocks if m == "free" else ["exact"]):
                    plan.append((g, "gaitswarm-sim", m, c))
            if a.only != "ours":
                plan.append((g, "rcssserver3d", m, "float32"))
    results = {}
    for g, side, m, c in plan:
        rows = []
        for i in range(a.trials):
            t0 = time.time()
            if side == "gaitswarm-sim":
                srv = servers.start_sim(a.build, m, clock=c, clock_origin="random" if c == "float32" else "0", seed=i + 1)
            elif other:
                srv = servers.Server(None, other[1], other[2], m != "rt", f"rcssserver3d {m} at {a.other}")
                srv.host = other[0]
            else:
                srv = servers.start_rcss(rdir, m, idle=idle_for(a.idle, i))
            try:
                extra = ["--move-start"] if side == "gaitswarm-sim" and a.start == "move" else []
                r = one_trial(agent, g, srv, a.duration, timeout, extra)
            finally:
                if srv.proc is not None:
                    srv.stop()
            r_meta = {"gait": os.path.relpath(g, ROOT), "server": side, "mode": m, "clock": c, "trial": i + 1,
                      "wall_s": round(time.time() - t0, 1)}
            if side == "gaitswarm-sim":
                r_meta["start"] = a.start
            rows.append(r)
            if log:
                keep = ("speed", "fell", "walked", "F", "error", "server_clock")
                log.write(json.dumps({**r_meta, **{k: r[k] for k in keep if k in r}}) + "\n")
                log.flush()
            state = r.get("error") or (f"{r['speed']:.3f} m/s" + (" FELL" if r["fell"] else ""))
            print(f"  {r_meta['gait']} {side} {m} {c} #{i + 1}: {state}", file=sys.stderr, flush=True)
        results[(g, side, m, c)] = summary(rows)

    cell = lambda s: (f"{s['speed']:.3f} ({s['low']:.3f}-{s['high']:.3f}), falls {s['falls']}/{s['ok']}"
                      + (f", {s['failed']} failed" if s["failed"] else ""))
    if a.markdown:
        print("| gait | server | mode | clock | m/s mean (range), falls | sd |")
        print("|---|---|---|---|---|---|")
    for (g, side, m, c), s in results.items():
        rel = os.path.relpath(g, ROOT)
        if a.markdown:
            print(f"| {rel} | {side} | {m} | {c} | {cell(s)} | {s['sd']:.3f} |")
        else:
            print(f"{rel}: {side} {m} (clock {c}): {cell(s)}, sd {s['sd']:.3f}")


if __name__ == "__main__":
    main()
