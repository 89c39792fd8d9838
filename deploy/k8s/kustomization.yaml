# The evasion service on Kubernetes (docs/deploy.md). Render: kubectl kustomize deploy/k8s
# The experiment Job (experiment-job.yaml) is not part of the service: apply it on its own.
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
labels:
  - pairs:
      app.kubernetes.io/part-of: evasion
resources:
  - configmap.yaml
  - front-configmap.yaml
  - deployment.yaml
  - service.yaml
  - service-headless.yaml
  - hpa.yaml
  - pdb.yaml
  - networkpolicy.yaml
images:
  - name: evasion
    newName: localhost/evasion
    newTag: latest
  - name: evasion-lb
    newName: localhost/evasion-lb
    newTag: latest
