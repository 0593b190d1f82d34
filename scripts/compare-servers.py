#!/usr/bin/python3
"""Walks the same gaits on gaitswarm-sim and on another server (a real rcssserver3d), side by side.

usage: scripts/compare-servers.py --other HOST:AGENT_PORT:MONITOR_PORT [--gait FILE ...]
                                  [--trials N] [--duration S] [--build DIR] [--markdown]

For each gait (default: configs/gaits/forward_fast.json and forward_fast_robust.json) it runs N
unperturbed trials (`gaitswarm-agent trial`, --duration s of walking) on a gaitswarm-sim --sync
--sense-mypos that it starts itself, and N on the other server, and prints per gait and server
the mean speed, its range, the falls and the ratio other / ours. The other server must send
ground truth (rcssserver3d: SenseMyPos and SenseMyOrien on in its vision perceptor, see
../shared/protocol) and accept trainer commands on its monitor port. This is the check that a
gait found on gaitswarm-sim does not rely on the simulator (issue 12): the walk must transfer.
"""
import argparse
import os
import statistics as st
import subprocess
import sys
import tempfile
import time

from gs_agent import trial_rows

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def trials(agent, gait, host, port, mport, n, duration):
    return trial_rows(agent, gait, port, mport, f"compare-servers: {host}:{port}", host=host, trials=n,
                      extra=["--duration", str(duration)], expect=n, timeout=60 + n * (duration + 10) * 5)


def summary(rs):
    sp = [r["speed"] for r in rs]
    return {"speed": st.mean(sp), "low": min(sp), "high": max(sp), "falls": sum(1 for r in rs if r["fell"]),
            "n": len(rs)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--other", required=True, help="HOST:AGENT_PORT:MONITOR_PORT of the other server")
    ap.add_argument("--gait", action="append", help="a gait file (repeatable)")
    ap.add_argument("--trials", type=int, default=5)
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--markdown", action="store_true")
    a = ap.parse_args()
    try:
        host, port, mport = a.other.rsplit(":", 2)
        port, mport = int(port), int(mport)
    except ValueError:
        sys.exit(f"compare-servers: --other '{a.other}' is not HOST:AGENT_PORT:MONITOR_PORT")
    gaits = a.gait or [os.path.join(ROOT, "configs", "gaits", g) for g in ("forward_fast.json", "forward_fast_robust.json")]
    agent = os.path.join(a.build, "agent", "gaitswarm-agent")
    sim_exe = os.path.join(a.build, "sim_server", "gaitswarm-sim")
    for exe in (agent, sim_exe):
        if not os.access(exe, os.X_OK):
            sys.exit(f"compare-servers: {exe} is missing: build first (cmake --build {a.build})")

    with tempfile.TemporaryDirectory() as tmp:
        port_file = os.path.join(tmp, "ports")
        sim = subprocess.Popen([sim_exe, "--sync", "--sense-mypos", "--agent-port", "0", "--monitor-port", "0",
                                "--port-file", port_file, "--log-level", "warn"],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            for _ in range(200):
                if os.path.exists(port_file) and os.path.getsize(port_file) > 0:
                    break
                time.sleep(0.05)
            ours_port, ours_mport = (int(x) for x in open(port_file).read().split())
            rows = []
            for g in gaits:
                ours = summary(trials(agent, g, "127.0.0.1", ours_port, ours_mport, a.trials, a.duration))
                other = summary(trials(agent, g, host, port, mport, a.trials, a.duration))
                rows.append((os.path.relpath(g, ROOT), ours, other))
        finally:
            sim.terminate()
            sim.wait(10)

    if a.markdown:
        print("| gait | gaitswarm-sim m/s (range), falls | other server m/s (range), falls | other / ours |")
        print("|---|---|---|---|")
    for g, o, x in rows:
        ratio = x["speed"] / o["speed"] if o["speed"] > 0 else float("nan")
        cell = lambda s: f"{s['speed']:.3f} ({s['low']:.3f}-{s['high']:.3f}), {s['falls']}/{s['n']}"
        if a.markdown:
            print(f"| {g} | {cell(o)} | {cell(x)} | {ratio:.3f} |")
        else:
            print(f"{g}: gaitswarm-sim {cell(o)}; {a.other} {cell(x)}; other / ours {ratio:.3f}")


if __name__ == "__main__":
    main()
