# The model repository <root>/<model>/<version>/model.ckpt, shared by every
# pod: the trainer writes new versions, serving replicas mount it read-only.
# Needs a ReadWriteMany storage class (NFS, CephFS, EFS, Filestore, ...); see
# docs/operations.md for clusters with ReadWriteOnce only.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: motion-models
  labels:
    app.kubernetes.io/part-of: motion
spec:
  accessModes: [ReadWriteMany]
  resources:
    requests:
      storage: 1Gi
---
# Training datasets (Train --dataset DIR is resolved under MOTIOND_DATA_ROOT).
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: motion-data
  labels:
    app.kubernetes.io/part-of: motion
spec:
  accessModes: [ReadWriteOnce]
  resources:
    requests:
      storage: 5Gi
