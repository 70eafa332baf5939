# The cache tier: nginx with deploy/nginx.conf.template (image: docker/nginx.Dockerfile) in front
# of the rockd StatefulSet. Its cache lives on an emptyDir; losing it costs regenerations only.
# nginx resolves the replicas' names when it starts: after a replica is rescheduled to a new
# address, `kubectl rollout restart deployment/rockd-edge` (until then its keys go to the others).
apiVersion: v1
kind: Service
metadata:
  name: rockd-edge
spec:
  selector: { app: rockd-edge }
  ports:
    - { name: http, port: 80, targetPort: http }
---
apiVersion: apps/v1
kind: Deployment
metadata:
  name: rockd-edge
spec:
  replicas: 1
  selector:
    matchLabels: { app: rockd-edge }
  template:
    metadata:
      labels: { app: rockd-edge }
    spec:
      containers:
        - name: nginx
          image: rockd-nginx:latest       # docker build -f docker/nginx.Dockerfile -t rockd-nginx .
          imagePullPolicy: IfNotPresent
          ports:
            - { name: http, containerPort: 8080 }
          env:
            - name: ROCKD_UPSTREAMS
              value: "rockd-0.rockd:8080 rockd-1.rockd:8080 rockd-2.rockd:8080"
            - { name: NGINX_CACHE_MB, value: "2048" }
          resources:
            requests: { cpu: 500m, memory: 128Mi }
            limits: { memory: 256Mi }
          readinessProbe:
            httpGet: { path: /nginx-healthz, port: http }
            periodSeconds: 5
          livenessProbe:
            httpGet: { path: /nginx-healthz, port: http }
            periodSeconds: 10
          volumeMounts:
            - { name: cache, mountPath: /var/cache/rockd-nginx }
      volumes:
        - name: cache
          emptyDir: { sizeLimit: 3Gi }
