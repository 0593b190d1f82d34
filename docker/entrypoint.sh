#!/bin/bash
# The image's entrypoint: reads the run token from the file GAITSWARM_TOKEN_FILE names (a Docker
# secret, /run/secrets/...) into GAITSWARM_TOKEN when that is not set, then runs the command.
# The command `master` is the master's restartable form: it resumes the run in GS_RUN_DIR from its
# checkpoint when there is one, else starts it from GS_CONFIG; GS_MASTER_FLAGS are added to a new
# run (e.g. "--iterations 6 --migration-period 1").
set -euo pipefail
if [[ -z ${GAITSWARM_TOKEN:-} && -n ${GAITSWARM_TOKEN_FILE:-} ]]; then
  [[ -r $GAITSWARM_TOKEN_FILE ]] || { echo "gs-entrypoint: cannot read GAITSWARM_TOKEN_FILE=$GAITSWARM_TOKEN_FILE" >&2; exit 2; }
  GAITSWARM_TOKEN=$(tr -d ' \r\n' <"$GAITSWARM_TOKEN_FILE")
  export GAITSWARM_TOKEN
fi
if [[ ${1:-} == master ]]; then
  shift
  run=${GS_RUN_DIR:-/runs/walk_forward}
  listen=${GS_LISTEN:-0.0.0.0:5400}
  if [[ -f $run/checkpoint.json ]]; then
    echo "gs-entrypoint: $run/checkpoint.json found: resuming the run"
    exec gaitswarm-master --listen "$listen" --resume "$run" "$@"
  fi
  # shellcheck disable=SC2086 # GS_MASTER_FLAGS is a list of flags
  exec gaitswarm-master --listen "$listen" --config "${GS_CONFIG:-/gaitswarm/configs/walk_forward.json}" \
    --out "$run" ${GS_MASTER_FLAGS:-} "$@"
fi
exec "$@"
