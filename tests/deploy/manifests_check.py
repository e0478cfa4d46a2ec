#!/usr/bin/env python3
"""ctest DeployManifests: deploy/k8s, deploy/compose.yaml, the Prometheus and
Grafana files and the Dockerfile agree with each other and with the server's
real flags (`motiond --help`), then each Deployment's ConfigMap and args are
given to a real motiond, which must start with them and answer SERVING to
the health service names its probes ask for.

   manifests_check.py MOTIOND MOTIONCTL REPO_ROOT

Fails (exit 1) listing every disagreement."""
import glob
import json
import os
import re
import shlex
import signal
import socket
import subprocess
import sys
import tempfile
import time

try:
    import yaml
except ImportError:
    sys.exit("[DeployManifests] FAIL: python3-yaml is not installed (scripts/install-deps.sh installs it)")

motiond, motionctl, root = sys.argv[1:4]
deploy = os.path.join(root, "deploy")
k8s_dir = os.path.join(deploy, "k8s")
problems = []


def say(msg):
    print("[DeployManifests] " + msg, flush=True)


def check(cond, msg):
    if not cond:
        problems.append(msg)
    return cond


def port_of(hostport):
    m = re.fullmatch(r"(?:\[[^\]]*\]|[^:]*):(\d+)", str(hostport))
    return int(m.group(1)) if m else None


# ---- the server's flags ---------------------------------------------------
help_text = subprocess.run([motiond, "--help"], check=True, capture_output=True, text=True).stdout
flags = {}  # name -> {"default": str|None, "env": str|None}
for line in help_text.splitlines():
    m = re.match(r"\s+(?:-\w,)?--([a-z][\w-]*)(.*)$", line)
    if not m:
        continue
    rest = m.group(2)
    env = re.search(r"\(Env:(\w+)\)", rest)
    default = re.search(r"=(\S+)", rest.split("(Env:")[0])
    flags[m.group(1)] = {"default": default.group(1) if default else None, "env": env.group(1) if env else None}
env_to_flag = {v["env"]: k for k, v in flags.items() if v["env"]}
for f in ("listen", "metrics-listen", "model-root", "max-in-flight", "grace"):
    if f not in flags:
        sys.exit("[DeployManifests] FAIL: motiond --help has no --%s; cannot check the manifests:\n%s" % (f, help_text))
say("motiond --help: %d flags, %d with MOTIOND_* variables" % (len(flags), len(env_to_flag)))


def parse_args(args, where):
    """['--a=1', '--b', '2', '--flag'] -> {'a': '1', 'b': '2', 'flag': None}; unknown flags are problems."""
    out, i = {}, 0
    args = [str(a) for a in (args or [])]
    while i < len(args):
        a = args[i]
        if not a.startswith("--"):
            problems.append("%s: argument %r is not a --flag" % (where, a))
            i += 1
            continue
        name, eq, value = a[2:].partition("=")
        if name not in flags:
            problems.append("%s: motiond has no flag --%s (motiond --help)" % (where, name))
        elif not eq and i + 1 < len(args) and not args[i + 1].startswith("--"):
            value, i = args[i + 1], i + 1
        out[name] = value if (eq or value) else None
        i += 1
    return out


def check_env(envmap, where):
    for k in envmap:
        check(k in env_to_flag, "%s: %s is not an environment variable of motiond (motiond --help lists %s)"
              % (where, k, ", ".join(sorted(env_to_flag))))


def effective(flag, envmap, argmap):
    """The value motiond will use: a flag beats its variable beats the default."""
    if flag in argmap:
        return argmap[flag]
    env = flags[flag]["env"]
    if env and env in envmap:
        return str(envmap[env])
    return flags[flag]["default"]


grpc_default = port_of(flags["listen"]["default"])
metrics_default = port_of(flags["metrics-listen"]["default"])

