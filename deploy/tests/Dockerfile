# The compose integration suite's runner: the server image (its `evasion` CLI, nothing is
# compiled again) plus Debian's python3-grpcio, protoc, grpc-proto (health, reflection)
# for the Python e2e stubs (google/api and the rest are vendored in proto/third_party). The tests themselves
# are mounted from the repository (tests/compose, tests/e2e, proto).
ARG EVASION_IMAGE=localhost/evasion:latest
FROM ${EVASION_IMAGE}
USER root
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      python3 python3-grpcio python3-protobuf protobuf-compiler protobuf-compiler-grpc grpc-proto \
      libprotobuf-dev \
 && rm -rf /var/lib/apt/lists/*
USER evasion
ENTRYPOINT []
