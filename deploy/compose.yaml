# The evasion stack: three server replicas under one DNS name (`server`), HAProxy in front
# (gRPC and HTTP/JSON), Prometheus scraping every replica, and the integration suite as a
# `tests` profile. Images: the server image is built once from ../Dockerfile; the balancer,
# Prometheus and the test runner are small images on the same Debian base.
#   docker compose -f deploy/compose.yaml up --build -d
#   evasion --server 127.0.0.1:50051 health           # through the balancer
#   curl -s 127.0.0.1:8080/readyz; open http://127.0.0.1:9090/targets
#   docker compose -f deploy/compose.yaml --profile tests run --rm tests
#   docker compose -f deploy/compose.yaml down
# podman-compose 1.0.3 (no profiles): export CONTAINERS_CONF=$PWD/deploy/containers.conf,
# `podman-compose -f deploy/compose.yaml up -d server lb prometheus` and
# `podman-compose -f deploy/compose.yaml run --rm --no-deps -T tests` (docs/deploy.md).
# Inside the network, gRPC clients that balance themselves use dns:///server:50051
# (`evasion --lb round_robin`). Host ports are published on loopback only.
services:
  server:
    image: ${EVASION_IMAGE:-localhost/evasion:latest}
    build:
      context: ..
      dockerfile: Dockerfile
      args:
        GIT_REVISION: ${GIT_REVISION:-unknown}
    deploy:
      replicas: 3
    # Each replica is reached by the service name `server` (its network alias): one A
    # record per replica. List form of networks only (podman-compose 1.0.3).
    command: ["--grpc-port", "50051", "--http-port", "8080", "--metrics-port", "9464",
              "--drain-seconds", "5", "--log-format", "json"]
    stop_signal: SIGTERM
    stop_grace_period: 10s
    # One descriptor per client connection and ~64 more: the server wants
    # --http-max-connections (10,000) + 64 and raises its soft limit to the hard one
    # (docs/deploy.md, "File descriptors"). Giving ulimits replaces containers.conf's
    # defaults, so nproc is set here too.
    ulimits:
      nofile: {soft: 16384, hard: 16384}
      nproc: {soft: 4096, hard: 4096}

  lb:
    image: ${EVASION_LB_IMAGE:-localhost/evasion-lb:latest}
    build:
      context: lb
    environment:
      EVASION_SERVER_NAME: server
      EVASION_LB_SLOTS: "8"
    depends_on:
      - server
    # HAProxy needs 2 descriptors per connection: maxconn 2000 in haproxy.cfg.
    ulimits:
      nofile: {soft: 8192, hard: 8192}
      nproc: {soft: 1024, hard: 1024}
    ports:
      - "127.0.0.1:${EVASION_GRPC_PORT:-50051}:50051"
      - "127.0.0.1:${EVASION_HTTP_PORT:-8080}:8080"

  prometheus:
    image: ${EVASION_PROMETHEUS_IMAGE:-localhost/evasion-prometheus:latest}
    build:
      context: .
      dockerfile: prometheus/Dockerfile
    depends_on:
      - server
    ports:
      - "127.0.0.1:${EVASION_PROMETHEUS_PORT:-9090}:9090"

  # The integration suite (tests/compose/stack_test.py): the Python grpcio checks and the
  # CLI against the stack, through the balancer and through dns:///server:50051.
  tests:
    profiles: [tests]
    image: ${EVASION_TESTS_IMAGE:-localhost/evasion-tests:latest}
    build:
      context: tests
      args:
        EVASION_IMAGE: ${EVASION_IMAGE:-localhost/evasion:latest}
    depends_on:
      - lb
      - prometheus
    volumes:
      - ..:/src:ro
    environment:
      EVASION_PROTO_DIR: /src/proto
      PYTHONDONTWRITEBYTECODE: "1"
    restart: "no"
    command: ["python3", "/src/tests/compose/stack_test.py", "all"]