# ---- Dockerfile ---------------------------------------------------------------
dockerfile = open(os.path.join(root, "Dockerfile")).read()
stages = re.split(r"(?m)^FROM\s+", dockerfile)
slim = [st for st in stages if st.startswith("debian:bookworm-slim")]
check(any(st.startswith("debian:bookworm ") or st.startswith("debian:bookworm\n") for st in stages),
      "Dockerfile: no build stage FROM debian:bookworm")
check(len(slim) == 1 and slim[0].startswith("debian:bookworm-slim AS motiond-runtime\n"),
      "Dockerfile: no one runtime stage `FROM debian:bookworm-slim AS motiond-runtime`")
check(re.search(r"useradd [^\n]*--uid 10001", slim[0] if slim else ""),
      "Dockerfile: the runtime stage does not create the uid 10001 the images run as")
# The server image is the last stage (what `docker build .` makes); the tools image is a stage of its own.
runtime = stages[-1]
check(runtime.startswith("motiond-runtime AS motiond\n"),
      "Dockerfile: the last stage is not `FROM motiond-runtime AS motiond` (the server image)")
tools = [st for st in stages if st.startswith("motiond-runtime AS motion-tools\n")]
check(len(tools) == 1, "Dockerfile: no stage `FROM motiond-runtime AS motion-tools`")
check("scripts/install-deps.sh --build-only" in dockerfile,
      "Dockerfile: the build stage does not run scripts/install-deps.sh --build-only")
for tree, render in (("server", "OFF"), ("tools", "ON")):
    configure = re.search(r"cmake -S \. -B build/%s (.*?)&&" % tree, dockerfile, re.S)
    flags_of_tree = configure.group(1) if configure else ""
    for opt in ("-DMOTION_NATIVE=OFF", "-DMOTION_BUILD_TESTS=OFF", "-DMOTION_BUILD_BENCH=OFF",
                "-DMOTION_CLIENT_RENDER=" + render):
        check(opt in flags_of_tree, "Dockerfile: build/%s is not configured with %s" % (tree, opt))
    check(re.search(r"-t /out/%s build/%s/" % (tree, tree), dockerfile),
          "Dockerfile: /out/%s is not installed from build/%s" % (tree, tree))
check(re.search(r"--build build/server --target\s+motiond\s+motionctl", dockerfile),
      "Dockerfile: build/server does not build --target motiond motionctl")
check(re.search(r"(?m)^COPY --from=build /out/server/ /usr/local/bin/", runtime),
      "Dockerfile: the server image does not copy /out/server (motionctl without drawing)")
check(tools and re.search(r"(?m)^COPY --from=build /out/tools/ /usr/local/bin/", tools[0]),
      "Dockerfile: the tools image does not copy /out/tools")
exposed = sorted(int(p) for line in re.findall(r"(?m)^EXPOSE\s+(.+)$", runtime) for p in re.findall(r"\d+", line))
docker_env = dict(re.findall(r"(MOTIOND_\w+)=(\S+)", " ".join(re.findall(r"(?ms)^ENV\s+(.*?)(?<!\\)$", runtime))))
check_env(docker_env, "Dockerfile ENV")
d_grpc = port_of(effective("listen", docker_env, {}))
d_metrics = port_of(effective("metrics-listen", docker_env, {}))
d_http = port_of(effective("http-listen", docker_env, {}))
check(d_http is not None, "Dockerfile: the image does not serve the HTTP/JSON API (MOTIOND_HTTP_LISTEN)")
check(exposed == sorted([d_grpc, d_metrics, d_http]), "Dockerfile: EXPOSE %s, but motiond listens on %s, %s and %s"
      % (exposed, d_grpc, d_metrics, d_http))
hc = re.search(r"(?ms)^HEALTHCHECK\s.*?CMD\s+(.*?)(?<!\\)$", runtime)
# The port: MOTIOND_LISTEN's, written out or taken from the variable by the shell.
check(hc and "motionctl" in hc.group(1) and re.search(r"\bhealth\b", hc.group(1))
      and ((":%d" % d_grpc) in hc.group(1) or "${MOTIOND_LISTEN##*:}" in hc.group(1)),
      "Dockerfile: HEALTHCHECK is not `motionctl --addr ...:%s health`" % d_grpc)
