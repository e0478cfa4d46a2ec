# Unit tests of alerts.yml: every alert fires when it should and stays quiet
# when it should not.   promtool test rules deploy/prometheus/alerts_test.yml
# Series notation: 'a+bxn' is a, a+b, ... (n+1 samples, one per interval);
# 'vxn' repeats v. Alerts with "for: D" are pending for D before they fire.
rule_files:
  - alerts.yml

evaluation_interval: 1m

tests:
  # A healthy setup: traffic with a few server errors, many client errors,
  # fast answers, models loaded, a training job that succeeded, moderate load.
  - name: healthy replicas fire nothing
    interval: 1m
    input_series:
      - series: 'up{job="motiond", instance="a:9090"}'
        values: '1x30'
      - series: 'up{job="motiond-trainer", instance="t:9090"}'
        values: '1x30'
      - series: 'grpc_server_handled_total{job="motiond", instance="a:9090", grpc_method="Classify", grpc_code="OK"}'
        values: '0+60x30'
      - series: 'grpc_server_handled_total{job="motiond", instance="a:9090", grpc_method="Classify", grpc_code="Internal"}'
        values: '0+1x30'
      - series: 'grpc_server_handled_total{job="motiond", instance="a:9090", grpc_method="Classify", grpc_code="InvalidArgument"}'
        values: '0+30x30'
      - series: 'grpc_server_handled_total{job="motiond", instance="a:9090", grpc_method="Classify", grpc_code="ResourceExhausted"}'
        values: '0x30'
      - series: 'grpc_server_handling_seconds_bucket{job="motiond", instance="a:9090", grpc_method="Classify", le="0.1"}'
        values: '0+90x30'
      - series: 'grpc_server_handling_seconds_bucket{job="motiond", instance="a:9090", grpc_method="Classify", le="0.25"}'
        values: '0+91x30'
      - series: 'grpc_server_handling_seconds_bucket{job="motiond", instance="a:9090", grpc_method="Classify", le="+Inf"}'
        values: '0+91x30'
      - series: 'motion_model_info{job="motiond", instance="a:9090", model="classifier-weight", version="1"}'
        values: '1x30'
      - series: 'motion_model_info{job="motiond-trainer", instance="t:9090", model="classifier-weight", version="2"}'
        values: '1x30'
      - series: 'motion_train_jobs_total{job="motiond-trainer", instance="t:9090", result="failed"}'
        values: '0x30'
      - series: 'motion_train_jobs_total{job="motiond-trainer", instance="t:9090", result="succeeded"}'
        values: '0x5 1x25'
      - series: 'motion_requests_in_flight{job="motiond", instance="a:9090"}'
        values: '40x30'
    alert_rule_test:
      - {eval_time: 25m, alertname: MotionTargetDown, exp_alerts: []}
      - {eval_time: 25m, alertname: MotionHighErrorRatio, exp_alerts: []}
      - {eval_time: 25m, alertname: MotionLatencyP99High, exp_alerts: []}
      - {eval_time: 25m, alertname: MotionNoModelLoaded, exp_alerts: []}
      - {eval_time: 25m, alertname: MotionTrainingFailed, exp_alerts: []}
      - {eval_time: 25m, alertname: MotionSaturated, exp_alerts: []}
      - {eval_time: 25m, alertname: MotionInFlightNearLimit, exp_alerts: []}
    promql_expr_test:
      # 1 Internal in 91 RPCs; the InvalidArgument answers are the client's fault.
      - expr: round(job:grpc_server_errors:ratio_rate5m * 1000)
        eval_time: 25m
        exp_samples:
          - labels: '{job="motiond"}'
            value: 11
      - expr: job:grpc_server_rejected:ratio_rate5m
        eval_time: 25m
        exp_samples:
          - labels: 'job:grpc_server_rejected:ratio_rate5m{job="motiond"}'
            value: 0

  - name: error ratio over 5% fires after 5 minutes
    interval: 1m
    input_series:
      - series: 'grpc_server_handled_total{job="motiond", instance="a:9090", grpc_method="Generate", grpc_code="OK"}'
        values: '0+54x30'
      - series: 'grpc_server_handled_total{job="motiond", instance="a:9090", grpc_method="Generate", grpc_code="Internal"}'
        values: '0+6x30'
    alert_rule_test:
      - {eval_time: 4m, alertname: MotionHighErrorRatio, exp_alerts: []}
      - eval_time: 10m
        alertname: MotionHighErrorRatio
        exp_alerts:
          - exp_labels: {severity: critical, job: motiond}
            exp_annotations:
              summary: "motiond: 10% of RPCs fail on the server"
              description: "More than 5% of the RPCs of motiond ended with Internal, Unknown, Unavailable, DataLoss, DeadlineExceeded or Unimplemented over 5 minutes. Look at the server log lines with status= other than OK."

  - name: error ratio of 4% does not fire
    interval: 1m
    input_series:
      - series: 'grpc_server_handled_total{job="motiond", instance="a:9090", grpc_method="Generate", grpc_code="OK"}'
        values: '0+96x30'
      - series: 'grpc_server_handled_total{job="motiond", instance="a:9090", grpc_method="Generate", grpc_code="Unavailable"}'
        values: '0+4x30'
    alert_rule_test:
      - {eval_time: 20m, alertname: MotionHighErrorRatio, exp_alerts: []}

  - name: p99 latency over 250 ms fires for Generate, not for the long Train stream
    interval: 1m
    input_series:
      # Generate: 50 of 60 calls under 100 ms, 10 between 250 and 500 ms: p99 = 485 ms.
      - series: 'grpc_server_handling_seconds_bucket{job="motiond", instance="a:9090", grpc_method="Generate", le="0.1"}'
        values: '0+50x30'
      - series: 'grpc_server_handling_seconds_bucket{job="motiond", instance="a:9090", grpc_method="Generate", le="0.25"}'
        values: '0+50x30'
      - series: 'grpc_server_handling_seconds_bucket{job="motiond", instance="a:9090", grpc_method="Generate", le="0.5"}'
        values: '0+60x30'
      - series: 'grpc_server_handling_seconds_bucket{job="motiond", instance="a:9090", grpc_method="Generate", le="+Inf"}'
        values: '0+60x30'
      # Classify: 99.5% under 100 ms: p99 under the target.
      - series: 'grpc_server_handling_seconds_bucket{job="motiond", instance="a:9090", grpc_method="Classify", le="0.1"}'
        values: '0+199x30'
      - series: 'grpc_server_handling_seconds_bucket{job="motiond", instance="a:9090", grpc_method="Classify", le="0.25"}'
        values: '0+199x30'
      - series: 'grpc_server_handling_seconds_bucket{job="motiond", instance="a:9090", grpc_method="Classify", le="+Inf"}'
        values: '0+200x30'
      # Train: every call over 10 s (a training run), not an interactive method.
      - series: 'grpc_server_handling_seconds_bucket{job="motiond", instance="a:9090", grpc_method="Train", le="10"}'
        values: '0x30'
      - series: 'grpc_server_handling_seconds_bucket{job="motiond", instance="a:9090", grpc_method="Train", le="+Inf"}'
        values: '0+1x30'
    alert_rule_test:
      - {eval_time: 8m, alertname: MotionLatencyP99High, exp_alerts: []}
      - eval_time: 15m
        alertname: MotionLatencyP99High
        exp_alerts:
          - exp_labels: {severity: warning, job: motiond, grpc_method: Generate}
            exp_annotations:
              summary: "motiond Generate p99 latency is 485ms"
              description: "The 99th percentile of Generate latency has been over the 250 ms target for 10 minutes. Check CPU throttling, --threads and whether the HPA is at its maximum."

  - name: a replica without a model fires; a replica that is down does not (MotionTargetDown does)
    interval: 1m
    input_series:
      - series: 'up{job="motiond", instance="a:9090"}'
        values: '1x30'
      - series: 'up{job="motiond", instance="b:9090"}'
        values: '1x30'
      - series: 'up{job="motiond", instance="c:9090"}'
        values: '1x3 0x27'
      - series: 'motion_model_info{job="motiond", instance="b:9090", model="classifier-balance", version="1"}'
        values: '1x30'
    alert_rule_test:
      - {eval_time: 3m, alertname: MotionNoModelLoaded, exp_alerts: []}
      - eval_time: 10m
        alertname: MotionNoModelLoaded
        exp_alerts:
          - exp_labels: {severity: critical, job: motiond, instance: "a:9090"}
            exp_annotations:
              summary: "motiond a:9090 serves no model"
              description: "motiond at a:9090 has loaded no model from its --model-root for 5 minutes. Check the model repository volume and `motionctl models`."
      - {eval_time: 4m, alertname: MotionTargetDown, exp_alerts: []}
      - eval_time: 10m
        alertname: MotionTargetDown
        exp_alerts:
          - exp_labels: {severity: critical, job: motiond, instance: "c:9090"}
            exp_annotations:
              summary: "motiond c:9090 cannot be scraped"
              description: "Prometheus has not scraped motiond at c:9090 for 2 minutes: the process is down or its metrics port is unreachable."

  - name: a failed training job fires for an hour; cancelled ones do not
    interval: 1m
    input_series:
      - series: 'motion_train_jobs_total{job="motiond-trainer", instance="t:9090", result="failed"}'
        values: '0x10 1x80'
      - series: 'motion_train_jobs_total{job="motiond-trainer", instance="t:9090", result="cancelled"}'
        values: '0x5 1x5 2x80'
      - series: 'motion_train_jobs_total{job="motiond-trainer", instance="t:9090", result="succeeded"}'
        values: '0x20 1x70'
    alert_rule_test:
      - {eval_time: 9m, alertname: MotionTrainingFailed, exp_alerts: []}
      - eval_time: 15m
        alertname: MotionTrainingFailed
        exp_alerts:
          - exp_labels: {severity: warning, job: motiond-trainer, instance: "t:9090", result: failed}
            exp_annotations:
              summary: "motiond training failed on t:9090"
              description: "At least one Train job of motiond-trainer failed in the last hour. The server log has a 'train job=... failed' line with the reason; the previous model version keeps serving."
      - {eval_time: 80m, alertname: MotionTrainingFailed, exp_alerts: []}

  - name: over 1% ResourceExhausted fires
    interval: 1m
    input_series:
      - series: 'grpc_server_handled_total{job="motiond", instance="a:9090", grpc_method="Classify", grpc_code="OK"}'
        values: '0+57x30'
      - series: 'grpc_server_handled_total{job="motiond", instance="a:9090", grpc_method="Classify", grpc_code="ResourceExhausted"}'
        values: '0+3x30'
    alert_rule_test:
      - {eval_time: 4m, alertname: MotionSaturated, exp_alerts: []}
      - eval_time: 10m
        alertname: MotionSaturated
        exp_alerts:
          - exp_labels: {severity: warning, job: motiond}
            exp_annotations:
              summary: "motiond rejects 5% of RPCs with ResourceExhausted"
              description: "More than 1% of the RPCs of motiond were refused for 5 minutes because a replica had --max-in-flight requests running. Add replicas (HPA maxReplicas) or spread the load (headless Service)."
      # ResourceExhausted is saturation, not a server error.
      - {eval_time: 10m, alertname: MotionHighErrorRatio, exp_alerts: []}

  - name: under 1% ResourceExhausted does not fire
    interval: 1m
    input_series:
      - series: 'grpc_server_handled_total{job="motiond", instance="a:9090", grpc_method="Classify", grpc_code="OK"}'
        values: '0+995x30'
      - series: 'grpc_server_handled_total{job="motiond", instance="a:9090", grpc_method="Classify", grpc_code="ResourceExhausted"}'
        values: '0+5x30'
    alert_rule_test:
      - {eval_time: 20m, alertname: MotionSaturated, exp_alerts: []}

  - name: in-flight near the limit fires when sustained, not for a spike
    interval: 1m
    input_series:
      - series: 'motion_requests_in_flight{job="motiond", instance="busy:9090"}'
        values: '60x30'
      - series: 'motion_requests_in_flight{job="motiond", instance="spiky:9090"}'
        values: '10x10 64x2 10x18'
    alert_rule_test:
      - {eval_time: 8m, alertname: MotionInFlightNearLimit, exp_alerts: []}
      - eval_time: 15m
        alertname: MotionInFlightNearLimit
        exp_alerts:
          - exp_labels: {severity: warning, job: motiond, instance: "busy:9090"}
            exp_annotations:
              summary: "motiond busy:9090 runs 60 RPCs at once"
              description: "busy:9090 has averaged more than 75% of its --max-in-flight limit for 10 minutes; beyond the limit calls get ResourceExhausted."
