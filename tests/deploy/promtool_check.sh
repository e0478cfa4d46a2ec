#!/usr/bin/env bash
# ctest DeployPromtoolRules: the Prometheus files of deploy/ with promtool
# (Debian's prometheus package):
#   promtool check config  deploy/prometheus/prometheus.yml, prometheus-k8s.yml
#   promtool check rules   deploy/prometheus/alerts.yml
#   promtool test rules    deploy/prometheus/alerts_test.yml (each alert fires and stays quiet)
# and that every alert of alerts.yml has a unit test that expects it to fire
# and one that expects it quiet.
#   tests/deploy/promtool_check.sh DEPLOY_DIR
set -euo pipefail
DEPLOY_TEST=DeployPromtoolRules
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
deploy=${1:?usage: promtool_check.sh DEPLOY_DIR}
need promtool "Debian package prometheus"
need python3 "Debian package python3"
prom=$deploy/prometheus
for f in prometheus.yml prometheus-k8s.yml alerts.yml alerts_test.yml; do
  [[ -f $prom/$f ]] || fail "missing $prom/$f"
done

say "$(promtool --version 2>&1 | head -n1)"
for config in prometheus.yml prometheus-k8s.yml; do
  out=$(promtool check config "$prom/$config" 2>&1) || { echo "$out" >&2; fail "promtool check config $config"; }
done
out=$(promtool check rules "$prom/alerts.yml" 2>&1) || { echo "$out" >&2; fail "promtool check rules alerts.yml"; }
say "$(grep -o '[0-9]* rules found' <<<"$out")"
# promtool resolves rule_files relative to the test file.
out=$(cd "$prom" && promtool test rules alerts_test.yml 2>&1) || { echo "$out" >&2; fail "promtool test rules alerts_test.yml"; }
grep -q SUCCESS <<<"$out" || { echo "$out" >&2; fail "promtool test rules did not report SUCCESS"; }

# Coverage: each alert is expected to fire somewhere and expected quiet somewhere.
python3 - "$prom/alerts.yml" "$prom/alerts_test.yml" <<'PY' || fail "alert rule unit tests are incomplete"
import sys
try:
    import yaml
except ImportError:
    sys.exit("python3-yaml is not installed (scripts/install-deps.sh installs it)")
rules = yaml.safe_load(open(sys.argv[1]))
tests = yaml.safe_load(open(sys.argv[2]))
alerts = [r["alert"] for g in rules["groups"] for r in g["rules"] if "alert" in r]
fires, quiet = set(), set()
for t in tests["tests"]:
    for a in t.get("alert_rule_test", []):
        (fires if a.get("exp_alerts") else quiet).add(a["alertname"])
bad = [(a, "never expected to fire" if a not in fires else "never expected quiet")
       for a in alerts if a not in fires or a not in quiet]
unknown = (fires | quiet) - set(alerts)
for a, why in bad:
    print(f"alert {a}: {why} in alerts_test.yml", file=sys.stderr)
for a in sorted(unknown):
    print(f"alerts_test.yml tests {a}, which alerts.yml does not define", file=sys.stderr)
if bad or unknown or len(alerts) < 5:
    sys.exit(1)
print(f"[DeployPromtoolRules] {len(alerts)} alerts, each tested firing and quiet")
PY
say "passed"