user = re.findall(r"(?m)^USER\s+(\S+)", runtime)
docker_uid = int(user[-1].split(":")[0]) if user and user[-1].split(":")[0].isdigit() else None
check(docker_uid not in (None, 0), "Dockerfile: the runtime stage's USER is not a numeric non-root uid: %s" % user)
m = re.search(r"docker build -t (\S+) \.", dockerfile)
image = m.group(1) if m else None
check(image, "Dockerfile: the header has no `docker build -t IMAGE .` line naming the image")
model_copy = re.search(r"(?m)^COPY\s+models/?\s+(\S+)", runtime)
check(model_copy and docker_env.get("MOTIOND_MODEL_ROOT", "").rstrip("/") == model_copy.group(1).rstrip("/"),
      "Dockerfile: MOTIOND_MODEL_ROOT is not where models/ is copied")

# ---- compose --------------------------------------------------------------------
compose = yaml.safe_load(open(os.path.join(deploy, "compose.yaml")))
svc = compose.get("services", {})
check({"motiond", "prometheus", "grafana"} <= set(svc), "compose.yaml: services are %s" % sorted(svc))
cm = svc.get("motiond", {})
check(cm.get("image") == image, "compose.yaml: motiond image %r, Dockerfile builds %r" % (cm.get("image"), image))
check(cm.get("build", {}).get("context") == ".." and cm.get("build", {}).get("dockerfile") == "Dockerfile",
      "compose.yaml: motiond is not built from the top-level Dockerfile")
c_env = dict(docker_env)
c_env.update({k: str(v) for k, v in (cm.get("environment") or {}).items()})
check_env(cm.get("environment") or {}, "compose.yaml motiond environment")
c_args = parse_args(cm.get("command"), "compose.yaml motiond command")
c_grpc = port_of(effective("listen", c_env, c_args))
c_metrics = port_of(effective("metrics-listen", c_env, c_args))
c_http = port_of(effective("http-listen", c_env, c_args))
c_ports = sorted(int(str(p).rsplit(":", 1)[1]) for p in cm.get("ports", []))
c_listens = sorted([c_grpc, c_metrics] + ([c_http] if c_http else []))
check(c_ports == c_listens, "compose.yaml: motiond publishes container ports %s, it listens on %s" % (c_ports, c_listens))
test = " ".join(cm.get("healthcheck", {}).get("test", []))
check("motionctl" in test and "health" in test, "compose.yaml: motiond healthcheck is not motionctl health: " + test)
for name, s in svc.items():
    for v in s.get("volumes", []):
        src = str(v).split(":")[0]
        if src.startswith("."):
            check(os.path.exists(os.path.join(deploy, src)), "compose.yaml: %s mounts %s, which does not exist" % (name, src))
prom_compose = yaml.safe_load(open(os.path.join(deploy, "prometheus", "prometheus.yml")))
targets = [t for sc in prom_compose["scrape_configs"] if sc["job_name"] == "motiond"
           for st in sc.get("static_configs", []) for t in st["targets"]]
check(targets == ["motiond:%d" % c_metrics], "prometheus.yml: job motiond scrapes %s, compose serves motiond:%d"
      % (targets, c_metrics))
ds = yaml.safe_load(open(os.path.join(deploy, "grafana", "provisioning", "datasources", "prometheus.yaml")))
urls = [d.get("url") for d in ds.get("datasources", [])]
check("http://prometheus:9090" in urls, "grafana datasource url %s is not the compose prometheus" % urls)
dash_prov = yaml.safe_load(open(os.path.join(deploy, "grafana", "provisioning", "dashboards", "motion.yaml")))
dash_path = dash_prov["providers"][0]["options"]["path"]
check(any(str(v).split(":")[1] == dash_path for v in svc.get("grafana", {}).get("volumes", [])),
      "compose.yaml: grafana does not mount the dashboards at %s" % dash_path)
