# Grafana provisioning (deploy/compose.yaml): load the dashboards of
# deploy/grafana/dashboards/, mounted at /var/lib/grafana/dashboards.
apiVersion: 1
providers:
  - name: motion
    folder: motion
    type: file
    disableDeletion: true
    allowUiUpdates: false
    options:
      path: /var/lib/grafana/dashboards
