# syntax=docker/dockerfile:1
# motion: build in Debian 12 with the project's one dependency script, ship
# only the binary. Until the service exists (issue 6) the image runs the
# engine demo:   docker build -t motion . && docker run --rm motion --epochs 5
#
# The build uses MOTION_NATIVE=OFF so the binary runs on any x86-64 CPU, not
# only the build machine's.

FROM debian:bookworm AS build
WORKDIR /src
# Dependencies first, so this layer is reused while only the sources change.
COPY scripts/install-deps.sh scripts/install-deps.sh
RUN scripts/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN cmake --preset release -DMOTION_NATIVE=OFF -DMOTION_BUILD_TESTS=OFF -DMOTION_BUILD_BENCH=OFF \
 && cmake --build --preset release --target motion-demo \
 && install -D -m 0755 build/release/tools/motion-demo /out/motion-demo

FROM debian:bookworm-slim AS runtime
# The demo links the engine statically; it needs only libstdc++, which the
# base image already has (apt depends on it).
COPY --from=build /out/motion-demo /usr/local/bin/motion-demo
RUN groupadd --system motion && useradd --system --gid motion --no-create-home --shell /usr/sbin/nologin motion
USER motion:motion
ENTRYPOINT ["/usr/local/bin/motion-demo"]