dashboard = json.load(open(os.path.join(deploy, "grafana", "dashboards", "motion.json")))
check(dashboard.get("uid") and dashboard.get("panels"), "motion.json: no uid or no panels")

# ---- the balancer of two replicas (deploy/haproxy, scripts/replicas-check.sh) ------
hap_dir = os.path.join(deploy, "haproxy")
hap = open(os.path.join(hap_dir, "haproxy.cfg")).read()
hap_docker = open(os.path.join(hap_dir, "Dockerfile")).read()
hap_binds = {m.group(1): int(m.group(2)) for m in re.finditer(r"(?ms)^frontend (\S+)\n.*?^\s+bind :(\d+)", hap)}
check(re.search(r"(?m)^\s+bind :%d proto h2$" % hap_binds.get("grpc", -1), hap),
      "haproxy.cfg: frontend grpc does not bind a port with proto h2 (gRPC over h2c)")
hap_servers = re.findall(r"(?m)^\s+server (\S+) (.*)$", hap)
check(len(hap_servers) == 2, "haproxy.cfg: %d servers, not the two replicas" % len(hap_servers))
check(re.search(r"(?m)^\s+default-server .*\bproto h2\b", hap), "haproxy.cfg: the replicas are not reached over h2")
chk = re.search(r"(?m)^\s+option httpchk GET (\S+)$", hap)
gateway = open(os.path.join(root, "server", "http_gateway.cpp")).read()
check(chk and ('"%s"' % chk.group(1)) in gateway,
      "haproxy.cfg: the replicas' check %s is not a path of motiond's HTTP/JSON API" % (chk.group(1) if chk else None))
hap_vars = set(re.findall(r"\$\{(\w+)\}", hap))
replicas_script = open(os.path.join(root, "scripts", "replicas-check.sh")).read()
given = set(re.findall(r"\b(MOTION_REPLICA_\w+)=", replicas_script))
check(hap_vars == given, "haproxy.cfg reads %s, scripts/replicas-check.sh sets %s" % (sorted(hap_vars), sorted(given)))
check(hap_docker.startswith("#") and re.search(r"(?m)^FROM debian:bookworm-slim$", hap_docker)
      and re.search(r"(?m)^COPY haproxy.cfg /etc/haproxy/haproxy.cfg$", hap_docker),
      "deploy/haproxy/Dockerfile: not Debian's haproxy on bookworm-slim with haproxy.cfg")
hap_exposed = sorted(int(p) for line in re.findall(r"(?m)^EXPOSE\s+(.+)$", hap_docker) for p in line.split())
check(hap_exposed == sorted(hap_binds.values()),
      "deploy/haproxy/Dockerfile: EXPOSE %s, haproxy.cfg binds %s" % (hap_exposed, sorted(hap_binds.values())))

# ---- Kubernetes -----------------------------------------------------------------
kust = yaml.safe_load(open(os.path.join(k8s_dir, "kustomization.yaml")))
files = sorted(os.path.basename(f) for f in glob.glob(os.path.join(k8s_dir, "*.yaml")) if not f.endswith("kustomization.yaml"))
check(sorted(kust.get("resources", [])) == files, "kustomization.yaml resources %s != the files %s"
      % (sorted(kust.get("resources", [])), files))
namespace = kust.get("namespace")
objs = {}
for f in files:
    for doc in yaml.safe_load_all(open(os.path.join(k8s_dir, f))):
        if doc is None:
            continue
        for key in ("apiVersion", "kind", "metadata"):
            check(key in doc, "%s: a document without %s" % (f, key))
        objs[(doc["kind"], doc["metadata"]["name"])] = doc
say("deploy/k8s: %d objects in %d files" % (len(objs), len(files)))
for k in [("Deployment", "motiond"), ("Deployment", "motiond-trainer"), ("Service", "motiond"),
          ("Service", "motiond-headless"), ("HorizontalPodAutoscaler", "motiond"), ("PodDisruptionBudget", "motiond")]:
    check(k in objs, "deploy/k8s: no %s %s" % k)
