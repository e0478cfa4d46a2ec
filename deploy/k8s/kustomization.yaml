# motion on Kubernetes:   kubectl apply -k deploy/k8s
# (docs/operations.md: create the token Secret first; the image is built from
# the top-level Dockerfile and pushed to your registry, see `images:` below.)
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
namespace: motion
resources:
  - namespace.yaml
  - configmap.yaml
  - pvc.yaml
  - deployment.yaml
  - service.yaml
  - hpa.yaml
  - pdb.yaml
  - trainer.yaml
# Point at your registry without editing the manifests, e.g.
#   kustomize edit set image motion/motiond=registry.example.com/motion/motiond:0.1.0
images:
  - name: motion/motiond
    newTag: 0.1.0
