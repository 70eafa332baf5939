# rockd in production shape: three stateless replicas behind nginx's shared cache
# (deploy/nginx.conf.template). From the repository root:
#   docker compose -f docker/compose.yaml up --build
# then http://localhost:8080/ is the gallery and http://localhost:8080/rock?seed=42 a rock;
# X-Cache-Status says whether nginx answered from its cache.
x-rockd: &rockd
  build:
    context: ..
    dockerfile: docker/Dockerfile
  image: rockd
  environment:
    ROCKD_MEMORY_MB: "384"       # the budget: renderer, caches and work together
    ROCKD_LOG_FORMAT: json
  mem_limit: 448m                # the budget + 64 MiB (docs/operations.md: One memory budget)
  restart: unless-stopped
  healthcheck:
    test: ["CMD", "curl", "-fsS", "http://127.0.0.1:8080/healthz"]
    interval: 10s
    timeout: 3s
    start_period: 10s

services:
  rockd-1: *rockd
  rockd-2: *rockd
  rockd-3: *rockd
  nginx:
    build:
      context: ..
      dockerfile: docker/nginx.Dockerfile
    image: rockd-nginx
    environment:
      ROCKD_UPSTREAMS: "rockd-1:8080 rockd-2:8080 rockd-3:8080"
      NGINX_CACHE_MB: "2048"
    ports:
      - "8080:8080"
    depends_on:
      rockd-1: { condition: service_healthy }
      rockd-2: { condition: service_healthy }
      rockd-3: { condition: service_healthy }
    restart: unless-stopped