repo_tag = image.rsplit(":", 1) if image else ["", ""]
kimg = kust.get("images", [{}])[0]
check(kimg.get("name") == repo_tag[0] and kimg.get("newTag") == repo_tag[1],
      "kustomization.yaml images %s do not name %s" % (kimg, image))
configmaps = {n: d.get("data", {}) for (k, n), d in objs.items() if k == "ConfigMap"}
for n, data in configmaps.items():
    check_env(data, "ConfigMap %s" % n)
    for key in ("MOTIOND_LISTEN", "MOTIOND_METRICS_LISTEN", "MOTIOND_HTTP_LISTEN"):
        if key in data:
            check(port_of(data[key]), "ConfigMap %s: %s=%r is not HOST:PORT" % (n, key, data[key]))

alerts = yaml.safe_load(open(os.path.join(deploy, "prometheus", "alerts.yml")))
alert = {r["alert"]: r for g in alerts["groups"] for r in g["rules"] if "alert" in r}
probe_services = set()
launches = []  # (deployment name, env, args) to start for real below
deployments = {n: d for (k, n), d in objs.items() if k == "Deployment"}
for name, dep in deployments.items():
    where = "Deployment %s" % name
    spec = dep["spec"]
    tmpl = spec["template"]
    pod = tmpl["spec"]
    labels = tmpl["metadata"].get("labels", {})
    check(spec["selector"]["matchLabels"].items() <= labels.items(), where + ": selector does not match the pod labels")
    cs = [c for c in pod["containers"] if c["name"] == "motiond"]
    if not check(len(cs) == 1, where + ": no container named motiond"):
        continue
    c = cs[0]
    for cc in pod["containers"] + pod.get("initContainers", []):
        check(cc["image"] == image, "%s: container %s runs %s, not %s" % (where, cc["name"], cc["image"], image))
    envmap = {}
    for ref in c.get("envFrom", []):
        cmname = ref.get("configMapRef", {}).get("name")
        if check(cmname in configmaps, "%s: envFrom ConfigMap %s does not exist" % (where, cmname)):
            envmap.update({k: str(v) for k, v in configmaps[cmname].items()})
    for e in c.get("env", []):
        envmap[e["name"]] = str(e.get("value", ""))
    check_env({e["name"]: 1 for e in c.get("env", [])}, where + " env")
    args = parse_args(c.get("args"), where + " args")
    check("command" not in c, where + ": overrides the image's ENTRYPOINT (motiond)")
    for f in args:
        env = flags.get(f, {}).get("env")
        check(not (env and env in envmap), "%s: --%s is set both in args and as %s" % (where, f, env))
    ports = {p["name"]: p["containerPort"] for p in c.get("ports", [])}
    grpc_port = port_of(effective("listen", envmap, args))
    metrics_port = port_of(effective("metrics-listen", envmap, args))
    check(ports.get("grpc") == grpc_port, "%s: containerPort grpc %s, motiond listens on %s" % (where, ports.get("grpc"), grpc_port))
    check(ports.get("metrics") == metrics_port,
          "%s: containerPort metrics %s, motiond serves metrics on %s" % (where, ports.get("metrics"), metrics_port))
    for probe in ("startupProbe", "readinessProbe", "livenessProbe"):
        p = c.get(probe)
        if not check(p and "grpc" in p, "%s: %s is not a native gRPC probe" % (where, probe)):
            continue
        check(p["grpc"].get("port") == grpc_port, "%s: %s probes port %s, gRPC is on %s" % (where, probe, p["grpc"].get("port"), grpc_port))
        probe_services.add(p["grpc"].get("service", ""))
    ann = tmpl["metadata"].get("annotations", {})
    check(ann.get("prometheus.io/scrape") == "true" and ann.get("prometheus.io/port") == str(metrics_port)
          and ann.get("prometheus.io/path") == "/metrics",
          "%s: prometheus.io annotations %s do not point at metrics port %s /metrics" % (where, ann, metrics_port))
    res = c.get("resources", {})
    for kind in ("requests", "limits"):
        check({"cpu", "memory"} <= set(res.get(kind, {})), "%s: resources.%s lacks cpu or memory" % (where, kind))
    cpu_limit = str(res.get("limits", {}).get("cpu", "0"))
    cpu_limit = float(cpu_limit[:-1]) / 1000 if cpu_limit.endswith("m") else float(cpu_limit)
    threads = int(effective("threads", envmap, args) or 0)
    check(0 < threads <= max(1, cpu_limit), "%s: --threads %s for a CPU limit of %s" % (where, threads, cpu_limit))
    sc = pod.get("securityContext", {})
    check(sc.get("runAsNonRoot") is True and sc.get("runAsUser") == docker_uid,
          "%s: securityContext %s is not runAsNonRoot with the image's uid %s" % (where, sc, docker_uid))
    grace = float(effective("grace", envmap, args))
    check(pod.get("terminationGracePeriodSeconds", 30) > grace + 5,
          "%s: terminationGracePeriodSeconds %s leaves no room for --grace %s" % (where, pod.get("terminationGracePeriodSeconds"), grace))
    volumes = {v["name"]: v for v in pod.get("volumes", [])}
    mounts = {m["mountPath"]: m for m in c.get("volumeMounts", [])}
    for m in c.get("volumeMounts", []):
        check(m["name"] in volumes, "%s: volumeMount %s has no volume" % (where, m["name"]))
    model_root = effective("model-root", envmap, args)
    mm = mounts.get(model_root)
    pvc = volumes.get(mm["name"], {}).get("persistentVolumeClaim", {}).get("claimName") if mm else None
    check(pvc and ("PersistentVolumeClaim", pvc) in objs,
          "%s: --model-root %s is not a mounted PersistentVolumeClaim" % (where, model_root))
    serving = spec.get("replicas", 1) != 1 or name == "motiond"
    if mm:
        check(bool(mm.get("readOnly")) == (name == "motiond"),
              "%s: the model repository must be read-only for serving replicas and writable for the trainer" % where)
    token = effective("auth-token-file", envmap, args)
    check(token and any(token.startswith(p.rstrip("/") + "/") and "secret" in volumes.get(m["name"], {})
                        for p, m in mounts.items()),
          "%s: --auth-token-file %s is not in a mounted Secret" % (where, token))
    data_root = effective("data-root", envmap, args)
    if data_root:
        check(data_root in mounts, "%s: --data-root %s is not a mounted volume" % (where, data_root))
    if name == "motiond-trainer":
        check(spec.get("replicas") == 1 and spec.get("strategy", {}).get("type") == "Recreate",
              where + ": training must run as exactly one replica with strategy Recreate")
        check(data_root, where + ": no --data-root for Train datasets")
    if name == "motiond":
        limit = int(effective("max-in-flight", envmap, args))
        m = re.search(r">\s*([0-9.]+)\s*$", alert["MotionInFlightNearLimit"]["expr"].strip())
        check(m and float(m.group(1)) == 0.75 * limit,
              "alerts.yml MotionInFlightNearLimit threshold %s is not 75%% of --max-in-flight %d"
              % (m.group(1) if m else "?", limit))
    launches.append((name, envmap, c.get("args") or []))

