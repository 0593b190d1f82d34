#!/usr/bin/python3
"""Where two proxy recordings of one agent command part (scripts/analysis/proxy-record.py's
proxy_record v1; e.g. one gait on rcssserver3d in real-time mode and in paced sync mode, or a real
server's recording and its open-loop replay on gaitswarm-sim by ../shared/tools/replay_walk.py).

usage: scripts/analysis/recording-diff.py A.jsonl[.gz] B.jsonl[.gz] [--every 10] [--upto C] [--lag-from C]

Prints, perceptions counted from 1 in each file:
  - how each agent answered: answers per perception (a real-time agent that fell behind answers a
    backlog at once), the agent's answer time after the perception (median, 99th percentile; from
    the recordings' `t`), and the step of `now` between perceptions;
  - the lag of the joints behind the commands: for lag L, the RMS over the leg joints of
    (angle change between perceptions k+L and k+L+1) - (velocity commanded after perception k) x 20 ms;
    the smallest is how many perceptions an action takes to show in the joints;
  - the first perception that differs (time fields and vision left out) and the first answer that
    differs, with the first differing fields;
  - every --every perceptions: the largest joint difference (deg), GYR and mypos of both.
"""
import argparse
import gzip
import json
import math
import re
import statistics as st

HJ = re.compile(r"\(HJ \(n (\w+)\) \(ax ([-\d.e]+|nan)\)\)")
GYR = re.compile(r"\(GYR \(n torso\) \(rt ([-\d.e]+) ([-\d.e]+) ([-\d.e]+)\)\)")
MYPOS = re.compile(r"\(mypos ([-\d.e]+) ([-\d.e]+) ([-\d.e]+)\)")
NOW = re.compile(r"\(time \(now ([-\d.e]+)\)\)")
HINGE = re.compile(r"\((\w+e\d) ([-\d.e]+)\)")
SEE = re.compile(r"\(See .*?\)\)\)(?=\(|$)")
TIMES = re.compile(r"\(time \(now [-\d.e]+\)\)|\(t [-\d.e]+\)")
FIELD = re.compile(r"\([^()]*\([^()]*\)[^()]*\)|\([^()]*\)")
# effector -> its joint's perceptor (the leg joints)
LEG = {f"{s}le{k}": f"{s}lj{k}" for s in "lr" for k in range(1, 7)}


def load(path):
    with (gzip.open(path, "rt") if path.endswith(".gz") else open(path)) as f:
        rows = [json.loads(l) for l in f if l.strip()]
    rows = [r for r in rows if "dir" in r]
    per = [r for r in rows if r["dir"] == "s2a"]
    answers = [r for r in rows if r["dir"] == "a2s"]
    return per, answers


def answer_figures(per, answers):
    by_cycle = {}
    for a in answers:
        by_cycle.setdefault(a["cycle"], []).append(a)
    counts = {}
    for c in range(1, len(per) + 1):
        n = len(by_cycle.get(c, []))
        counts[n] = counts.get(n, 0) + 1
    late = []
    for c, a in by_cycle.items():
        if 1 <= c <= len(per) and "t" in a[0] and "t" in per[c - 1]:
            late.append(a[0]["t"] - per[c - 1]["t"])
    nows = [float(m.group(1)) for m in (NOW.search(p["text"]) for p in per) if m]
    steps = {}
    for x, y in zip(nows, nows[1:]):
        s = round(y - x, 2)
        steps[s] = steps.get(s, 0) + 1
    return counts, sorted(late), steps


def lag_rms(per, answers, from_cycle):
    angles = [dict((m.group(1), float(m.group(2))) for m in HJ.finditer(p["text"])) for p in per]
    out = []
    for lag in range(4):
        err, n = 0.0, 0
        for a in answers:
            k = a["cycle"]  # the answer to perception k (1-based): angles[k - 1]
            if k < from_cycle or k + lag >= len(angles):
                continue
            before, after = angles[k - 1 + lag], angles[k + lag]
            for eff, v in HINGE.findall(a["text"]):
                j = LEG.get(eff)
                if j and j in before and j in after:
                    err += (after[j] - before[j] - math.degrees(float(v)) * 0.02) ** 2
                    n += 1
        out.append(math.sqrt(err / n) if n else float("nan"))
    return out


NEGZERO = re.compile(r"-(0\.0+)(?![0-9])")


def plain(text):
    """A perception without its time fields and vision, -0.00 read as 0.00 (the servers print the
    sign of a value rounded to zero as their arithmetic left it)."""
    return NEGZERO.sub(r"\1", TIMES.sub("", SEE.sub("", text)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0], epilog=__doc__.split("\n", 2)[2],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--every", type=int, default=10, help="print the comparison every this many perceptions")
    ap.add_argument("--upto", type=int, default=0, help="compare up to this perception (0: the shorter file's end)")
    ap.add_argument("--lag-from", type=int, default=100, help="fit the joints' lag from this perception on")
    args = ap.parse_args()
    files = [(args.a, *load(args.a)), (args.b, *load(args.b))]
    for name, per, answers in files:
        counts, late, steps = answer_figures(per, answers)
        line = f"{name}: {len(per)} perceptions, answers per perception {dict(sorted(counts.items()))}"
        if late:
            line += (f", answered {1e3 * st.median(late):.2f} ms after it (99 %: "
                     f"{1e3 * late[int(0.99 * (len(late) - 1))]:.2f} ms)")
        line += f", now steps {dict(sorted(steps.items()))}"
        print(line)
        lags = lag_rms(per, answers, args.lag_from)
        print("  joints behind the commands, RMS deg by lag: " +
              ", ".join(f"{k}: {v:.3f}" for k, v in enumerate(lags)) + f" (smallest at lag {lags.index(min(lags))})")
    (_, pa, aa), (_, pb, ab) = files
    n = min(len(pa), len(pb)) if not args.upto else min(args.upto, len(pa), len(pb))
    first = next((i for i in range(n) if plain(pa[i]["text"]) != plain(pb[i]["text"])), None)
    if first is None:
        print(f"perceptions 1..{n}: identical (time and vision left out)")
    else:
        fa, fb = FIELD.findall(plain(pa[first]["text"])), FIELD.findall(plain(pb[first]["text"]))
        print(f"first perception that differs: {first + 1}: " +
              "; ".join(f"{x} / {y}" for x, y in zip(fa, fb) if x != y)[:400])
    m = min(len(aa), len(ab))
    fa = next((i for i in range(m) if aa[i]["text"] != ab[i]["text"]), None)
    if fa is not None:
        print(f"first answer that differs: answer {fa + 1} (to perception {aa[fa]['cycle']} / {ab[fa]['cycle']})")
    print(f"{'perception':>10} {'max HJ diff':>11}  GYR a / b (deg/s)  mypos a / b")
    for i in range(0, n, args.every):
        ja = dict((k, float(v)) for k, v in HJ.findall(pa[i]["text"]))
        jb = dict((k, float(v)) for k, v in HJ.findall(pb[i]["text"]))
        dj = max((abs(ja[k] - jb[k]) for k in ja if k in jb), default=float("nan"))
        ga, gb = GYR.search(pa[i]["text"]), GYR.search(pb[i]["text"])
        ma, mb = MYPOS.search(pa[i]["text"]), MYPOS.search(pb[i]["text"])
        g = lambda x: " ".join(x.groups()) if x else "-"
        print(f"{i + 1:>10} {dj:>11.2f}  {g(ga)} / {g(gb)}  {g(ma)} / {g(mb)}")


if __name__ == "__main__":
    main()
