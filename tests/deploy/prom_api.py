#!/usr/bin/env python3
"""The Prometheus HTTP API checks of DeployPrometheusScrape (prometheus_scrape.sh),
in one process per phase so polling stays cheap on a loaded machine.
   prom_api.py URL round1   target up; the first round of calls scraped
   prom_api.py URL final N  the request, latency and model series (N model folders); rules loaded and evaluated
Each check is retried for up to 30 s; exit 1 with the last answer when one never holds."""
import json
import sys
import time
import urllib.parse
import urllib.request

url, phase = sys.argv[1], sys.argv[2]
BUNDLED_MODELS = int(sys.argv[3]) if len(sys.argv) > 3 else 0
t_start = time.monotonic()


def get(path, **params):
    q = ("?" + urllib.parse.urlencode(params)) if params else ""
    with urllib.request.urlopen(url + "/api/v1/" + path + q, timeout=5) as r:
        d = json.load(r)
    if d.get("status") != "success":
        raise AssertionError(d)
    return d["data"]


def query(promql):
    return get("query", query=promql)["result"]


def poll(what, check):
    t0 = time.monotonic()
    last = None
    while time.monotonic() - t0 < 30:
        try:
            check()
            print("[DeployPrometheusScrape] ok (%.1f s): %s" % (time.monotonic() - t_start, what), flush=True)
            return
        except Exception as e:  # noqa: BLE001 - any failure is retried, the last one reported
            last = e
        time.sleep(0.3)
    sys.exit("[DeployPrometheusScrape] FAIL: %s (not true after 30 s): %r" % (what, last))


def target_up():
    t = [x for x in get("targets")["activeTargets"] if x["labels"].get("job") == "motiond"]
    assert len(t) == 1 and t[0]["health"] == "up", t


def value_is(promql, expected):
    def check():
        r = query(promql)
        assert len(r) == 1 and float(r[0]["value"][1]) == expected, r
    return check


def handled():
    c = {(x["metric"]["grpc_method"], x["metric"]["grpc_code"]): float(x["value"][1])
         for x in query('sum by (grpc_method, grpc_code) (grpc_server_handled_total{job="motiond"})')}
    assert c.get(("Generate", "OK")) == 2 and c.get(("Classify", "OK")) == 3, c
    assert c.get(("Generate", "InvalidArgument")) == 1, c


def buckets():
    r = query('count by (grpc_method) (grpc_server_handling_seconds_bucket{job="motiond", grpc_method=~"Classify|Generate"})')
    assert sorted(x["metric"]["grpc_method"] for x in r) == ["Classify", "Generate"], r
    assert all(int(x["value"][1]) >= 15 for x in r), r  # 14 bounds + Inf


def rules():
    groups = {g["name"]: g for g in get("rules")["groups"]}
    assert {"motion-recording", "motion-alerts"} <= set(groups), list(groups)
    n = 0
    for g in groups.values():
        for r in g["rules"]:
            assert r["health"] == "ok", (r["name"], r.get("lastError"))
            assert r.get("lastEvaluation", "").startswith("20"), (r["name"], "not evaluated yet")
            n += 1
    assert n >= 13, n


def recorded():
    r = query('job_method_code:grpc_server_handled:rate5m{job="motiond", grpc_method="Generate", grpc_code="OK"}')
    assert len(r) == 1 and float(r[0]["value"][1]) > 0, r


def p99():
    r = query('job_method:grpc_server_handling_seconds:p99_5m{job="motiond", grpc_method="Generate"}')
    assert len(r) == 1 and 0 < float(r[0]["value"][1]) <= 10, r


def nothing_firing():
    r = query('ALERTS{alertstate="firing"}')
    assert r == [], r


if phase == "round1":
    poll("target motiond is up", target_up)
    poll("up{job=\"motiond\"} == 1", value_is('up{job="motiond"}', 1))
elif phase == "scraped1":
    poll("the first round of calls is scraped",
         value_is('grpc_server_handled_total{job="motiond", grpc_method="Classify", grpc_code="OK"}', 2))
elif phase == "final":
    poll("grpc_server_handled_total: Generate OK 2, Classify OK 3, Generate InvalidArgument 1", handled)
    poll("grpc_server_handling_seconds_bucket series for Classify and Generate", buckets)
    poll("motion_model_info: the %d bundled models" % BUNDLED_MODELS,
         value_is('count(count by (model) (motion_model_info{job="motiond"} == 1))', BUNDLED_MODELS))
    poll("alerts.yml rule groups loaded and evaluated without errors", rules)
    poll("recording rule job_method_code:grpc_server_handled:rate5m > 0", recorded)
    poll("p99 from the scraped buckets is a latency", p99)
    nothing_firing()
else:
    sys.exit("usage: prom_api.py URL round1|scraped1|final")
