"""`gaitswarm-agent SUBCOMMAND --json` for the scripts (walk-ablation, walk-limits, walk-run-replay,
walk-spread, compare-servers, the experiments): one place for the command line and the reading of
its JSON lines.
"""
import json
import os
import subprocess
import sys
import tempfile

import gs_formats


def json_lines(agent, subcommand, args, who, ok=None, timeout=None):
    """Runs `agent subcommand args... --json` and returns (its JSON lines as objects, its stderr).
    Exits naming `who` and the command when its exit status is not in `ok` (None: any status)."""
    cmd = [agent, subcommand] + [str(a) for a in args] + ["--json"]
    out = subprocess.run(cmd, capture_output=True, text=True, check=False, timeout=timeout)
    if ok is not None and out.returncode not in ok:
        sys.exit(f"{who}: {' '.join(cmd)} failed ({out.returncode}): {out.stderr.strip()[-400:]}")
    return [json.loads(l) for l in out.stdout.splitlines() if l.startswith("{")], out.stderr


def trial_rows(agent, gait, port, monitor_port, who, host=None, trials=1, seed=0, extra=(), expect=None, timeout=None):
    """Runs `trials` trials of `gait` (a file, a preset name, or a gait dict) on the server at
    host:port (trainer on monitor_port) and returns their JSON objects (in today's trial format, gs_formats). `seed` (when not 0) is the
    perturbation seed, `extra` more trial flags. Exits naming `who` when the agent gave no result,
    or not `expect` of them when that is set."""
    path = None
    if isinstance(gait, dict):
        with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
            json.dump(gait, f)
            path = gait = f.name
    try:
        args = ["--gait", gait, "--trials", trials, "--port", port, "--monitor-port", monitor_port, "--log-level", "warn"]
        if host:
            args += ["--host", host]
        if seed:
            args += ["--perturb-seed", seed]
        args += list(extra)
        rows, err = json_lines(agent, "trial", args, who, timeout=timeout)
        if expect is not None and len(rows) != expect:
            sys.exit(f"{who}: expected {expect} results, got {len(rows)}: {err.strip()[-2000:]}")
        if not rows:
            sys.exit(f"{who}: the agent gave no result: {err.strip()[-2000:]}")
        try:
            return [gs_formats.trial(r) for r in rows]
        except gs_formats.FormatError as e:
            sys.exit(f"{who}: {e}")
    finally:
        if path:
            os.unlink(path)
