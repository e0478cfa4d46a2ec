# The load balancer of two motiond replicas behind one address: Debian 12's HAProxy with
# haproxy.cfg (gRPC over h2c on :50051, statistics on :8404/stats).
#   podman build -t motion/balancer:0.1.0 deploy/haproxy
# scripts/replicas-check.sh runs it in a podman pod with two replicas (docs/operations.md).
FROM debian:bookworm-slim
RUN apt-get update \
 && apt-get install -y --no-install-recommends haproxy \
 && apt-get clean && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin /var/cache/debconf/*-old /var/log/apt /var/log/dpkg.log
COPY haproxy.cfg /etc/haproxy/haproxy.cfg
USER haproxy
EXPOSE 50051 8404
# SIGUSR1: stop accepting, let the calls in flight finish, then exit.
STOPSIGNAL SIGUSR1
ENTRYPOINT ["/usr/sbin/haproxy", "-db", "-f", "/etc/haproxy/haproxy.cfg"]
