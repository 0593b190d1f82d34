# A PCLPSO walk optimisation in containers: one simulator, the master, two swaps and 4 particle
# clients per swarm (the paper's Fig. 1a). The same file runs under `docker compose up` (Compose
# v2), `docker-compose up` (1.29) and `docker stack deploy` (Docker Swarm; see docker/README.md).
#
#   GAITSWARM_TOKEN=$(openssl rand -hex 16) docker-compose -f docker/compose.yaml up --build
#
# The run token comes from the environment (GAITSWARM_TOKEN) or from a secret: a file named by
# GAITSWARM_TOKEN_SECRET, readable by uid 10001 under compose (it is bind-mounted), which every
# process reads at /run/secrets/gaitswarm_token when GAITSWARM_TOKEN is empty.
# The master's run folder (history.jsonl, best.json, checkpoint.json) is the `runs` volume; a
# master that restarts resumes from its checkpoint there (docker/entrypoint.sh).
# Settings from the environment: GS_CONFIG (the run config in the image, default
# /gaitswarm/configs/walk_forward.json), GS_MASTER_FLAGS (flags for a new run, e.g.
# "--iterations 6 --migration-period 1"), GS_CLIENTS (clients per swarm, default 4; the run
# config's "particles" is the number of pBests each swap waits for).
x-common: &common
  image: gaitswarm:latest
  networks: [gaitswarm]
  secrets: [gaitswarm_token]
  restart: on-failure
  deploy: &deploy
    # names resolve to the task's own address: no IPVS virtual IP (which needs the kernel's ip_vs)
    endpoint_mode: dnsrr
    restart_policy: {condition: on-failure}

x-token: &token
  GAITSWARM_TOKEN: ${GAITSWARM_TOKEN:-}
  GAITSWARM_TOKEN_FILE: /run/secrets/gaitswarm_token

services:
  sim:
    <<: *common
    build: {context: .., dockerfile: docker/Dockerfile, network: host}
    environment: {<<: *token, GS_HEALTH_PORT: "3200"}
    command: >-
      gaitswarm-sim --sync --no-robot-collisions --sense-mypos --bind 0.0.0.0
      --agent-port 3100 --monitor-port 3200 --sync-timeout-ms 10000 --log-level warn

  master:
    <<: *common
    environment:
      <<: *token
      GS_HEALTH_PORT: "5400"
      GS_RUN_DIR: /runs/walk_forward
      GS_CONFIG: ${GS_CONFIG:-/gaitswarm/configs/walk_forward.json}
      GS_MASTER_FLAGS: ${GS_MASTER_FLAGS:-}
    command: ["master"]
    volumes: [runs:/runs]

  swap0:
    <<: *common
    environment: {<<: *token, GS_HEALTH_PORT: "5401"}
    command: gaitswarm-swap --master master:5400 --listen 0.0.0.0:5401 --swarm 0
    depends_on: [master]

  swap1:
    <<: *common
    environment: {<<: *token, GS_HEALTH_PORT: "5401"}
    command: gaitswarm-swap --master master:5400 --listen 0.0.0.0:5401 --swarm 1
    depends_on: [master]

  client0:
    <<: *common
    environment: *token
    command: gaitswarm-agent client --swap swap0:5401 --sim sim:3100 --monitor-port 3200
    depends_on: [sim, swap0]
    deploy:
      <<: *deploy
      replicas: ${GS_CLIENTS:-4}

  client1:
    <<: *common
    environment: *token
    command: gaitswarm-agent client --swap swap1:5401 --sim sim:3100 --monitor-port 3200
    depends_on: [sim, swap1]
    deploy:
      <<: *deploy
      replicas: ${GS_CLIENTS:-4}

networks:
  # a bridge network under compose, an overlay network under `docker stack deploy`
  gaitswarm: {}

volumes:
  runs: {}

secrets:
  gaitswarm_token:
    # /dev/null: no secret (the token then must come from GAITSWARM_TOKEN)
    file: ${GAITSWARM_TOKEN_SECRET:-/dev/null}
