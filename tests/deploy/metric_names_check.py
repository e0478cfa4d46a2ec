#!/usr/bin/env python3
"""Every metric that deploy/prometheus/alerts.yml and the Grafana dashboard
query exists: raw motiond metrics in a live scrape, recording-rule names in
alerts.yml.
   metric_names_check.py SCRAPE_FILE ALERTS_YML DASHBOARD_JSON
Exit 1 (with the names) when one is missing."""
import json
import re
import sys

try:
    import yaml
except ImportError:
    sys.exit("python3-yaml is not installed (scripts/install-deps.sh installs it)")

scrape_file, alerts_file, dashboard_file = sys.argv[1:4]

# Series names in the text exposition format, with histogram/summary families.
scraped = set()
for line in open(scrape_file):
    if line.startswith("# TYPE "):
        scraped.add(line.split()[2])
    elif line and not line.startswith("#"):
        m = re.match(r"[a-zA-Z_:][a-zA-Z0-9_:]*", line)
        if m:
            scraped.add(m.group(0))

rules = yaml.safe_load(open(alerts_file))
recorded = {r["record"] for g in rules["groups"] for r in g["rules"] if "record" in r}
exprs = [("alerts.yml " + (r.get("alert") or r.get("record")), r["expr"]) for g in rules["groups"] for r in g["rules"]]


def panel_exprs(panels):
    for p in panels:
        for t in p.get("targets", []):
            if "expr" in t:
                yield ("dashboard panel '%s'" % p.get("title"), t["expr"])
        yield from panel_exprs(p.get("panels", []))


dashboard = json.load(open(dashboard_file))
exprs += list(panel_exprs(dashboard["panels"]))
for v in dashboard.get("templating", {}).get("list", []):
    if v.get("type") == "query":
        q = v["query"]["query"] if isinstance(v["query"], dict) else v["query"]
        exprs.append(("dashboard variable $%s" % v["name"], q))

# Metric names in PromQL: motion's own prefixes and recording rules (level:metric:ops).
name_re = re.compile(r"(?<![\w:\"'.$])((?:grpc_server_|motion_)[a-zA-Z0-9_]*|[a-z_]+:[a-zA-Z0-9_]+:[a-zA-Z0-9_]+)(?![\w\"'])")
missing = []
used = set()
for where, expr in exprs:
    # Drop label matchers' values and strings, keep names.
    text = re.sub(r'"(?:[^"\\]|\\.)*"', '""', expr)
    for name in name_re.findall(text):
        used.add(name)
        if ":" in name:
            if name not in recorded:
                missing.append("%s: recording rule %s is not defined in alerts.yml" % (where, name))
        elif name not in scraped:
            missing.append("%s: %s is not in motiond's /metrics" % (where, name))

if len(used) < 8:
    missing.append("found only %d metric names in the rules and the dashboard: %s" % (len(used), sorted(used)))
for m in missing:
    print(m, file=sys.stderr)
if missing:
    sys.exit(1)
print("[metric_names_check] %d metric names used by alerts.yml and the dashboard all exist" % len(used))
