# motiond-trainer: one replica that takes Train calls (motionctl train
# --publish) and writes new model versions into the shared model repository.
# Serving replicas stay stateless; after a publish they pick the version up on
# ReloadModels or SIGHUP (docs/operations.md, "Upgrade models").
# Recreate, never two: two trainers would race for the next version number.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: motiond-trainer
  labels:
    app.kubernetes.io/name: motiond-trainer
    app.kubernetes.io/component: trainer
    app.kubernetes.io/part-of: motion
spec:
  replicas: 1
  strategy:
    type: Recreate
  selector:
    matchLabels:
      app.kubernetes.io/name: motiond-trainer
  template:
    metadata:
      labels:
        app.kubernetes.io/name: motiond-trainer
        app.kubernetes.io/component: trainer
        app.kubernetes.io/part-of: motion
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "9090"
        prometheus.io/path: /metrics
    spec:
      terminationGracePeriodSeconds: 40
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      initContainers:
        # An empty model repository is seeded with the models bundled in the image.
        - name: seed-models
          image: motion/motiond:0.1.0
          command:
            - sh
            - -c
            - |
              if [ -z "$(ls -A /var/lib/motion/models)" ]; then
                cp -a /opt/motion/models/. /var/lib/motion/models/ && echo "seeded the model repository"
              fi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: [ALL]
          volumeMounts:
            - name: models
              mountPath: /var/lib/motion/models
      containers:
        - name: motiond
          image: motion/motiond:0.1.0
          imagePullPolicy: IfNotPresent
          envFrom:
            - configMapRef:
                name: motiond-trainer-config
          args:
            - --max-in-flight=16
            - --grace=30
            - --log-level=info
          ports:
            - name: grpc
              containerPort: 50051
              protocol: TCP
            - name: metrics
              containerPort: 9090
              protocol: TCP
          startupProbe:
            grpc:
              port: 50051
            periodSeconds: 2
            failureThreshold: 60
          readinessProbe:
            grpc:
              port: 50051
              service: motion.v1.MotionService
            periodSeconds: 10
            timeoutSeconds: 2
          livenessProbe:
            grpc:
              port: 50051
            periodSeconds: 20
            timeoutSeconds: 5
            failureThreshold: 6
          resources:
            requests:
              cpu: "2"
              memory: 1Gi
            limits:
              cpu: "4"
              memory: 4Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: [ALL]
          volumeMounts:
            - name: models
              mountPath: /var/lib/motion/models
            - name: data
              mountPath: /var/lib/motion/data
            - name: token
              mountPath: /etc/motion/token
              readOnly: true
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: models
          persistentVolumeClaim:
            claimName: motion-models
        - name: data
          persistentVolumeClaim:
            claimName: motion-data
        - name: token
          secret:
            secretName: motiond-token
            defaultMode: 0440
        - name: tmp
          emptyDir:
            sizeLimit: 256Mi
---
apiVersion: v1
kind: Service
metadata:
  name: motiond-trainer
  labels:
    app.kubernetes.io/name: motiond-trainer
    app.kubernetes.io/part-of: motion
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: motiond-trainer
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      appProtocol: kubernetes.io/h2c
---
apiVersion: v1
kind: Service
metadata:
  name: motiond-trainer-metrics
  labels:
    app.kubernetes.io/name: motiond-trainer
    app.kubernetes.io/part-of: motion
spec:
  clusterIP: None
  publishNotReadyAddresses: true
  selector:
    app.kubernetes.io/name: motiond-trainer
  ports:
    - name: metrics
      port: 9090
      targetPort: metrics
