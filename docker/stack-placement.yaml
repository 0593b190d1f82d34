# Where the processes of the gaitswarm stack run on a Docker Swarm of several hosts. Laid over
# docker/compose.yaml (a later -c file overrides an earlier one, key by key):
#
#   docker stack deploy -c docker/compose.yaml -c docker/stack-placement.yaml gaitswarm
#
# Label the nodes first, on a manager (one node may carry several labels):
#   docker node update --label-add gaitswarm.master=true NODE   # one node: the runs volume is there
#   docker node update --label-add gaitswarm.sim0=true NODE     # the hosts with the most cores:
#   docker node update --label-add gaitswarm.sim1=true NODE     #   a simulator steps every robot
#   docker node update --label-add gaitswarm.swarm0=true NODE   # where swarm 0's swap and clients run
#   docker node update --label-add gaitswarm.swarm1=true NODE   # where swarm 1's swap and clients run
#
# Swarm i's clients share simulator i (sim0, sim1): a client's agent link and its trainer link
# must reach the same simulator, so each simulator is its own service with one replica (a service
# with several replicas would spread the two connections over them). Giving gaitswarm.sim0 and
# gaitswarm.swarm0 to the same node keeps a swarm's walk trials on one host (the paper's
# Fig. 1a); giving them to different nodes spreads them (Fig. 1b). More swarms: copy swapN,
# clientN and simN with N's labels, and raise "swarms" in the run config.
services:
  sim:
    deploy:
      placement: {constraints: [node.labels.gaitswarm.sim0 == true]}

  sim1:
    image: gaitswarm:latest
    networks: [gaitswarm]
    secrets: [gaitswarm_token]
    environment: {GAITSWARM_TOKEN: "${GAITSWARM_TOKEN:-}", GAITSWARM_TOKEN_FILE: /run/secrets/gaitswarm_token,
                  GS_HEALTH_PORT: "3200"}
    command: >-
      gaitswarm-sim --sync --no-robot-collisions --sense-mypos --bind 0.0.0.0
      --agent-port 3100 --monitor-port 3200 --sync-timeout-ms 10000 --log-level warn
    deploy:
      endpoint_mode: dnsrr
      restart_policy: {condition: on-failure}
      placement: {constraints: [node.labels.gaitswarm.sim1 == true]}

  master:
    deploy:
      placement: {constraints: [node.labels.gaitswarm.master == true]}

  swap0:
    deploy:
      placement: {constraints: [node.labels.gaitswarm.swarm0 == true]}

  swap1:
    deploy:
      placement: {constraints: [node.labels.gaitswarm.swarm1 == true]}

  client0:
    deploy:
      placement: {constraints: [node.labels.gaitswarm.swarm0 == true]}

  client1:
    command: gaitswarm-agent client --swap swap1:5401 --sim sim1:3100 --monitor-port 3200
    deploy:
      placement: {constraints: [node.labels.gaitswarm.swarm1 == true]}
