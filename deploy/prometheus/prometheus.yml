# Prometheus for the one-machine setup (deploy/compose.yaml): scrapes motiond
# on the compose network and evaluates the motion alert rules.
# Checked in CI: promtool check config deploy/prometheus/prometheus.yml
global:
  scrape_interval: 15s
  evaluation_interval: 15s
  external_labels:
    deployment: compose

rule_files:
  - alerts.yml

scrape_configs:
  # motiond serves its metrics on --metrics-listen (default 0.0.0.0:9090), path /metrics.
  - job_name: motiond
    metrics_path: /metrics
    static_configs:
      - targets: ["motiond:9090"]

  - job_name: prometheus
    static_configs:
      - targets: ["localhost:9090"]
