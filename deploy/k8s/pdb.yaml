# Voluntary disruptions (node drains, cluster upgrades) leave at least one
# serving replica up.
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: motiond
  labels:
    app.kubernetes.io/name: motiond
    app.kubernetes.io/part-of: motion
spec:
  minAvailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: motiond
