# relayplan on Kubernetes: `kubectl kustomize deploy/` (render) or
# `kubectl apply -k deploy/`. Set the namespace and image here or in an overlay:
#   namespace: planning
#   images: [{name: relayplan, newName: registry.example/relayplan, newTag: "0.1.0"}]
# Checked offline by tests/deploy/check.sh (render, schema, nginx -t, affinity).
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization

labels:
  - pairs:
      app.kubernetes.io/part-of: relayplan
    includeSelectors: false

resources:
  - deployment.yaml
  - service.yaml
  - pdb.yaml
  - nginx/deployment.yaml
  - nginx/service.yaml

configMapGenerator:
  - name: relayplan-lb-nginx
    files:
      - nginx.conf=nginx/nginx.conf

images:
  - name: relayplan
    newName: localhost/relayplan
    newTag: dev
