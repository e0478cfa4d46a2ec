# The serving replicas: stateless, models read-only from the shared model
# repository, scaled by hpa.yaml, kept available by pdb.yaml.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: motiond
  labels:
    app.kubernetes.io/name: motiond
    app.kubernetes.io/component: server
    app.kubernetes.io/part-of: motion
spec:
  replicas: 2
  revisionHistoryLimit: 5
  selector:
    matchLabels:
      app.kubernetes.io/name: motiond
  strategy:
    type: RollingUpdate
    rollingUpdate:
      maxUnavailable: 0
      maxSurge: 1
  template:
    metadata:
      labels:
        app.kubernetes.io/name: motiond
        app.kubernetes.io/component: server
        app.kubernetes.io/part-of: motion
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "9090"
        prometheus.io/path: /metrics
    spec:
      # Longer than --grace plus the preStop pause, so draining is never cut short.
      terminationGracePeriodSeconds: 40
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      topologySpreadConstraints:
        - maxSkew: 1
          topologyKey: kubernetes.io/hostname
          whenUnsatisfiable: ScheduleAnyway
          labelSelector:
            matchLabels:
              app.kubernetes.io/name: motiond
      containers:
        - name: motiond
          image: motion/motiond:0.1.0
          imagePullPolicy: IfNotPresent
          envFrom:
            - configMapRef:
                name: motiond-config
          # Flags without a MOTIOND_* variable. --max-in-flight 64 is what the
          # alert MotionInFlightNearLimit (deploy/prometheus/alerts.yml) assumes.
          args:
            - --max-in-flight=64
            - --grace=20
            # GOAWAY after 5 minutes: clients balancing over the headless Service
            # reconnect and so reach replicas an HPA scale-up added.
            - --max-connection-age=300
            - --log-level=info
          ports:
            - name: grpc
              containerPort: 50051
              protocol: TCP
            - name: metrics
              containerPort: 9090
              protocol: TCP
          # Native gRPC probes on grpc.health.v1.Health, which motiond answers
          # SERVING once a model is loaded (for "" and "motion.v1.MotionService")
          # and NOT_SERVING while it drains on SIGTERM. The image is SERVING well
          # under a second after its start (scripts/image-check.sh), so the startup
          # probe asks every second, for up to 120 s of a slow model volume.
          startupProbe:
            grpc:
              port: 50051
            periodSeconds: 1
            failureThreshold: 120
          readinessProbe:
            grpc:
              port: 50051
              service: motion.v1.MotionService
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 2
          livenessProbe:
            grpc:
              port: 50051
            periodSeconds: 10
            timeoutSeconds: 5
            failureThreshold: 6
          lifecycle:
            # Let the endpoint controllers and client-side resolvers drop this
            # pod before motiond stops accepting calls.
            preStop:
              exec:
                command: ["sleep", "5"]
          # Memory: the image's container peaked at 57 MB after a 1024-motion
          # Generate (the largest request) and 17 MB under 200 Generate calls/s
          # (scripts/image-check.sh, replicas-check.sh; docs/operations.md); the
          # request keeps twice the peak, the limit room for both engine workers
          # running 1024-motion requests at once.
          resources:
            requests:
              cpu: "1"
              memory: 128Mi
            limits:
              cpu: "2"
              memory: 512Mi
          # scripts/image-check.sh runs the image this way (podman --read-only, uid
          # 10001, the models a read-only volume): motiond writes only under /tmp.
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: [ALL]
          volumeMounts:
            - name: models
              mountPath: /var/lib/motion/models
              readOnly: true
            - name: token
              mountPath: /etc/motion/token
              readOnly: true
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: models
          persistentVolumeClaim:
            claimName: motion-models
            readOnly: true
        # Bearer token for Train and ReloadModels:
        #   kubectl -n motion create secret generic motiond-token --from-file=token=./token
        - name: token
          secret:
            secretName: motiond-token
            defaultMode: 0440
        - name: tmp
          emptyDir:
            sizeLimit: 64Mi
