# Classify and Generate are CPU-bound on the engine's worker threads, so CPU
# utilisation (of the 1-CPU request) is the scaling signal.
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: motiond
  labels:
    app.kubernetes.io/name: motiond
    app.kubernetes.io/part-of: motion
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: motiond
  minReplicas: 2
  maxReplicas: 10
  metrics:
    - type: Resource
      resource:
        name: cpu
        target:
          type: Utilization
          averageUtilization: 70
  behavior:
    scaleDown:
      stabilizationWindowSeconds: 300
