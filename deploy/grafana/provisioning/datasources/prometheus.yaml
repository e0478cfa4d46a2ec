# Grafana provisioning (deploy/compose.yaml): the compose Prometheus as the
# default data source, uid "prometheus" (the dashboard refers to it).
apiVersion: 1
datasources:
  - name: Prometheus
    uid: prometheus
    type: prometheus
    access: proxy
    url: http://prometheus:9090
    isDefault: true
    jsonData:
      timeInterval: 15s