services = {n: d for (k, n), d in objs.items() if k == "Service"}
for name, s in services.items():
    sel = s["spec"].get("selector", {})
    targets = [d for d in deployments.values() if sel and sel.items() <= d["spec"]["template"]["metadata"]["labels"].items()]
    if not check(len(targets) == 1, "Service %s selects %d Deployments" % (name, len(targets))):
        continue
    cports = {p["name"]: p["containerPort"] for c in targets[0]["spec"]["template"]["spec"]["containers"] for p in c.get("ports", [])}
    for p in s["spec"]["ports"]:
        tp = p.get("targetPort", p["port"])
        check(tp in cports or tp in cports.values(), "Service %s: targetPort %s is not a port of %s"
              % (name, tp, targets[0]["metadata"]["name"]))
        check(cports.get(tp, tp) == p["port"], "Service %s: port %s forwards to %s" % (name, p["port"], cports.get(tp, tp)))
headless = [s for s in services.values() if s["spec"].get("clusterIP") == "None"
            and s["spec"]["selector"] == deployments["motiond"]["spec"]["selector"]["matchLabels"]
            and any(p["name"] == "grpc" for p in s["spec"]["ports"]) and not s["spec"].get("publishNotReadyAddresses")]
check(headless, "deploy/k8s: no headless Service of the serving pods' gRPC port (ready pods only) for client-side balancing")
prom_k8s = yaml.safe_load(open(os.path.join(deploy, "prometheus", "prometheus-k8s.yml")))
for sc in prom_k8s["scrape_configs"]:
    for dsd in sc.get("dns_sd_configs", []):
        for dns in dsd["names"]:
            svc_name, ns = dns.split(".")[0:2]
            s = services.get(svc_name)
            if not check(s, "prometheus-k8s.yml: %s names no Service of deploy/k8s" % dns):
                continue
            check(ns == namespace, "prometheus-k8s.yml: %s is not in namespace %s" % (dns, namespace))
            check(s["spec"].get("clusterIP") == "None" and s["spec"].get("publishNotReadyAddresses") is True,
                  "prometheus-k8s.yml: Service %s must be headless and publish not-ready pods" % svc_name)
            check(dsd.get("port") in [p["port"] for p in s["spec"]["ports"]],
                  "prometheus-k8s.yml: port %s is not a port of Service %s" % (dsd.get("port"), svc_name))
            job_of = s["spec"]["selector"].get("app.kubernetes.io/name")
            check(sc["job_name"] == job_of, "prometheus-k8s.yml: job %s scrapes pods named %s" % (sc["job_name"], job_of))
hpa = objs.get(("HorizontalPodAutoscaler", "motiond"), {}).get("spec", {})
check(hpa.get("scaleTargetRef", {}).get("name") in deployments, "HPA: scaleTargetRef is not a Deployment")
pdb = objs.get(("PodDisruptionBudget", "motiond"), {}).get("spec", {})
check(pdb.get("selector", {}).get("matchLabels") == deployments["motiond"]["spec"]["selector"]["matchLabels"],
      "PDB: selector is not the serving pods'")
check(hpa.get("minReplicas", 1) > pdb.get("minAvailable", 0), "HPA minReplicas %s must exceed the PDB's minAvailable %s"
      % (hpa.get("minReplicas"), pdb.get("minAvailable")))
ops = open(os.path.join(root, "docs", "operations.md")).read()
check(image and image in ops, "docs/operations.md does not name the image %s" % image)

if problems:
    for p in problems:
        print("[DeployManifests] FAIL: " + p, file=sys.stderr)
    sys.exit(1)
say("static checks passed; probe services %s" % sorted(probe_services))


# ---- the real server with each Deployment's settings -------------------------------
def free_ports(n):
    socks = []
    for _ in range(n):
        s = socket.socket()
        s.bind(("127.0.0.1", 0))
        socks.append(s)
    ports = [s.getsockname()[1] for s in socks]
    for s in socks:
        s.close()
    return ports


def health(addr, service=None):
    cmd = [motionctl, "--addr", addr, "--deadline", "2", "health"] + (["--service", service] if service else [])
    r = subprocess.run(cmd, capture_output=True, text=True)
    return r.stdout.strip()


work = tempfile.mkdtemp(prefix="motion-DeployManifests.")
procs = []


def stop_all(*_):
    for p in procs:
        if p.poll() is None:
            p.send_signal(signal.SIGTERM)
            try:
                p.wait(15)
            except subprocess.TimeoutExpired:
                p.kill()
    subprocess.run(["rm", "-rf", work])


