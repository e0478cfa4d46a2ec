#!/usr/bin/env bash
# Whether idle connections stall prometheus-cpp's metrics endpoint (docs/reliability.md):
# 6 connections that send nothing, then one scrape, with Exposer's default (civetweb's 2
# threads) and with motiond's options (8 threads, request_timeout_ms 5000). Compiles a small
# program with the system's g++ and prometheus-cpp; takes up to a minute (the default stalls).
#   scripts/exposer-idle-check.sh
set -euo pipefail
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat >"$tmp/check.cpp" <<'CPP'
// Before/after check for docs/reliability.md: 6 idle connections, then one scrape.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <prometheus/exposer.h>
#include <prometheus/registry.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>
int connect_to(int port) {
  int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{}; a.sin_family = AF_INET; a.sin_port = htons(port); inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
  connect(fd, (sockaddr*)&a, sizeof a); return fd;
}
int main(int argc, char**) {
  std::unique_ptr<prometheus::Exposer> e;
  if (argc > 1) e = std::make_unique<prometheus::Exposer>(std::vector<std::string>{"listening_ports", "127.0.0.1:0", "num_threads", "8", "request_timeout_ms", "5000"});
  else e = std::make_unique<prometheus::Exposer>("127.0.0.1:0");
  auto reg = std::make_shared<prometheus::Registry>(); e->RegisterCollectable(reg);
  int port = e->GetListeningPorts().front();
  std::vector<int> idle; for (int i = 0; i < 6; ++i) idle.push_back(connect_to(port));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  auto t0 = std::chrono::steady_clock::now();
  int fd = connect_to(port); timeval tv{60, 0}; setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  std::string req = "GET /metrics HTTP/1.0\r\n\r\n"; send(fd, req.data(), req.size(), 0);
  char buf[4096]; std::string out; for (ssize_t n; (n = recv(fd, buf, sizeof buf, 0)) > 0;) out.append(buf, n);
  double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s: scrape answered %s after %.2f s\n", argc > 1 ? "motiond's options" : "Exposer(bind_address) default", out.find("200 OK") != std::string::npos ? "200 OK" : "nothing", s);
}
CPP
g++ -std=c++20 -O1 "$tmp/check.cpp" -o "$tmp/check" -lprometheus-cpp-pull -lprometheus-cpp-core -lpthread
"$tmp/check"
"$tmp/check" motiond
