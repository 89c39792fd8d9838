# Prometheus for deploy/compose.yaml: scrapes every evasion-server replica. The replicas
# share the DNS name `server` (one A record each), so DNS service discovery finds all of
# them and follows them as they stop and start.
global:
  scrape_interval: 2s
  evaluation_interval: 2s
scrape_configs:
  - job_name: evasion
    dns_sd_configs:
      - names: [server]
        type: A
        port: 9464
        refresh_interval: 2s
