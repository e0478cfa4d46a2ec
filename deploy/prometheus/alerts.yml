# Recording and alert rules for motiond (metrics: server/metrics.cpp).
# The jobs are "motiond" (serving replicas) and "motiond-trainer" (the training
# Deployment); see prometheus.yml and prometheus-k8s.yml.
# Checked in CI: promtool check rules alerts.yml; promtool test rules alerts_test.yml
# (tests/deploy/promtool_check.sh, ctest DeployPromtoolRules).
groups:
  - name: motion-recording
    rules:
      # Requests per second by job, method and status code.
      - record: job_method_code:grpc_server_handled:rate5m
        expr: sum by (job, grpc_method, grpc_code) (rate(grpc_server_handled_total[5m]))

      # Share of RPCs that failed on the server's side. Client errors
      # (InvalidArgument, NotFound, FailedPrecondition, Unauthenticated,
      # PermissionDenied, Canceled, OutOfRange) and ResourceExhausted
      # (saturation, alerted separately) do not count.
      - record: job:grpc_server_errors:ratio_rate5m
        expr: |
          sum by (job) (rate(grpc_server_handled_total{grpc_code=~"Unknown|Internal|Unavailable|DataLoss|DeadlineExceeded|Unimplemented"}[5m]))
            /
          sum by (job) (rate(grpc_server_handled_total[5m]))

      # Share of RPCs refused with ResourceExhausted (over --max-in-flight, or out of memory).
      - record: job:grpc_server_rejected:ratio_rate5m
        expr: |
          sum by (job) (rate(grpc_server_handled_total{grpc_code="ResourceExhausted"}[5m]))
            /
          sum by (job) (rate(grpc_server_handled_total[5m]))

      # Latency percentiles by job and method (the histogram's buckets: 0.5 ms ... 10 s).
      - record: job_method:grpc_server_handling_seconds:p50_5m
        expr: histogram_quantile(0.50, sum by (job, grpc_method, le) (rate(grpc_server_handling_seconds_bucket[5m])))
      - record: job_method:grpc_server_handling_seconds:p90_5m
        expr: histogram_quantile(0.90, sum by (job, grpc_method, le) (rate(grpc_server_handling_seconds_bucket[5m])))
      - record: job_method:grpc_server_handling_seconds:p99_5m
        expr: histogram_quantile(0.99, sum by (job, grpc_method, le) (rate(grpc_server_handling_seconds_bucket[5m])))

  - name: motion-alerts
    rules:
      - alert: MotionTargetDown
        expr: up{job=~"motiond|motiond-trainer"} == 0
        for: 2m
        labels:
          severity: critical
        annotations:
          summary: "motiond {{ $labels.instance }} cannot be scraped"
          description: "Prometheus has not scraped {{ $labels.job }} at {{ $labels.instance }} for 2 minutes: the process is down or its metrics port is unreachable."

      - alert: MotionHighErrorRatio
        expr: job:grpc_server_errors:ratio_rate5m{job="motiond"} > 0.05
        for: 5m
        labels:
          severity: critical
        annotations:
          summary: "motiond: {{ $value | humanizePercentage }} of RPCs fail on the server"
          description: "More than 5% of the RPCs of {{ $labels.job }} ended with Internal, Unknown, Unavailable, DataLoss, DeadlineExceeded or Unimplemented over 5 minutes. Look at the server log lines with status= other than OK."

      # The latency target of the interactive methods: p99 under 250 ms. At the
      # default request sizes motiond answers far below it (docs/operations.md,
      # "Measured"); Train streams for minutes and is left out.
      - alert: MotionLatencyP99High
        expr: job_method:grpc_server_handling_seconds:p99_5m{job="motiond", grpc_method=~"Classify|Generate"} > 0.25
        for: 10m
        labels:
          severity: warning
        annotations:
          summary: "motiond {{ $labels.grpc_method }} p99 latency is {{ $value | humanizeDuration }}"
          description: "The 99th percentile of {{ $labels.grpc_method }} latency has been over the 250 ms target for 10 minutes. Check CPU throttling, --threads and whether the HPA is at its maximum."

      # A scraped motiond without any motion_model_info{...} == 1 series serves
      # no model: its gRPC health is NOT_SERVING and readiness keeps it out of the Service.
      - alert: MotionNoModelLoaded
        expr: up{job=~"motiond|motiond-trainer"} == 1 unless on (job, instance) (motion_model_info == 1)
        for: 5m
        labels:
          severity: critical
        annotations:
          summary: "motiond {{ $labels.instance }} serves no model"
          description: "{{ $labels.job }} at {{ $labels.instance }} has loaded no model from its --model-root for 5 minutes. Check the model repository volume and `motionctl models`."

      - alert: MotionTrainingFailed
        expr: increase(motion_train_jobs_total{result="failed"}[1h]) > 0
        labels:
          severity: warning
        annotations:
          summary: "motiond training failed on {{ $labels.instance }}"
          description: "At least one Train job of {{ $labels.job }} failed in the last hour. The server log has a 'train job=... failed' line with the reason; the previous model version keeps serving."

      - alert: MotionSaturated
        expr: job:grpc_server_rejected:ratio_rate5m{job="motiond"} > 0.01
        for: 5m
        labels:
          severity: warning
        annotations:
          summary: "motiond rejects {{ $value | humanizePercentage }} of RPCs with ResourceExhausted"
          description: "More than 1% of the RPCs of {{ $labels.job }} were refused for 5 minutes because a replica had --max-in-flight requests running. Add replicas (HPA maxReplicas) or spread the load (headless Service)."

      # 48 is 75% of --max-in-flight (64, the default and deploy/k8s/deployment.yaml);
      # change both together (tests/deploy/manifests_check.py checks it).
      - alert: MotionInFlightNearLimit
        expr: avg_over_time(motion_requests_in_flight{job="motiond"}[5m]) > 48
        for: 10m
        labels:
          severity: warning
        annotations:
          summary: "motiond {{ $labels.instance }} runs {{ $value | humanize }} RPCs at once"
          description: "{{ $labels.instance }} has averaged more than 75% of its --max-in-flight limit for 10 minutes; beyond the limit calls get ResourceExhausted."
