# rockd in a container: a Debian bookworm build stage running the project's own scripts, and a
# slim runtime stage with only the shared libraries rockd links (and Mesa, whose llvmpipe renders
# the previews where the container has no GPU). Build from the repository root:
#   docker build -f docker/Dockerfile -t rockd .
#   docker run --rm -p 8080:8080 rockd
FROM debian:bookworm AS build
WORKDIR /src
COPY . .
# The image needs no tests, benchmarks or npm test tools: bootstrap installs only what the build needs.
RUN ROCK_BOOTSTRAP_BUILD_ONLY=1 scripts/bootstrap && \
    scripts/build -DROCK_BUILD_TESTS=OFF -DROCK_BUILD_BENCH=OFF && strip build/bin/rockd build/bin/rockgen
# three.js for the gallery's 3D view, at the version tools/package-lock.json pins (npm only here:
# the runtime stage gets the module files, not npm).
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends nodejs npm >/dev/null && \
    (cd tools && npm ci --no-audit --no-fund --loglevel=error >/dev/null) && \
    mkdir -p /three/examples && cp -r tools/node_modules/three/build tools/node_modules/three/package.json \
      tools/node_modules/three/LICENSE /three/ && cp -r tools/node_modules/three/examples/jsm /three/examples/

FROM debian:bookworm-slim
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends \
      libcpp-httplib0.11 libspdlog1.10 libfmt9 libxxhash0 libmeshoptimizer2d libqhull-r8.0 zlib1g libssl3 libbrotli1 curl \
      libegl1 libopengl0 libspng0 libegl-mesa0 libgl1-mesa-dri && \
    rm -rf /var/lib/apt/lists/* && \
    useradd --system --no-create-home --shell /usr/sbin/nologin rockd
COPY --from=build /src/build/bin/rockd /src/build/bin/rockgen /usr/local/bin/
# rockd looks for three.js beside itself: /usr/local/bin/../share/rockd/three.
COPY --from=build /three /usr/local/share/rockd/three
USER rockd
ENV ROCKD_HOST=0.0.0.0 ROCKD_PORT=8080
EXPOSE 8080
HEALTHCHECK --interval=30s --timeout=3s --start-period=5s CMD curl -fsS http://127.0.0.1:8080/healthz || exit 1
STOPSIGNAL SIGTERM
ENTRYPOINT ["/usr/local/bin/rockd"]
