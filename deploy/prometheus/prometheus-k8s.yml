# Prometheus on Kubernetes (deploy/k8s/): finds every motiond pod through the
# DNS records of two headless Services that publish not-ready pods too
# (a replica without a model is not ready, and that is exactly when it must
# still be scraped: alert MotionNoModelLoaded):
#   motiond-metrics.motion.svc          serving replicas, job "motiond"
#   motiond-trainer-metrics.motion.svc  the training Deployment, job "motiond-trainer"
# The pods also carry prometheus.io/scrape, /port and /path annotations for
# annotation-based discovery (kubernetes_sd_configs, which Debian's promtool
# cannot check, or a Prometheus Operator PodMonitor).
# Checked in CI: promtool check config deploy/prometheus/prometheus-k8s.yml
global:
  scrape_interval: 15s
  evaluation_interval: 15s

rule_files:
  - alerts.yml

scrape_configs:
  - job_name: motiond
    metrics_path: /metrics
    dns_sd_configs:
      - names: [motiond-metrics.motion.svc.cluster.local]
        type: A
        port: 9090
        refresh_interval: 30s

  - job_name: motiond-trainer
    metrics_path: /metrics
    dns_sd_configs:
      - names: [motiond-trainer-metrics.motion.svc.cluster.local]
        type: A
        port: 9090
        refresh_interval: 30s
