apiVersion: v1
kind: Namespace
metadata:
  name: motion
  labels:
    app.kubernetes.io/part-of: motion
