#!/usr/bin/python3
"""What limits a walk: one trial's diagnostics as a table (joint tracking, motor saturation,
kinematic reach, ZMP, torso attitude, slip, flight, the plan's joint rates).

usage: scripts/analysis/walk-limits.py GAIT.json [--trials N] [--seed S] [--port P --monitor-port M]
                              [--trial-args "..."]

Needs a running gaitswarm-sim --sync --sense-mypos. Runs `gaitswarm-agent trial --json`
(N trials, perturbed with seeds S.. when S > 0) and prints, averaged over the trials:
  - per leg joint (left leg; the right one mirrors it): the tracking error (rms and largest, deg),
    the share of cycles the velocity command hit the motor's speed limit (saturated), the largest
    commanded target rate (rad/s; the motors give at most 6.14);
  - the walk: measured against planned speed, the plan's largest joint rate in units of the motor
    limit (plan_speed), whether the vertical CoM plan keeps the feet loaded (feasible), IK
    targets out of reach or out of the joint limits, ZMP error against the plan (rms, m), torso
    pitch and roll (mean, rms, largest, deg), foot slip per step (m), the share of cycles with
    neither foot on the ground (flight).
"""
import argparse
import os
import statistics as st
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'lib'))  # gs_agent, servers
from gs_agent import trial_rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("gait", help="a gait file (a best.json works) or a preset")
    ap.add_argument("--trials", type=int, default=1)
    ap.add_argument("--seed", type=int, default=0, help="perturbation seed (0: unperturbed)")
    ap.add_argument("--port", type=int, default=3100)
    ap.add_argument("--monitor-port", type=int, default=3200)
    ap.add_argument("--trial-args", default="", help="more gaitswarm-agent trial flags")
    ap.add_argument("--build", default=os.environ.get("BUILD_DIR", "build"))
    args = ap.parse_args()
    if args.trials < 1:
        sys.exit("walk-limits: --trials must be >= 1")
    rows = trial_rows(os.path.join(args.build, "agent", "gaitswarm-agent"), args.gait, args.port, args.monitor_port,
                      "walk-limits", trials=args.trials, seed=args.seed, extra=args.trial_args.split())
    d = [r["diagnostics"] for r in rows]

    def m(f):
        return st.mean(f(x) for x in d)

    print(f"{len(rows)} trial(s): speed {st.mean(r['speed'] for r in rows):.3f} m/s (planned {m(lambda x: x['speed_planned']):.3f}), "
          f"falls {sum(r['fell'] for r in rows)}/{len(rows)}, F {st.mean(r['F'] for r in rows):.2f}")
    print("joint   tracking rms/max deg   saturated   peak target rate rad/s")
    for j in ["llj1", "llj2", "llj3", "llj4", "llj5", "llj6"]:
        print(f"{j:6s}  {m(lambda x: x['joints'][j]['rms_deg']):6.2f} / {m(lambda x: x['joints'][j]['max_deg']):6.2f}      "
              f"{m(lambda x: x['joints'][j]['saturated']):5.2f}       {m(lambda x: x['joints'][j]['peak_rate']):6.2f}")
    print(f"all leg joints: tracking rms {m(lambda x: x['tracking_rms_deg']):.2f} deg")
    print(f"plan: largest joint rate {st.mean(r['plan_speed'] for r in rows):.2f} x the motor limit, "
          f"feasible {sum(bool(r['feasible']) for r in rows)}/{len(rows)}"
          + (f" ({rows[0]['infeasible_reason']})" if rows[0].get("infeasible_reason") else ""))
    print(f"IK: {m(lambda x: x['unreachable']):.0f} cycles out of reach, {m(lambda x: x['out_of_limits']):.0f} beyond a joint limit")
    print(f"ZMP error against the plan: rms x {m(lambda x: x['zmp_rms_x']):.3f} m, y {m(lambda x: x['zmp_rms_y']):.3f} m, "
          f"mean x {m(lambda x: x['zmp_mean_x']):+.3f} m")
    print(f"torso pitch: mean {m(lambda x: x['pitch_mean_deg']):+.1f} rms {m(lambda x: x['pitch_rms_deg']):.1f} "
          f"max {m(lambda x: x['pitch_max_deg']):.1f} deg; roll rms {m(lambda x: x['roll_rms_deg']):.1f} max {m(lambda x: x['roll_max_deg']):.1f} deg")
    print(f"slip {m(lambda x: x['slip_per_step']):.3f} m per step; flight (neither foot loaded) {m(lambda x: x['flight']):.2f} of the cycles")


if __name__ == "__main__":
    main()
