# syntax=docker/dockerfile:1
# motion: the service image (motiond + motionctl + the bundled models).
#   docker build -t motion/motiond:0.1.0 .
#   docker run --rm -p 50051:50051 -p 9090:9090 motion/motiond:0.1.0
#   docker exec <container> motionctl health
# deploy/compose.yaml and deploy/k8s/ run this image; docs/operations.md.
#
# Build stage: Debian 12 with the project's one dependency script (the same
# command as the README). MOTION_NATIVE=OFF so the binaries run on any x86-64
# CPU, not only the build machine's.
FROM debian:bookworm AS build
WORKDIR /src
# Dependencies first, so this layer is reused while only the sources change.
COPY scripts/install-deps.sh scripts/install-deps.sh
RUN scripts/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN cmake --preset release -DMOTION_NATIVE=OFF -DMOTION_CCACHE=OFF -DMOTION_BUILD_TESTS=OFF -DMOTION_BUILD_BENCH=OFF \
 && cmake --build --preset release --target motiond motionctl \
 && install -D -m 0755 build/release/server/motiond /out/bin/motiond \
 && install -D -m 0755 build/release/client/motionctl /out/bin/motionctl \
 && strip --strip-unneeded /out/bin/motiond /out/bin/motionctl

# Runtime stage: only the shared libraries the two binaries load. The list is
# `ldd` of the built binaries mapped to packages with `dpkg -S` (libc6,
# libgcc-s1, libstdc++6 and zlib1g are already in bookworm-slim);
# ctest DeployDockerfileLibs (tests/deploy/dockerfile_libs.sh) fails when it
# drifts from what the binaries need (cairo and giflib with their X and
# font libraries: motionctl generate --render). ca-certificates: motionctl
# --tls uses the system roots; fonts-dejavu-core: the captions of --render.
FROM debian:bookworm-slim AS runtime
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      libgrpc++1.51 libgrpc29 libprotobuf32 libabsl20220623 libre2-9 libc-ares2 libssl3 \
      libprometheus-cpp-core1.0 libcpp-httplib0.11 \
      libspdlog1.10 libfmt9 libopenblas0-pthread libgfortran5 libquadmath0 \
      libcairo2 libgif7 libpixman-1-0 libpng16-16 libfreetype6 libfontconfig1 libexpat1 libbrotli1 \
      libx11-6 libxau6 libxcb1 libxcb-render0 libxcb-shm0 libxdmcp6 libxext6 libxrender1 libbsd0 libmd0 \
      libstdc++6 libgcc-s1 zlib1g \
      ca-certificates fonts-dejavu-core \
 && rm -rf /var/lib/apt/lists/*
# A fixed numeric uid/gid so Kubernetes' runAsNonRoot can verify it (deploy/k8s uses 10001).
RUN groupadd --system --gid 10001 motion \
 && useradd --system --uid 10001 --gid motion --home-dir /nonexistent --no-create-home \
      --shell /usr/sbin/nologin motion
COPY --from=build /out/bin/ /usr/local/bin/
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
HEALTHCHECK --interval=15s --timeout=5s --start-period=30s --retries=3 \
  CMD ["/usr/local/bin/motionctl", "--addr", "127.0.0.1:50051", "--deadline", "3", "health"]
# motiond runs as PID 1: it takes SIGTERM (drain for --grace s, then exit 0)
# and SIGHUP (reload the models) itself.
STOPSIGNAL SIGTERM
ENTRYPOINT ["/usr/local/bin/motiond"]
