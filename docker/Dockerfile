# One image with every gaitswarm program: gaitswarm-sim, gaitswarm-master, gaitswarm-swap and
# gaitswarm-agent. Build from the repository root:
#   docker build -f docker/Dockerfile -t gaitswarm .
FROM debian:12 AS build
WORKDIR /src
COPY scripts/setup-deps.sh scripts/setup-deps.sh
RUN scripts/setup-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN cmake -S . -B /build -DCMAKE_BUILD_TYPE=Release -DGS_BUILD_TESTS=OFF \
 && cmake --build /build -j"$(nproc)" \
 && mkdir -p /out \
 && cp /build/sim_server/gaitswarm-sim /build/sim_server/gaitswarm-sim-load /build/master/gaitswarm-master \
       /build/swap/gaitswarm-swap /build/agent/gaitswarm-agent /out/

FROM debian:12
RUN apt-get update -qq \
 && apt-get install -y -qq --no-install-recommends libode8 libboost-program-options1.74.0 libspdlog1.10 libfmt9 \
      python3 python3-matplotlib \
 && rm -rf /var/lib/apt/lists/*
COPY --from=build /out/ /usr/local/bin/
COPY configs /gaitswarm/configs
COPY scripts/plot-run.py scripts/plot-plan.py /gaitswarm/scripts/
WORKDIR /gaitswarm
# the programs bind loopback by default; the compose file tells them to listen on the container's network
CMD ["gaitswarm-sim", "--help"]
