# motion on one machine: motiond, Prometheus (scraping it, with the alert
# rules) and Grafana (the motion dashboard, provisioned).
#   docker compose -f deploy/compose.yaml up -d --build
#   motionctl --addr 127.0.0.1:50051 health         # or: docker compose -f deploy/compose.yaml exec motiond motionctl health
#   Prometheus http://127.0.0.1:9091   Grafana http://127.0.0.1:3000 (dashboard "motion")
# Ports are published on loopback only; change the host side to expose them.
name: motion

services:
  motiond:
    image: motion/motiond:0.1.0
    build:
      context: ..
      dockerfile: Dockerfile
    # The image sets MOTIOND_LISTEN=0.0.0.0:50051, MOTIOND_METRICS_LISTEN=0.0.0.0:9090
    # and MOTIOND_MODEL_ROOT=/opt/motion/models (the bundled models).
    environment:
      MOTIOND_LOG_JSON: "true"
    command: ["--max-in-flight=64", "--grace=20"]
    # Without a token Train and ReloadModels are refused (PERMISSION_DENIED). To allow them,
    # mount a token file and set MOTIOND_AUTH_TOKEN_FILE to it (docs/operations.md).
    # To serve (and hot-reload) a model repository from the host instead:
    # volumes:
    #   - ../models:/opt/motion/models:ro
    ports:
      - "127.0.0.1:50051:50051"
      - "127.0.0.1:9464:9090"
      - "127.0.0.1:8080:8080"
    # Longer than --grace: SIGTERM drains in-flight calls before exiting.
    stop_grace_period: 30s
    healthcheck:
      test: ["CMD", "/usr/local/bin/motionctl", "--addr", "127.0.0.1:50051", "--deadline", "3", "health"]
      interval: 15s
      timeout: 5s
      start_period: 30s
      retries: 3
    restart: unless-stopped

  prometheus:
    # The same Prometheus release as Debian 12's promtool, which checks deploy/prometheus/ in CI.
    image: prom/prometheus:v2.42.0
    command:
      - --config.file=/etc/prometheus/prometheus.yml
      - --storage.tsdb.path=/prometheus
      - --storage.tsdb.retention.time=15d
      - --web.enable-lifecycle
    volumes:
      - ./prometheus:/etc/prometheus:ro
      - prometheus-data:/prometheus
    ports:
      - "127.0.0.1:9091:9090"
    depends_on:
      - motiond
    restart: unless-stopped

  grafana:
    image: grafana/grafana:10.4.2
    environment:
      GF_AUTH_ANONYMOUS_ENABLED: "true"
      GF_AUTH_ANONYMOUS_ORG_ROLE: Viewer
      GF_DASHBOARDS_DEFAULT_HOME_DASHBOARD_PATH: /var/lib/grafana/dashboards/motion.json
    volumes:
      - ./grafana/provisioning:/etc/grafana/provisioning:ro
      - ./grafana/dashboards:/var/lib/grafana/dashboards:ro
      - grafana-data:/var/lib/grafana
    ports:
      - "127.0.0.1:3000:3000"
    depends_on:
      - prometheus
    restart: unless-stopped

volumes:
  prometheus-data:
  grafana-data:
