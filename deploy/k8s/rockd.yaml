# rockd replicas: a StatefulSet, so that each replica has a stable name (rockd-0.rockd, …) for
# nginx's consistent hashing, behind a headless Service. Stateless otherwise: any replica gives
# the same bytes for the same rock, and a restarted one starts with empty caches.
apiVersion: v1
kind: Service
metadata:
  name: rockd
  labels: { app: rockd }
spec:
  clusterIP: None        # headless: one DNS name per replica
  selector: { app: rockd }
  ports:
    - { name: http, port: 8080, targetPort: http }
---
apiVersion: apps/v1
kind: StatefulSet
metadata:
  name: rockd
spec:
  serviceName: rockd
  replicas: 3
  podManagementPolicy: Parallel
  selector:
    matchLabels: { app: rockd }
  template:
    metadata:
      labels: { app: rockd }
    spec:
      terminationGracePeriodSeconds: 20   # rockd drains in-flight requests on SIGTERM
      containers:
        - name: rockd
          image: rockd:latest             # docker build -f docker/Dockerfile -t rockd .
          imagePullPolicy: IfNotPresent
          ports:
            - { name: http, containerPort: 8080 }
          env:
            - { name: ROCKD_MEMORY_MB, value: "384" }
            - { name: ROCKD_LOG_FORMAT, value: json }
          resources:
            # The memory budget + 64 MiB of fixed overhead (docs/operations.md: One memory budget).
            requests: { cpu: "1", memory: 448Mi }
            limits: { memory: 448Mi }
          readinessProbe:
            httpGet: { path: /healthz, port: http }
            periodSeconds: 5
            timeoutSeconds: 2
          livenessProbe:
            httpGet: { path: /healthz, port: http }
            initialDelaySeconds: 10
            periodSeconds: 10
            timeoutSeconds: 3
            failureThreshold: 3