signal.signal(signal.SIGTERM, lambda *_: sys.exit("[DeployManifests] FAIL: terminated"))
# Our own deadline, before ctest's TIMEOUT would kill us and leave motiond running.
signal.signal(signal.SIGALRM, lambda *_: sys.exit("[DeployManifests] FAIL: out of time (110 s)"))
signal.alarm(110)
try:
    token_file = os.path.join(work, "token")
    with open(token_file, "w") as f:
        f.write("deploy-test-token\n")
    os.makedirs(os.path.join(work, "data"))
    for name, envmap, args in launches:
        # The manifest's environment and args, with paths and ports made local.
        base = {k: v for k, v in os.environ.items() if not k.startswith("MOTIOND_")}
        env = dict(base, **envmap)
        env["MOTIOND_MODEL_ROOT"] = os.path.join(root, "models")
        env["MOTIOND_AUTH_TOKEN_FILE"] = token_file
        if "MOTIOND_DATA_ROOT" in env:
            env["MOTIOND_DATA_ROOT"] = os.path.join(work, "data")
        for attempt in range(5):
            g, m = free_ports(2)
            env["MOTIOND_LISTEN"] = "127.0.0.1:%d" % g
            env["MOTIOND_METRICS_LISTEN"] = "127.0.0.1:%d" % m
            log_path = os.path.join(work, "%s.%d.log" % (name, attempt))
            log = open(log_path, "w")
            p = subprocess.Popen([motiond] + [str(a) for a in args], env=env, stdin=subprocess.DEVNULL,
                                 stdout=log, stderr=subprocess.STDOUT)
            procs.append(p)
            addr = "127.0.0.1:%d" % g
            t0 = time.monotonic()
            status = ""
            while time.monotonic() - t0 < 60 and p.poll() is None and status != "SERVING":
                status = health(addr)
                if status != "SERVING":
                    time.sleep(0.25)
            text = open(log_path).read()
            if p.poll() is not None and ("cannot listen" in text or "cannot serve metrics" in text):
                continue  # a port was taken in between: new ports
            if status != "SERVING":
                sys.exit("[DeployManifests] FAIL: motiond with the settings of Deployment %s (%s %s) was not SERVING:\n%s"
                         % (name, " ".join("%s=%s" % kv for kv in sorted(envmap.items())), shlex.join(map(str, args)), text[-3000:]))
            break
        else:
            sys.exit("[DeployManifests] FAIL: no free ports in 5 attempts")
        say("motiond with Deployment %s's ConfigMap and args: SERVING after %.1f s" % (name, time.monotonic() - t0))
        for service in sorted(probe_services):
            st = health(addr, service or None)
            check(st == "SERVING", "Deployment %s: health of probe service %r is %r, not SERVING" % (name, service, st))
        if envmap.get("MOTIOND_LOG_JSON") in ("true", "1"):
            first = text.strip().splitlines()[0] if text.strip() else ""
            try:
                check(json.loads(first).get("msg"), "Deployment %s: MOTIOND_LOG_JSON but the log is not JSON" % name)
            except ValueError:
                check(False, "Deployment %s: MOTIOND_LOG_JSON=%s but the log line %r is not JSON"
                      % (name, envmap["MOTIOND_LOG_JSON"], first))
        # The token the manifests mount is what ReloadModels asks for.
        r = subprocess.run([motionctl, "--addr", addr, "--deadline", "10", "reload"], capture_output=True, text=True)
        check(r.returncode == 6, "Deployment %s: reload without the token exited %d, not 6 (unauthenticated)" % (name, r.returncode))
        r = subprocess.run([motionctl, "--addr", addr, "--deadline", "10", "--token-file", token_file, "reload"],
                           capture_output=True, text=True)
        check(r.returncode == 0, "Deployment %s: reload with the token exited %d: %s" % (name, r.returncode, r.stderr))
        p.send_signal(signal.SIGTERM)
        check(p.wait(30) == 0, "Deployment %s: motiond did not exit 0 on SIGTERM" % name)
finally:
    stop_all()

if problems:
    for p in problems:
        print("[DeployManifests] FAIL: " + p, file=sys.stderr)
    sys.exit(1)
say("passed")
