# kubectl apply -k deploy/k8s
resources:
  - rockd.yaml
  - nginx.yaml
