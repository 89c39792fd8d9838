# The strategy server plus a one-shot client that queries it by service name.
#   docker compose -f deploy/compose.yaml up --build -d server
#   docker compose -f deploy/compose.yaml run --rm client
#   docker compose -f deploy/compose.yaml down
# With podman: export CONTAINERS_CONF=$PWD/deploy/containers.conf and use podman-compose
# (docs/deploy.md). Host ports are published on loopback only.
services:
  server:
    image: ${EVASION_IMAGE:-localhost/evasion:latest}
    build:
      context: ..
      dockerfile: Dockerfile
      args:
        GIT_REVISION: ${GIT_REVISION:-unknown}
    command: ["--grpc-port", "50051", "--http-port", "8080", "--metrics-port", "9464"]
    ports:
      - "127.0.0.1:${EVASION_GRPC_PORT:-50051}:50051"
      - "127.0.0.1:${EVASION_HTTP_PORT:-8080}:8080"
      - "127.0.0.1:${EVASION_METRICS_PORT:-9464}:9464"
    stop_signal: SIGTERM
    stop_grace_period: 15s

  client:
    image: ${EVASION_IMAGE:-localhost/evasion:latest}
    depends_on:
      - server
    restart: "no"
    entrypoint: ["/bin/sh", "-c"]
    # Waits (bounded: 30 tries) for the server's health service, then asks for a strategy.
    command:
      - >-
        i=0; until evasion health --server server:50051 >/dev/null 2>&1; do
        i=$$((i+1)); if [ $$i -ge 30 ]; then echo "server not healthy" >&2; exit 1; fi;
        sleep 1; done;
        evasion generate --n 8 --seed 1 |
        evasion strategy --server server:50051 --input - --format table
