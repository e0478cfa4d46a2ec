# motiond: a ClusterIP Service. Fine for kubectl port-forward and for clients
# that open a new connection per call, but gRPC multiplexes every call over one
# long-lived HTTP/2 connection, and kube-proxy balances connections, not calls:
# a client behind a plain ClusterIP sticks to one pod.
apiVersion: v1
kind: Service
metadata:
  name: motiond
  labels:
    app.kubernetes.io/name: motiond
    app.kubernetes.io/part-of: motion
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: motiond
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      appProtocol: kubernetes.io/h2c
---
# motiond-headless: one DNS A record per ready pod, for client-side load
# balancing: gRPC clients dial dns:///motiond-headless.motion.svc.cluster.local:50051
# with the round_robin policy and keep a connection to every replica.
apiVersion: v1
kind: Service
metadata:
  name: motiond-headless
  labels:
    app.kubernetes.io/name: motiond
    app.kubernetes.io/part-of: motion
spec:
  clusterIP: None
  selector:
    app.kubernetes.io/name: motiond
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      appProtocol: kubernetes.io/h2c
---
# motiond-metrics: every pod, ready or not, for Prometheus's DNS discovery
# (deploy/prometheus/prometheus-k8s.yml): a replica without a model is not
# ready and must still be scraped.
apiVersion: v1
kind: Service
metadata:
  name: motiond-metrics
  labels:
    app.kubernetes.io/name: motiond
    app.kubernetes.io/part-of: motion
spec:
  clusterIP: None
  publishNotReadyAddresses: true
  selector:
    app.kubernetes.io/name: motiond
  ports:
    - name: metrics
      port: 9090
      targetPort: metrics
