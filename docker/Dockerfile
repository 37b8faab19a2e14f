# pomcpe-server in a container. Build from the repository root:
#   podman build --pull=never --format docker -f docker/Dockerfile -t pomcpe .
#   docker build -f docker/Dockerfile -t pomcpe .
# Run: podman run -d --init -p 127.0.0.1:50051:50051 -v pomcpe-state:/var/lib/pomcpe \
#        --name pomcpe pomcpe
#   (your own models: add -v "$PWD/my-models:/models:ro")
# Sessions are kept in an SQLite file in the volume at /var/lib/pomcpe, so
# they survive a restart or an upgrade of the container; for several
# replicas, give each --session_store=redis://HOST:PORT (compose.yaml's
# "scale" profile).
# The build stage uses the project's own scripts; the runtime stage holds the
# two binaries and the shared libraries they need, and runs as a non-root user.

FROM debian:12 AS build
WORKDIR /src
COPY . .
RUN scripts/setup && BUILD_DIR=/build scripts/build

FROM debian:12
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libgrpc++1.51 libgrpc29 libprotobuf32 libabsl20220623 libsqlite3-0 libhiredis0.14 \
      libprometheus-cpp-core1.0 libprometheus-cpp-pull1.0 \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --uid 10001 --no-create-home --shell /usr/sbin/nologin pomcpe \
 && install -d -o pomcpe -g pomcpe -m 0700 /var/lib/pomcpe
COPY --from=build /build/bin/pomcpe-server /build/bin/pomcpe /usr/local/bin/
# The classic .pomdp files, for sessions to name (path=tiger.95.pomdp); mount
# a volume over /models to serve your own.
COPY models/ /models/
USER pomcpe
VOLUME /var/lib/pomcpe
# gRPC, and Prometheus's /metrics.
EXPOSE 50051 9464
# Asks the gRPC health service (grpc.health.v1) on the port the server binds.
HEALTHCHECK --interval=10s --timeout=5s --start-period=5s --retries=3 \
  CMD ["pomcpe", "health", "--server=127.0.0.1:50051", "--timeout=3s"]
ENTRYPOINT ["pomcpe-server", "--address=0.0.0.0:50051", "--models_dir=/models", \
            "--state_dir=/var/lib/pomcpe", "--metrics_address=0.0.0.0:9464"]
