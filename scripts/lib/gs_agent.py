"""`gaitswarm-agent trial --json` for the walk scripts (walk-ablation, walk-limits, walk-run-replay,
walk-spread, compare-servers): one place for the command line and the reading of its JSON lines.
"""
import json
import os
import subprocess
import sys
import tempfile


def trial_rows(agent, gait, port, monitor_port, who, host=None, trials=1, seed=0, extra=(), expect=None, timeout=None):
    """Runs `trials` trials of `gait` (a file, a preset name, or a gait dict) on the server at
    host:port (trainer on monitor_port) and returns their JSON objects. `seed` (when not 0) is the
    perturbation seed, `extra` more trial flags. Exits naming `who` when the agent gave no result,
    or not `expect` of them when that is set."""
    path = None
    if isinstance(gait, dict):
        with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
            json.dump(gait, f)
            path = gait = f.name
    try:
        cmd = [agent, "trial", "--gait", gait, "--json", "--trials", str(trials), "--port", str(port),
               "--monitor-port", str(monitor_port), "--log-level", "warn"]
        if host:
            cmd += ["--host", host]
        if seed:
            cmd += ["--perturb-seed", str(seed)]
        cmd += list(extra)
        out = subprocess.run(cmd, capture_output=True, text=True, check=False, timeout=timeout)
        rows = [json.loads(l) for l in out.stdout.splitlines() if l.startswith("{")]
        if expect is not None and len(rows) != expect:
            sys.exit(f"{who}: expected {expect} results, got {len(rows)}: {out.stderr.strip()[-2000:]}")
        if not rows:
            sys.exit(f"{who}: the agent gave no result: {out.stderr.strip()[-2000:]}")
        return rows
    finally:
        if path:
            os.unlink(path)
