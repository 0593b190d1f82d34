#!/usr/bin/env bash
# The paper's three experiments, with fixed seeds and budgets that fit a 2-core machine:
#
#   scripts/experiments/experiment.sh 1|1b|2|3 [--quick] [--out DIR]
#
#   1  single-swarm PSO (1 x 8 particles) against multi-swarm PCLPSO (2 x 4) on the fast forward
#      walk with constant CoM height, equal budgets, seeds 1 2 3: convergence with its spread
#      (Fig. 4), x_f over a walk (Fig. 5), swing foot (Figs. 6-7), best speeds (paper 0.56 vs 0.65).
#   1b experiment 1's search with other optimizers at the same budget (issue 24): PCLPSO 2 x 4,
#      CLPSO 1 x 8, pagmo2's CMA-ES (population 8, one swarm and two), xNES and SaDE (population
#      8), seeds 1 2 3: gBest F, replayed speed on gaitswarm-sim and on a fresh real rcssserver3d
#      (one trial per run, when ~/rcss or $RCSS_DIR holds a build), a convergence figure over
#      evaluations with bands over seeds, evaluations to 0.74 m/s.
#   2  constant against variable CoM height and ZMP ramp (Eq. 1 a1-a4, Eq. 2), PCLPSO 2 x 4, from
#      experiment 1's best gait: Figs. 8-9, speeds (paper 0.74 m/s), Table 2 beside the paper's.
#   3  layered learning of the omnidirectional walk from configs/gaits/omni.json: three layers of
#      seeded walks to target points with goto's controller (start-up turned away at the test's
#      angles, curved paths through via points, stopping on a point), then Table 3's turning test
#      with 5 seeded walks per angle (turning-test.py): a target 15 m away, 30 45 60 90 deg, beside
#      the paper's.
#
#   Every evaluation of experiments 1-2 is the fast walk's (configs/transfer/walk_fast_issue12.json, issue 12): the mean F of 3 seeded
#   perturbed 10 s trials, a fall ending a trial; about 0.5 s of wall time per position with 8
#   robots on one gaitswarm-sim on this 2-core machine.
#   --quick     small budgets; each experiment takes a few minutes
#               exp1: 3 seeds x 2 arms x 5 iterations x 8 particles (48 positions a run), ~3 min
#               exp2: 3 seeds x 2 arms x 4 iterations x 8 (40 positions a run), ~3 min
#               exp3: 3 layers x 3 iterations x 8 (32 positions a layer) + 4 goto walks, ~4 min
#               exp1b: 3 seeds x 6 arms x 48 positions; seed 1 alone (6 runs): 9 min measured
#   (full)      exp1: 3 seeds x 2 arms x 60 iterations x 8 (488 positions a run): 28 min measured
#               exp2: 3 seeds x 2 arms x 60 iterations x 8: 21 min measured
#               exp3: 3 layers x 100 iterations x 8 (808 a layer) + 20 goto walks: 34 min measured
#               (2026-12-25, a quiet machine; each evaluation 4 walks of 6-8 m)
#               exp1b: 3 seeds x 6 arms x 488 positions: 9-14 min a run measured (2026-12-20,
#               two runs at a time on a machine shared with builds): about 1.8 h for all 18
#               with two invocations at once (--seeds, --arms), longer one after another
#               (measured here on 2026-12-16, the machine partly shared with builds)
#   --out DIR   output folder (default results/expN)
#   --results D where earlier experiments' results are read from (default results/)
#   --seeds LIST, --iterations N   override the seeds (e.g. "1,2") and iterations of the mode
#               (the e2e test runs 1 --quick --seeds 1 --iterations 2: about 85 s)
#   --arms LIST (1b) run only these arms of the config (e.g. "pclpso,cmaes")
#   --no-run    (1b) start no run: replay and table the finished runs of the seeds and arms
#               (several invocations, e.g. one per seed at the same time, then one --no-run)
#
# Budgets, seeds, arms and the walk (the base run config, configs/transfer/walk_fast_issue12.json) are in
# configs/exp/expN.json. Output: runs/<arm>-s<seed>/ (history.jsonl, best.json, run_config.json,
# master.log.gz), table-*.json/.csv/.md, fig*.png, meta.json. A run folder whose config is
# unchanged and finished is kept (delete it to run again). Ctrl-C stops every process started.
set -euo pipefail
cd "$(dirname "$0")/../.."
usage() { awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; }

[[ $# -ge 1 ]] || { usage; exit 2; }
case "$1" in
  -h|--help) usage; exit 0 ;;
  1|1b|2|3) ;;
  *) echo "experiment.sh: the first argument is the experiment, 1, 1b, 2 or 3 (see --help)" >&2; exit 2 ;;
esac
n=$1; shift
args=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --quick) args+=(--quick); shift ;;
    --out) args+=(--out "$2"); shift 2 ;;
    --results) args+=(--results "$2"); shift 2 ;;
    --seeds) args+=(--seeds "$2"); shift 2 ;;
    --iterations) args+=(--iterations "$2"); shift 2 ;;
    --arms) args+=(--arms "$2"); shift 2 ;;
    --no-run) args+=(--no-run); shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "experiment.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done

# packages (matplotlib among them) and the programs the replays use; run.sh builds the rest
scripts/setup/setup-deps.sh
build=${BUILD_DIR:-build}
echo "experiment.sh: building gaitswarm-sim and gaitswarm-agent in $build/ (output in $build/experiment-build.log)"
mkdir -p "$build"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >"$build/experiment-build.log" 2>&1
if ! cmake --build "$build" -j "$(nproc)" --target gaitswarm-sim gaitswarm-agent gaitswarm-master gaitswarm-swap \
    >>"$build/experiment-build.log" 2>&1; then
  echo "experiment.sh: the build failed; the end of $build/experiment-build.log:" >&2
  tail -n 30 "$build/experiment-build.log" >&2
  exit 1
fi
exec /usr/bin/python3 scripts/experiments/experiment.py "$n" "${args[@]}" --build "$build"
