#!/usr/bin/env python3
"""Records an agent's session with an rcssserver3d-compatible server: a proxy on an agent port and a
monitor port that forwards both ways and writes every message as one JSON line (the proxy_record v1
format of tests/data/walk_forward_rcss073.jsonl: {"cycle", "dir", "text"}, dir a2s, s2a, m2s, s2m).

  scripts/analysis/proxy-record.py --server-port 3100 --server-mport 3200 --port 3300 --mport 3400 \
      --out session.jsonl [--cycles N] [--meta '{"agent": "..."}']

`cycle` is the count of perceptions (s2a) so far; `t` (on s2a and a2s) the seconds since the proxy
started, when the message passed it (in real-time mode: when the agent answered, against the
server's 20 ms cycle). A monitor message (m2s) is held until the agent's
next message and delivered just before it, so that a replay that sends each message at its cycle
gives the server the same order (sync mode: the server waits for the agent's (syn)). s2m is counted
in the header, not written. It stops after --cycles perceptions or when either side closes.
"""
import argparse
import json
import select
import socket
import struct
import sys
import time


class Stream:
    """One framed TCP stream: 4-byte big-endian length, then the text."""

    def __init__(self, sock):
        self.sock, self.buf = sock, b""

    def read(self):
        """The messages that arrived; None when the peer closed."""
        chunk = self.sock.recv(1 << 16)
        if not chunk:
            return None
        self.buf += chunk
        out = []
        while len(self.buf) >= 4:
            (n,) = struct.unpack("!I", self.buf[:4])
            if len(self.buf) < 4 + n:
                break
            out.append(self.buf[4:4 + n])
            self.buf = self.buf[4 + n:]
        return out

    def send(self, msg):
        self.sock.sendall(struct.pack("!I", len(msg)) + msg)


def accept_one(port):
    s = socket.socket()
    s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    s.bind(("127.0.0.1", port))
    s.listen(1)
    return s


def connect(port):
    c = socket.create_connection(("127.0.0.1", port), timeout=10)
    c.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
    c.settimeout(None)
    return c


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--server-port", type=int, required=True)
    ap.add_argument("--server-mport", type=int, required=True)
    ap.add_argument("--port", type=int, required=True, help="agent port the proxy offers")
    ap.add_argument("--mport", type=int, required=True, help="monitor port the proxy offers")
    ap.add_argument("--out", required=True)
    ap.add_argument("--cycles", type=int, default=0, help="stop after this many perceptions (0: never)")
    ap.add_argument("--meta", default="{}", help="JSON object merged into the header line")
    a = ap.parse_args()

    listen_a, listen_m = accept_one(a.port), accept_one(a.mport)
    rows, meta = [], {"format": "proxy_record v1",
                      "cycle": "count of s2a messages so far (s2a line: its own index)",
                      "m2s_rule": "delivered before the agent's next a2s (held by the proxy until then)",
                      "t": "s2a and a2s: monotonic seconds since the proxy started, when the message passed it",
                      "proxy_ports": [a.port, a.mport], "server_ports": [a.server_port, a.server_mport],
                      "started": time.strftime("%Y-%m-%dT%H:%M:%S%z")}
    meta.update(json.loads(a.meta))
    streams = {}  # socket -> (Stream, its peer Stream, kind)
    cycle, held, s2m = 0, [], 0
    t0 = time.monotonic()
    listeners = [listen_a, listen_m]
    done = False
    while not done:
        ready, _, _ = select.select(listeners + list(streams), [], [], 60)
        if not ready:
            break
        for s in ready:
            if s in listeners:
                client, _ = s.accept()
                client.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
                upstream = connect(a.server_port if s is listen_a else a.server_mport)
                kind = "a" if s is listen_a else "m"
                ca, cu = Stream(client), Stream(upstream)
                streams[client] = (ca, cu, kind + "2s")
                streams[upstream] = (cu, ca, "s2" + kind)
                rows.append({"cycle": cycle, "dir": kind + "_open"})
                continue
            src, dst, d = streams[s]
            msgs = src.read()
            if msgs is None:
                print(f"proxy-record: {d[:1]}-side of {d} closed at cycle {cycle}", file=sys.stderr)
                done = True
                break
            for m in msgs:
                if d == "m2s":
                    held.append(m)
                    continue
                if d == "a2s":
                    for h in held:
                        streams_m = [v for v in streams.values() if v[2] == "m2s"]
                        streams_m[0][1].send(h)
                        rows.append({"cycle": cycle, "dir": "m2s", "text": h.decode("ascii", "replace")})
                    held = []
                if d == "s2a":
                    cycle += 1
                if d == "s2m":
                    s2m += 1
                else:
                    rows.append({"cycle": cycle, "dir": d, "t": round(time.monotonic() - t0, 6),
                                 "text": m.decode("ascii", "replace")})
                dst.send(m)
            if a.cycles and cycle >= a.cycles:
                done = True
    meta.update({"cycles": cycle, "s2m_messages": s2m})
    with open(a.out, "w") as f:
        f.write(json.dumps({"meta": meta}) + "\n")
        for r in rows:
            f.write(json.dumps(r) + "\n")
    for s in list(streams) + listeners:
        s.close()
    print(f"recorded {cycle} perceptions to {a.out}", file=sys.stderr)


if __name__ == "__main__":
    main()
