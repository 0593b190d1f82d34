"""Starting and stopping servers for the walk scripts: gaitswarm-sim, and a real rcssserver3d built
by ../shared/tools/build-rcssserver3d.sh (or any build with the same layout: DIR/ENV.sh,
DIR/profile-sync, DIR/profile-rt), each on free ports of 127.0.0.1, a fresh one per use.

The three settings a client meets (docs/transfer.md):
  free    sync mode, real time off: the server steps as soon as every agent sent (syn); it spins
          idle until the first agent comes, so its clock starts hundreds of seconds in
  sync-rt sync mode with real-time pacing: at most 50 cycles per wall second, and (syn) too
  rt      real-time mode: 50 cycles per wall second, the agent does not send (syn) (--async)
"""
import contextlib
import os
import shutil
import signal
import socket
import struct
import subprocess
import tempfile
import time

MODES = ("free", "sync-rt", "rt")


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def listening(port):
    """Whether something listens on TCP `port` (from /proc/net/tcp: no connection is made, which
    on an agent port would create a robot)."""
    want = f":{port:04X}"
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        try:
            with open(table) as f:
                next(f)
                for line in f:
                    fields = line.split()
                    if fields[1].endswith(want) and fields[3] == "0A":
                        return True
        except OSError:
            pass
    return False


def stop_group(proc, grace=3.0):
    """SIGINT to the process group (rcssserver3d ignores SIGTERM), then SIGKILL."""
    if proc.poll() is not None:
        return
    with contextlib.suppress(ProcessLookupError):
        os.killpg(proc.pid, signal.SIGINT)
    try:
        proc.wait(grace)
    except subprocess.TimeoutExpired:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(10)


class Server:
    """A running server: host, port (agent), mport (monitor), sync (whether agents send (syn))."""

    def __init__(self, proc, port, mport, sync, label, cleanup=None):
        self.proc, self.host, self.port, self.mport, self.sync, self.label = proc, "127.0.0.1", port, mport, sync, label
        self._cleanup = cleanup

    def agent_flags(self):
        flags = ["--host", self.host, "--port", str(self.port), "--monitor-port", str(self.mport)]
        return flags if self.sync else flags + ["--async"]

    def stop(self):
        stop_group(self.proc)
        if self._cleanup:
            self._cleanup()


def play_on(server):
    """Puts the game of `server` into PlayOn with a trainer command on its monitor port
    (length-prefixed). NOTE: before kick-off rcssserver3d moves a left-team player whose body
    reaches into the other half 2.5 m back (SoccerRuleAspect::UpdateBeforeKickOff)."""
    msg = b"(playMode PlayOn)"
    with socket.create_connection((server.host, server.mport), timeout=10) as s:
        s.sendall(struct.pack(">I", len(msg)) + msg)
        time.sleep(0.3)


def wait_listening(proc, ports, what, timeout=30.0):
    deadline = time.time() + timeout
    while time.time() < deadline:
        if proc.poll() is not None:
            raise RuntimeError(f"{what} exited with {proc.returncode} before it listened")
        if all(listening(p) for p in ports):
            return
        time.sleep(0.05)
    stop_group(proc)
    raise RuntimeError(f"{what} did not listen on {ports} within {timeout:.0f} s")


def start_sim(build, mode="free", clock="exact", clock_origin="0", seed=1, extra=()):
    """gaitswarm-sim with ground truth on, in `mode` (free and sync-rt are both --sync: it has no
    real-time pacing of sync mode; rt is --real-time), its clock as `clock`/`clock_origin`."""
    if mode not in MODES:
        raise ValueError(f"mode '{mode}' is not one of {', '.join(MODES)}")
    exe = os.path.join(build, "sim_server", "gaitswarm-sim")
    if not os.access(exe, os.X_OK):
        raise RuntimeError(f"{exe} is missing: build first (cmake --build {build})")
    port, mport = free_port(), free_port()
    cmd = [exe, "--sense-mypos", "--agent-port", str(port), "--monitor-port", str(mport), "--log-level", "warn",
           "--clock", clock, "--clock-origin", str(clock_origin), "--seed", str(seed),
           "--real-time" if mode == "rt" else "--sync", *extra]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    wait_listening(proc, (port, mport), "gaitswarm-sim")
    return Server(proc, port, mport, mode != "rt", f"gaitswarm-sim {mode} clock {clock}")


def rcss_dir(given=None):
    """The real server's build folder: `given`, else $RCSS_DIR, else ~/rcss; None when absent."""
    for d in (given, os.environ.get("RCSS_DIR"), os.path.expanduser("~/rcss")):
        if d and os.path.isfile(os.path.join(d, "ENV.sh")):
            return d
    return None


def start_rcss(rdir, mode="free", idle=0.0):
    """A fresh rcssserver3d from build-rcssserver3d.sh's folder `rdir` in `mode`. `idle`: seconds to
    wait after it listens (a free-running server's clock runs on meanwhile, as when an agent comes
    later). Its output goes to a log file in a temporary folder, removed on stop."""
    if mode not in MODES:
        raise ValueError(f"mode '{mode}' is not one of {', '.join(MODES)}")
    tmp = tempfile.mkdtemp(prefix="gs-rcss-")
    profile = os.path.join(rdir, "profile-rt" if mode == "rt" else "profile-sync")
    if mode == "sync-rt":
        # the sync profile with real time on: a copy of it whose script turns to its own folder
        prof = os.path.join(tmp, "profile-sync-rt")
        shutil.copytree(profile, prof)
        script = os.path.join(prof, "rcssserver3d.rb")
        text = open(script).read()
        if "$enableRealTimeMode = false" not in text:
            raise RuntimeError(f"{script}: no '$enableRealTimeMode = false' line to turn on")
        text = text.replace("$enableRealTimeMode = false", "$enableRealTimeMode = true")
        text = text.replace(f"Dir.chdir('{profile}')", f"Dir.chdir('{prof}')")
        open(script, "w").write(text)
        profile = prof
    port, mport = free_port(), free_port()
    log = open(os.path.join(tmp, "rcssserver3d.log"), "w")
    cmd = ["bash", "-c", f'source "{rdir}/ENV.sh" && cd "{profile}" && exec rcssserver3d --script-path rcssserver3d.rb '
           f'--agent-port {port} --server-port {mport}']
    proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    log.close()
    try:
        wait_listening(proc, (port, mport), f"rcssserver3d ({mode})", timeout=60.0)
    except RuntimeError:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    if idle > 0:
        time.sleep(idle)
    return Server(proc, port, mport, mode != "rt", f"rcssserver3d {mode}",
                  cleanup=lambda: shutil.rmtree(tmp, ignore_errors=True))
