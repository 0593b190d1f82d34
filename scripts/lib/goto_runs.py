"""What the walk scripts that run `gaitswarm-agent goto` many times share (turning-test.py,
waypoint-course.py): their server flags, the checks of them, one walk with its summary, and the
servers a series of walks runs on (one gaitswarm-sim for all, or a fresh free-running
rcssserver3d per walk), each put into PlayOn."""
import contextlib
import os
import sys

import gs_agent
import servers


def add_arguments(ap, root):
    """The flags every such script takes (its own add the gait, what to walk and --out)."""
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--server", choices=("ours", "rcss"), default="ours")
    ap.add_argument("--rcss", help="build-rcssserver3d.sh's folder (default $RCSS_DIR or ~/rcss)")
    ap.add_argument("--idle", type=float, default=0.0, help="seconds a fresh real server runs before the walk")
    ap.add_argument("--goto-args", default="", help="more gaitswarm-agent goto flags")
    ap.add_argument("--build", default=os.environ.get("BUILD_DIR", os.path.join(root, "build")))


def check(a, who):
    """Exits naming `who` when the gait, the agent or the real server is missing; returns
    (the agent's path, the real server's folder or None, the server's label)."""
    if a.repeats < 1:
        sys.exit(f"{who}: --repeats must be at least 1")
    if not os.path.isfile(a.gait):
        sys.exit(f"{who}: no gait file '{a.gait}'")
    agent = os.path.join(a.build, "agent", "gaitswarm-agent")
    if not os.access(agent, os.X_OK):
        sys.exit(f"{who}: {agent} is missing: build first (cmake --build {a.build})")
    rdir = None
    if a.server == "rcss":
        rdir = servers.rcss_dir(a.rcss)
        if not rdir:
            sys.exit(f"{who}: no real server: build one with ../shared/tools/build-rcssserver3d.sh DIR ... and "
                     "pass --rcss DIR (docs/transfer.md)")
    return agent, rdir, "gaitswarm-sim" if a.server == "ours" else "rcssserver3d"


@contextlib.contextmanager
def walk_servers(a, rdir):
    """Yields a function that gives the server of the next walk as a context: the one
    gaitswarm-sim of the series (goto places the robot with the trainer each time), or a fresh
    free-running rcssserver3d, stopped after the walk; each in PlayOn."""
    shared = servers.start_sim(a.build, "free") if a.server == "ours" else None
    if shared:
        servers.play_on(shared)

    @contextlib.contextmanager
    def one():
        if shared:
            yield shared
            return
        srv = servers.start_rcss(rdir, "free", idle=a.idle)
        try:
            servers.play_on(srv)
            yield srv
        finally:
            srv.stop()

    try:
        yield one
    finally:
        if shared:
            shared.stop()


def pyplot(who):
    """matplotlib.pyplot on the Agg backend, or None (said on stderr, naming `who`) without it."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print(f"{who}: no matplotlib (python3-matplotlib): no plot", file=sys.stderr)
        return None
    return plt


def walk(agent, args, server, who, timeout):
    """One `goto --json` with `args` on `server`: (its path samples, its summary); a walk that
    gave no summary (a hung server, an error) gives (None, {"error": ...}), and the series goes on."""
    try:
        lines, err = gs_agent.json_lines(agent, "goto", [*args, "--log-level", "warn", *server.agent_flags()], who,
                                         ok=None, timeout=timeout)
    except Exception as e:  # a hung server: the walk is lost, the run goes on
        return None, {"error": f"no result: {e}"}
    if not lines or not lines[-1].get("summary"):
        return None, {"error": (err.strip().splitlines() or ["no output"])[-1][:300]}
    return lines[:-1], lines[-1]
