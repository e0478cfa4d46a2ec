# motiond's settings as environment variables: every key is a MOTIOND_* variable
# that `motiond --help` lists as (Env:...). Flags without a variable
# (--max-in-flight, --grace, --log-level, ...) are in the Deployments' args.
# tests/deploy/manifests_check.py checks both against `motiond --help`.
apiVersion: v1
kind: ConfigMap
metadata:
  name: motiond-config
  labels:
    app.kubernetes.io/name: motiond
    app.kubernetes.io/part-of: motion
data:
  MOTIOND_LISTEN: "0.0.0.0:50051"
  MOTIOND_METRICS_LISTEN: "0.0.0.0:9090"
  MOTIOND_MODEL_ROOT: /var/lib/motion/models
  # Engine worker threads per replica: match the CPU limit of deployment.yaml.
  MOTIOND_THREADS: "2"
  MOTIOND_MAX_MESSAGE_BYTES: "16777216"
  MOTIOND_AUTH_TOKEN_FILE: /etc/motion/token/token
  MOTIOND_LOG_JSON: "true"
---
apiVersion: v1
kind: ConfigMap
metadata:
  name: motiond-trainer-config
  labels:
    app.kubernetes.io/name: motiond-trainer
    app.kubernetes.io/part-of: motion
data:
  MOTIOND_LISTEN: "0.0.0.0:50051"
  MOTIOND_METRICS_LISTEN: "0.0.0.0:9090"
  MOTIOND_MODEL_ROOT: /var/lib/motion/models
  MOTIOND_DATA_ROOT: /var/lib/motion/data
  MOTIOND_THREADS: "4"
  MOTIOND_AUTH_TOKEN_FILE: /etc/motion/token/token
  MOTIOND_LOG_JSON: "true"
