# The cache tier in front of rockd replicas: Debian's nginx with deploy/nginx.conf.template,
# rendered at start for the replicas named in ROCKD_UPSTREAMS. Build from the repository root:
#   docker build -f docker/nginx.Dockerfile -t rockd-nginx .
FROM debian:bookworm-slim
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends nginx-light curl && \
    rm -rf /var/lib/apt/lists/* && mkdir -p /var/cache/rockd-nginx && chown www-data: /var/cache/rockd-nginx
COPY deploy/nginx.conf.template deploy/render-nginx-conf /etc/rockd/
ENV ROCKD_UPSTREAMS="rockd-1:8080 rockd-2:8080 rockd-3:8080" NGINX_CACHE_MB=1024
EXPOSE 8080
HEALTHCHECK --interval=10s --timeout=2s CMD curl -fsS http://127.0.0.1:8080/nginx-healthz || exit 1
STOPSIGNAL SIGQUIT
# shellcheck disable=SC2086
CMD /etc/rockd/render-nginx-conf --prefix /var/cache/rockd-nginx --cache-mb "$NGINX_CACHE_MB" --user www-data \
      $ROCKD_UPSTREAMS > /etc/rockd/nginx.conf && \
    exec nginx -c /etc/rockd/nginx.conf -e /dev/stderr -g 'daemon off;'
