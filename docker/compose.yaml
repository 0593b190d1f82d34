# A PCLPSO gait optimisation in containers: one simulator, the master, two swaps and 4 particle
# clients per swarm (the paper's Fig. 1a). Works with `docker compose` on one host and with
# `docker stack deploy` across a Docker Swarm (see docker/README.md).
#   GAITSWARM_TOKEN=$(openssl rand -hex 16) docker compose -f docker/compose.yaml up --build
# The run's logs, history.jsonl, best.json and checkpoint land in the `runs` volume.
x-common: &common
  image: gaitswarm:latest
  environment:
    GAITSWARM_TOKEN: ${GAITSWARM_TOKEN:?set GAITSWARM_TOKEN to a shared secret}
  networks: [gaitswarm]
  restart: on-failure

services:
  sim:
    <<: *common
    build: {context: .., dockerfile: docker/Dockerfile}
    command: >-
      gaitswarm-sim --sync --no-robot-collisions --sense-mypos --bind 0.0.0.0
      --agent-port 3100 --monitor-port 3200 --sync-timeout-ms 10000

  master:
    <<: *common
    # a restarted master continues from its checkpoint (the swaps reconnect to the same address)
    entrypoint: ["/bin/sh", "-c"]
    command:
      - >-
        if [ -f /runs/walk_forward/checkpoint.json ];
        then exec gaitswarm-master --listen 0.0.0.0:5400 --resume /runs/walk_forward;
        else exec gaitswarm-master --listen 0.0.0.0:5400 --config /gaitswarm/configs/walk_forward.json --out /runs/walk_forward;
        fi
    volumes: [runs:/runs]

  swap0:
    <<: *common
    command: gaitswarm-swap --master master:5400 --listen 0.0.0.0:5401 --swarm 0
    depends_on: [master]

  swap1:
    <<: *common
    command: gaitswarm-swap --master master:5400 --listen 0.0.0.0:5401 --swarm 1
    depends_on: [master]

  client0:
    <<: *common
    command: gaitswarm-agent client --swap swap0:5401 --sim sim:3100 --monitor-port 3200
    depends_on: [sim, swap0]
    deploy: {replicas: 4}

  client1:
    <<: *common
    command: gaitswarm-agent client --swap swap1:5401 --sim sim:3100 --monitor-port 3200
    depends_on: [sim, swap1]
    deploy: {replicas: 4}

networks:
  # a bridge network under `docker compose`, an overlay network under `docker stack deploy`
  gaitswarm: {}

volumes:
  runs: {}
