# relayplan-server container image (DESIGN.md "Service"). Two stages, both on
# Debian 12 so the runtime libraries are exactly the ones the build linked.
# Build from the repository top (the context must hold CMakeLists.txt):
#   podman build --format docker --network host -f docker/Dockerfile -t relayplan:dev .
# or docker/build-image.sh, which also handles hosts without a Docker engine.
# --format docker keeps HEALTHCHECK (the OCI format drops it).

FROM debian:bookworm-slim AS build
WORKDIR /src
# Dependencies first: this layer stays cached while only sources change.
COPY docker/install-deps.sh docker/install-deps.sh
RUN bash docker/install-deps.sh build && rm -rf /var/lib/apt/lists/*
COPY CMakeLists.txt ./
COPY cmake/ cmake/
COPY core/ core/
COPY proto/ proto/
COPY server/ server/
COPY client/ client/
# Tests and benchmarks are off, so tests/ is not needed (and not copied);
# ccache is off because the build folder does not outlive the stage.
RUN cmake -S /src -B /src/build -G Ninja -DCMAKE_BUILD_TYPE=Release \
        -DRELAYPLAN_BUILD_TESTS=OFF -DRELAYPLAN_BUILD_BENCHMARKS=OFF \
        -DCCACHE_PROGRAM=CCACHE_PROGRAM-NOTFOUND \
    && ninja -C /src/build relayplan-server relayctl \
    && mkdir -p /out \
    && cp /src/build/server/relayplan-server /src/build/client/relayctl /out/ \
    && strip --strip-unneeded /out/relayplan-server /out/relayctl

FROM debian:bookworm-slim AS runtime
COPY docker/install-deps.sh /usr/local/share/relayplan/install-deps.sh
RUN bash /usr/local/share/relayplan/install-deps.sh runtime && rm -rf /var/lib/apt/lists/* \
    && useradd --system --uid 10001 --user-group --no-create-home --home-dir /nonexistent \
        --shell /usr/sbin/nologin relayplan
COPY --from=build /out/relayplan-server /out/relayctl /usr/local/bin/
USER 10001
# 50051 gRPC (relayplan.v1, grpc.health.v1, optional reflection), 9464 Prometheus /metrics.
EXPOSE 50051 9464
# SIGTERM drains: health NOT_SERVING, --drain_delay_s, then --drain_grace_s for
# in-flight calls, exit 0. The server is PID 1 (exec form) and takes the signal itself.
STOPSIGNAL SIGTERM
HEALTHCHECK --interval=30s --timeout=5s --start-period=10s --retries=3 \
    CMD ["relayctl", "health", "--server", "127.0.0.1:50051"]
ENTRYPOINT ["relayplan-server"]
CMD ["--listen=0.0.0.0:50051", "--metrics_listen=0.0.0.0:9464", "--log_json"]
