# syntax=docker/dockerfile:1
# motion: the service images.
#   docker build -t motion/motiond:0.1.0 .                                  the server (the last stage, motiond)
#   docker build --target motion-tools -t motion/motion-tools:0.1.0 .     motionctl that draws, and motion-lab
#   docker run --rm -p 50051:50051 -p 9090:9090 motion/motiond:0.1.0
#   docker exec <container> motionctl health
# deploy/compose.yaml and deploy/k8s/ run the server image; scripts/image-check.sh builds both
# with podman and checks the server as an operator runs it (docs/operations.md, "The image").
#
# Build stage: Debian 12 with the build group of the project's one dependency script.
# MOTION_NATIVE=OFF so the binaries run on any x86-64 CPU, not only the build machine's.
FROM debian:bookworm AS build
WORKDIR /src
# Dependencies first, so this layer is reused while only the sources change.
COPY scripts/install-deps.sh scripts/install-deps.sh
RUN scripts/install-deps.sh --build-only && rm -rf /var/lib/apt/lists/*
COPY . .
# Two build trees over one ccache: build/server's motionctl is built with MOTION_CLIENT_RENDER=OFF
# (no cairo: it links only libraries motiond loads too), build/tools' draws; the second tree's
# compiles of the shared sources are cache hits.
RUN export CCACHE_DIR=/tmp/ccache \
 && cmake -S . -B build/server -G Ninja -DCMAKE_BUILD_TYPE=Release -DMOTION_NATIVE=OFF -DMOTION_CCACHE=ON \
      -DMOTION_BUILD_TESTS=OFF -DMOTION_BUILD_BENCH=OFF -DMOTION_CLIENT_RENDER=OFF \
 && cmake -S . -B build/tools -G Ninja -DCMAKE_BUILD_TYPE=Release -DMOTION_NATIVE=OFF -DMOTION_CCACHE=ON \
      -DMOTION_BUILD_TESTS=OFF -DMOTION_BUILD_BENCH=OFF -DMOTION_CLIENT_RENDER=ON \
 && cmake --build build/server --target motiond motionctl \
 && cmake --build build/tools --target motionctl motion-lab \
 && install -D -m 0755 -t /out/server build/server/server/motiond build/server/client/motionctl \
 && install -D -m 0755 -t /out/tools build/tools/client/motionctl build/tools/tools/motion-lab \
 && strip --strip-unneeded /out/server/* /out/tools/* \
 && rm -rf /tmp/ccache

# The server's runtime: only the shared libraries motiond loads (the server's motionctl loads a
# subset of them). The list is `ldd` of the built binaries mapped to packages with `dpkg -S`
# (libc6 is already in bookworm-slim); ctest DeployDockerfileLibs (tests/deploy/dockerfile_libs.sh)
# fails when it drifts from what the binaries need. ca-certificates: motionctl --tls uses the
# system roots. What each package weighs: docs/operations.md, "The image".
FROM debian:bookworm-slim AS motiond-runtime
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      libgrpc++1.51 libgrpc29 libprotobuf32 libabsl20220623 libre2-9 libc-ares2 libssl3 \
      libprometheus-cpp-core1.0 libcpp-httplib0.11 libbrotli1 libsimdjson14 \
      libspdlog1.10 libfmt9 libopenblas0-pthread libgfortran5 libquadmath0 \
      libstdc++6 libgcc-s1 zlib1g \
      ca-certificates \
 && apt-get clean && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin /var/cache/debconf/*-old /var/log/apt /var/log/dpkg.log
# A fixed numeric uid/gid so Kubernetes' runAsNonRoot can verify it (deploy/k8s uses 10001).
RUN groupadd --system --gid 10001 motion \
 && useradd --system --uid 10001 --gid motion --home-dir /nonexistent --no-create-home \
      --shell /usr/sbin/nologin motion

# The tools: motionctl with generate --render, and motion-lab (synth, train, render, eval).
# Drawing adds cairo and giflib with their X and font libraries (ldd of these two binaries
# beyond the server's packages); fonts-dejavu-core: the captions of the pictures.
FROM motiond-runtime AS motion-tools
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      libcairo2 libgif7 libpixman-1-0 libpng16-16 libfreetype6 libfontconfig1 libexpat1 \
      libx11-6 libxau6 libxcb1 libxcb-render0 libxcb-shm0 libxdmcp6 libxext6 libxrender1 libbsd0 libmd0 \
      fonts-dejavu-core \
 && apt-get clean && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin /var/cache/debconf/*-old /var/log/apt /var/log/dpkg.log
COPY --from=build /out/tools/ /usr/local/bin/
USER 10001:10001
WORKDIR /tmp
ENTRYPOINT ["/usr/local/bin/motionctl"]
CMD ["--help"]

# The server image (the default target).
FROM motiond-runtime AS motiond
COPY --from=build /out/server/ /usr/local/bin/
# The bundled model repository <model>/<version>/model.ckpt, read-only (owned
# by root). Mount a volume over MOTIOND_MODEL_ROOT to serve other models.
COPY models/ /opt/motion/models/
ENV MOTIOND_LISTEN=0.0.0.0:50051 \
    MOTIOND_METRICS_LISTEN=0.0.0.0:9090 \
    MOTIOND_HTTP_LISTEN=0.0.0.0:8080 \
    MOTIOND_MODEL_ROOT=/opt/motion/models
USER 10001:10001
# gRPC (motion.v1.MotionService, grpc.health.v1.Health, reflection), Prometheus /metrics and the HTTP/JSON API.
EXPOSE 50051 9090 8080
# SERVING once a model is loaded; NOT_SERVING (exit 10) while none is or while draining.
# MOTIOND_LISTEN's port when it is set to another one (two replicas sharing a network namespace).
HEALTHCHECK --interval=15s --timeout=5s --start-period=30s --retries=3 \
  CMD ["/bin/sh", "-c", "exec /usr/local/bin/motionctl --addr \"127.0.0.1:${MOTIOND_LISTEN##*:}\" --deadline 3 health"]
# motiond runs as PID 1: it takes SIGTERM (drain for --grace s, then exit 0)
# and SIGHUP (reload the models) itself.
STOPSIGNAL SIGTERM
ENTRYPOINT ["/usr/local/bin/motiond"]
