# One image with the five gaitswarm programs: gaitswarm-sim, gaitswarm-sim-load, gaitswarm-master,
# gaitswarm-swap and gaitswarm-agent. Two stages: a build stage with the compiler and the -dev
# packages, and a slim runtime with only the shared libraries the programs load. Build from the
# repository root (where no registry is reachable, scripts/cluster/docker-base.sh makes debian:bookworm):
#   docker build --network host -f docker/Dockerfile -t gaitswarm:latest .
FROM debian:bookworm AS build
# the build part of scripts/setup/setup-deps.sh (no tests, no plots)
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      build-essential cmake pkg-config libode-dev libeigen3-dev libboost-dev \
      libboost-program-options-dev nlohmann-json3-dev libspdlog-dev libpagmo-dev >/dev/null \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
# only what the build reads, so that an edit of scripts/, docker/ or tests/ keeps the compiled layer
COPY CMakeLists.txt ./
COPY cmake cmake
COPY data data
COPY common common
COPY proto proto
COPY sim_server sim_server
COPY agent agent
COPY swap swap
COPY master master
RUN cmake -S . -B /build -DCMAKE_BUILD_TYPE=Release -DGS_BUILD_TESTS=OFF >/dev/null \
 && cmake --build /build -j"$(nproc)" \
      --target gaitswarm-sim gaitswarm-sim-load gaitswarm-master gaitswarm-swap gaitswarm-agent \
 && mkdir -p /out \
 && cp /build/sim_server/gaitswarm-sim /build/sim_server/gaitswarm-sim-load /build/master/gaitswarm-master \
       /build/swap/gaitswarm-swap /build/agent/gaitswarm-agent /out/ \
 && strip /out/*

FROM debian:bookworm AS runtime
# the libraries `ldd` lists for the five programs, nothing else (bash, for the entrypoint and the
# health check, is in the base image)
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      libode8 libboost-program-options1.74.0 libspdlog1.10 libfmt9 libpagmo8 >/dev/null \
 && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin /var/cache/apt/archives/*.deb /var/log/apt /var/log/dpkg.log \
 && useradd --uid 10001 --no-create-home --home-dir /gaitswarm --shell /usr/sbin/nologin gaitswarm \
 && mkdir -p /runs && chown gaitswarm:gaitswarm /runs
COPY --from=build /out/ /usr/local/bin/
COPY docker/entrypoint.sh /usr/local/bin/gs-entrypoint
COPY docker/healthcheck.sh /usr/local/bin/gs-healthcheck
COPY configs /gaitswarm/configs
WORKDIR /gaitswarm
USER gaitswarm
# a named volume mounted at /runs starts with this folder's owner (gaitswarm)
VOLUME ["/runs"]
# sim, master and swap listen: healthy while their port ($GS_HEALTH_PORT) accepts a connection;
# a client listens on nothing and is healthy while it runs. Docker Swarm puts a task in the
# service's DNS only once it is healthy, so the interval bounds how soon a restarted master is found;
# and Swarm replaces an unhealthy task, so timeout and retries are generous (a swap that is killed
# mid-run starts its swarm again at round 0, which the master refuses).
HEALTHCHECK --interval=5s --timeout=10s --start-period=30s --retries=5 CMD ["/usr/local/bin/gs-healthcheck"]
# GAITSWARM_TOKEN_FILE (e.g. a Docker secret) becomes GAITSWARM_TOKEN
ENTRYPOINT ["/usr/local/bin/gs-entrypoint"]
CMD ["gaitswarm-sim", "--help"]
