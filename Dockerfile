# Cooperative evasion strategy service: evasion-server and the evasion CLI.
#   docker build --build-arg GIT_REVISION=$(git rev-parse --short HEAD) -t evasion .
#   docker run --rm -p 127.0.0.1:50051:50051 -p 127.0.0.1:8080:8080 evasion
# Multi-stage: a build stage with the -dev packages, a slim runtime stage with only the
# shared libraries, run as a non-root user. See docs/deploy.md (also for podman).

ARG DEBIAN_IMAGE=debian:bookworm-slim

FROM ${DEBIAN_IMAGE} AS build
ARG GIT_REVISION=unknown
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      build-essential cmake ninja-build pkg-config \
      libgrpc++-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler \
      libabsl-dev libeigen3-dev libspdlog-dev prometheus-cpp-dev \
      libcli11-dev libboost-dev libssl-dev libnanoflann-dev grpc-proto \
      golang-grpc-gateway \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
# No .git in the context (.dockerignore): CMake reads the revision from the environment.
RUN EVASION_GIT_REVISION="${GIT_REVISION}" cmake -S . -B /build -G Ninja \
      -DCMAKE_BUILD_TYPE=Release \
      -DEVASION_BUILD_TESTS=OFF -DEVASION_BUILD_BENCHMARKS=OFF \
 && cmake --build /build --target evasion-server evasion \
 && strip /build/bin/evasion-server /build/bin/evasion

FROM ${DEBIAN_IMAGE} AS runtime
ARG GIT_REVISION=unknown
LABEL org.opencontainers.image.title="evasion" \
      org.opencontainers.image.description="Cooperative evasion strategy service (gRPC + HTTP/JSON)" \
      org.opencontainers.image.revision="${GIT_REVISION}"
# Only the shared libraries the two binaries load (checked below by running them).
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libgrpc++1.51 libgrpc29 libprotobuf32 libabsl20220623 \
      libspdlog1.10 libfmt9 \
      libprometheus-cpp-core1.0 libprometheus-cpp-pull1.0 \
      libssl3 \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --uid 10001 --user-group --no-create-home --shell /usr/sbin/nologin evasion
COPY --from=build /build/bin/evasion-server /build/bin/evasion /usr/local/bin/
ENV EVASION_GIT_REVISION=${GIT_REVISION}
# Smoke test: both binaries start and find every library.
RUN evasion-server --help >/dev/null && evasion --help >/dev/null
USER evasion
EXPOSE 50051 8080 9464
HEALTHCHECK --interval=10s --timeout=3s --start-period=5s --retries=3 \
  CMD ["evasion", "health", "--server", "127.0.0.1:50051", "--timeout", "2"]
ENTRYPOINT ["evasion-server"]
CMD ["--grpc-port", "50051", "--http-port", "8080", "--metrics-port", "9464"]
