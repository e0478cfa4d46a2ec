# shellcheck shell=bash
# free_ports N (sourced by the scripts and tests that start servers): N distinct loopback TCP
# ports that were free a moment ago, on one line. The kernel picks them (bind to port 0), so
# they are not in use when picked; a server started on one can still find it taken in between
# and should be retried on others.
free_ports() {
  python3 -c '
import socket, sys
s = [socket.socket() for _ in range(int(sys.argv[1]))]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])' "$1"
}
