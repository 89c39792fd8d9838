# The load balancer of deploy/compose.yaml: Debian's HAProxy on the same Debian base as the
# server image. gRPC (h2) on :50051 and HTTP/JSON on :8080, over every replica of
# EVASION_SERVER_NAME (DNS), health-checked through their /readyz (deploy/lb/haproxy.cfg),
# with the hardened front's limits (docs/security.md). The Kubernetes sidecar runs this
# image with the same file rendered for one server on the pod's loopback (a ConfigMap).
ARG DEBIAN_IMAGE=debian:bookworm-slim
FROM ${DEBIAN_IMAGE}
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends haproxy \
 && rm -rf /var/lib/apt/lists/*
COPY haproxy.cfg /etc/haproxy/haproxy.cfg
ENV EVASION_SERVER_NAME=server EVASION_LB_SLOTS=8
RUN EVASION_SERVER_NAME=localhost haproxy -c -f /etc/haproxy/haproxy.cfg
USER haproxy
EXPOSE 50051 8080
ENTRYPOINT ["haproxy", "-W", "-db", "-f", "/etc/haproxy/haproxy.cfg"]
