"""motion_client.Client: motiond over gRPC from Python (numpy in, numpy out)."""
import os

import grpc
import numpy as np

from motion_client._proto import motion_pb2 as pb
from motion_client._proto import motion_pb2_grpc as pb_grpc
from motion_client.errors import NotFound, from_rpc_error
from motion_client.vicon_csv import read_vicon_csv

CANONICAL_MARKERS = ("LFHD", "RFHD", "LBHD", "RBHD", "C7", "LSHO", "RSHO", "LASI", "RASI", "LPSI", "RPSI",
                     "LHND", "RHND", "LTOE", "RTOE", "BOWL")
_FORMATS = ("skeleton", "bvh", "glb")  # AnimationFormat values ANIMATION_FORMAT_<NAME>


class Generated:
    """Generated motions: `motions` (count, frames, 16, 3) float32 metres, z up (NaN-padded to the longest
    when an output rate gives motions different lengths), `frames` per motion, `frame_rate_hz` per motion,
    `durations_s`, the model's name and version, and `animations` (one dict per motion: 'glb' bytes,
    'bvh' text, 'skeleton' the SkeletonAnimation message, for the formats asked)."""

    def __init__(self, response):
        sequences = list(response.sequences)
        self.frames = [s.frames for s in sequences]
        self.frame_rate_hz = [s.frame_rate_hz for s in sequences]
        self.durations_s = list(response.durations_s)
        self.model_name = response.model_name
        self.model_version = response.model_version
        longest = max(self.frames) if self.frames else 0
        self.motions = np.full((len(sequences), longest, len(CANONICAL_MARKERS), 3), np.nan, dtype=np.float32)
        for i, s in enumerate(sequences):
            self.motions[i, :s.frames] = np.asarray(s.positions, dtype=np.float32).reshape(s.frames, -1, 3)
        self.animations = []
        for a in getattr(response, "animations", []):
            entry = {}
            if a.HasField("skeleton"):
                entry["skeleton"] = a.skeleton
            if a.bvh:
                entry["bvh"] = a.bvh
            if a.glb:
                entry["glb"] = bytes(a.glb)
            self.animations.append(entry)


def _task_results(results):
    return {r.task: {"label": r.label, "probabilities": dict(zip(r.classes, r.probabilities)),
                     "model": r.model_name, "version": r.model_version} for r in results}


def _event(e):
    kind = e.WhichOneof("event")
    if kind == "carry_started":
        return {"kind": "started", "carry": e.carry_started.carry_index, "start_s": e.carry_started.start_s}
    if kind == "estimate":
        m = e.estimate
        return {"kind": "estimate", "carry": m.carry_index, "start_s": m.start_s, "seen_s": m.seen_s,
                "results": _task_results(m.results)}
    m = e.carry_finished
    return {"kind": "finished", "carry": m.carry_index, "start_s": m.start_s, "end_s": m.end_s,
            "results": _task_results(m.results), "error": m.error,
            "classified_from_s": m.classified_from_s, "classified_to_s": m.classified_to_s}


def _generator_schema(s):
    """{"labels": {name: {"values", "default"}}, "scene": {input: (low, high)}} of a ModelInfo or a
    GeneratorVersionSchema."""
    return {"labels": {l.name: {"values": list(l.values), "default": l.default_value} for l in s.labels},
            "scene": {r.name: (r.min, r.max) for r in s.scene_inputs}}


def _model(m):
    entry = {"name": m.name, "kind": m.kind, "version": m.version, "versions": list(m.versions),
             "state": pb.ModelState.Name(m.state), "error": m.error, "serving_versions": list(m.serving_versions),
             "version_labels": dict(m.version_labels)}
    if m.kind == "generator":
        entry.update(_generator_schema(m))
        entry["default"] = m.default_generator
        entry["version_schemas"] = {s.version: _generator_schema(s) for s in m.version_schemas}
    return entry


def _model_version(request, version):
    """Sets request.version from an int (a version number) or a str (a label); None leaves it unset."""
    if version is None:
        return
    if isinstance(version, bool) or not isinstance(version, (int, str)):
        raise ValueError("version must be a version number (int) or a label (str), got %r" % (version,))
    if isinstance(version, str):
        if not version:
            raise ValueError("version label is empty (None for the default version)")
        request.version.label = version
    else:
        if version < 1:
            raise ValueError("version number must be >= 1, got %d" % version)
        request.version.number = version


def generator_version(entry, version):
    """A generator's entry of Client.models() with "version", "labels" and "scene" those of the version
    asked for (None: the entry as it is, the default version's; an int: a version number; a str: a
    label). Raises NotFound when the entry serves no such version, ValueError for a malformed one."""
    if version is None:
        return entry
    request = pb.GenerateRequest()
    _model_version(request, version)  # the same checks as generate's
    number = entry["version_labels"].get(version) if isinstance(version, str) else version
    if number not in entry["version_schemas"]:
        raise NotFound(grpc.StatusCode.NOT_FOUND, "generator %s serves no version %r" % (entry["name"], version))
    return dict(entry, version=number, **entry["version_schemas"][number])


def _capture_file(path, file_format):
    """A Sequence holding a capture file's bytes (the server reads it)."""
    with open(path, "rb") as f:
        content = f.read()
    return pb.Sequence(id=os.path.basename(str(path)), file=pb.CaptureFile(format=file_format, content=content))


def _sequence(positions, rate_hz, names=None, sequence_id=""):
    p = np.asarray(positions, dtype=np.float32)
    if p.ndim != 3 or p.shape[2] != 3:
        raise ValueError("positions must be (frames, markers, 3), got shape %s" % (p.shape,))
    if names is None and p.shape[1] != len(CANONICAL_MARKERS):
        raise ValueError("%d markers without marker_names (only the canonical 16 may go unnamed)" % p.shape[1])
    s = pb.Sequence(frame_rate_hz=float(rate_hz), frames=p.shape[0], id=sequence_id)
    if names is not None:
        s.marker_names.extend(names)
    s.positions.extend(p.reshape(-1).tolist())
    return s


class Client:
    """A connection to motiond. `addr` is HOST:PORT of its gRPC port; `token` is sent as
    'authorization: Bearer <token>' (needed for reload and version changes when the server has one);
    `timeout` is each call's deadline in seconds. Every refusal raises a motion_client.MotionError
    subclass (InvalidArgument, NotFound, Unauthenticated, ResourceExhausted, Unavailable, ...)."""

    def __init__(self, addr="127.0.0.1:50051", token=None, timeout=60.0, max_message_bytes=64 << 20):
        options = [("grpc.max_send_message_length", max_message_bytes),
                   ("grpc.max_receive_message_length", max_message_bytes)]
        self._channel = grpc.insecure_channel(addr, options=options)
        self._stub = pb_grpc.MotionServiceStub(self._channel)
        self._metadata = (("authorization", "Bearer " + token),) if token else ()
        self._timeout = timeout

    def close(self):
        self._channel.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _call(self, method, request):
        try:
            return method(request, timeout=self._timeout, metadata=self._metadata)
        except grpc.RpcError as e:
            raise from_rpc_error(e) from None

    def health(self):
        """True when the server is SERVING (a model is loaded)."""
        check = self._channel.unary_unary("/grpc.health.v1.Health/Check", request_serializer=lambda _: b"",
                                          response_deserializer=lambda b: b)
        try:
            answer = check(None, timeout=self._timeout)
        except grpc.RpcError as e:
            raise from_rpc_error(e) from None
        return answer == b"\x08\x01"  # HealthCheckResponse{status: SERVING}

    def models(self):
        """The models as dicts: name, kind, version (the default), versions, state, error; serving_versions,
        version_labels ({label: version}); generators also labels ({name: {"values": [...], "default": value
        or ""}}) and scene ({input: (low, high)}, the trained ranges of a generator conditioned on the scene),
        both of the default version, and version_schemas ({version: {"labels", "scene"}}) for every serving
        version, the labelled ones too, and default (True for the one a Generate without a model name
        reaches)."""
        response = self._call(self._stub.ListModels, pb.ListModelsRequest())
        return [_model(m) for m in response.models]

    def generator_info(self, model="", version=None):
        """One generator's entry of models() (see there), with "version", "labels" and "scene" those of the
        version asked for: None the default one, an int a version number, a str a label. model "": the
        one Generate answers with by default (the entry whose "default" the server sets). Raises NotFound
        when there is no such generator or it serves no such version."""
        generators = [m for m in self.models() if m["kind"] == "generator"]
        if model:
            found = [m for m in generators if m["name"] == model]
        else:
            found = [m for m in generators if m["default"]]
        if not found:
            raise NotFound(grpc.StatusCode.NOT_FOUND, "no generator %r" % model if model else "no serving generator")
        return generator_version(found[0], version)

    def reload(self):
        """Rescans the server's model repository (needs the token when the server has one)."""
        response = self._call(self._stub.ReloadModels, pb.ReloadModelsRequest())
        return [{"name": m.name, "version": m.version, "previous_version": m.previous_version, "ok": m.ok,
                 "error": m.error} for m in response.models]

    def classify(self, array_or_path, tasks=None, frame_rate_hz=None, marker_names=None, marker_aliases=None):
        """Classifies trials: a path to a Vicon CSV (read here) or a C3D file (sent as it is, read by the
        server), an array (frames, markers, 3) in metres (with
        frame_rate_hz; marker_names unless the 16 are in canonical order), or a list of those. Returns one
        dict per trial: {task: {"label", "probabilities": {class: p}, "model", "version"}}."""
        items = array_or_path if isinstance(array_or_path, list) else [array_or_path]
        request = pb.ClassifyRequest(tasks=list(tasks or []))
        for name, lab in (marker_aliases or {}).items():
            request.marker_aliases[name] = lab
        for i, item in enumerate(items):
            if isinstance(item, (str, os.PathLike)) and str(item).lower().endswith(".c3d"):
                request.sequences.append(_capture_file(item, "c3d"))
            elif isinstance(item, (str, os.PathLike)):
                positions, rate, names = read_vicon_csv(item)
                request.sequences.append(_sequence(positions, rate, names, os.path.basename(str(item))))
            else:
                if frame_rate_hz is None:
                    raise ValueError("frame_rate_hz is needed with an array")
                request.sequences.append(_sequence(item, frame_rate_hz, marker_names, "sequence %d" % i))
        response = self._call(self._stub.Classify, request)
        return [_task_results(r.results) for r in response.results]

    def generate(self, weight, balance, seed=0, count=1, frame_rate_hz=0.0, animation=None, model="",
                 truncation=None, bowl_start=None, facing_rad=None, to=None, heights=None, size=None, version=None):
        """Generates `count` motions of a carry (weight: heavy | heavier | heaviest, balance: balanced |
        unbalanced; size: S | M | L | XL, the bowl's, for a generator conditioned on it); the same seed
        gives the same motions. frame_rate_hz 0 keeps the native 32 frames.
        version: None (the generator's default version), a version number (int) or a label (str, e.g.
        "previous"), as models() lists them; one that does not serve is NotFound.
        animation: None, or a dict {"formats": ["glb", "bvh", "skeleton"], "frame_rate_hz": 30,
        "in_place": False, "body_height_m": 1.75} for a character animation of each motion.
        Placement (lab coordinates, metres): bowl_start (x, y), facing_rad; for a generator conditioned
        on the scene, to (the bowl's end x, y) and heights (start and end table heights)."""
        request = pb.GenerateRequest(seed=seed, count=count, output_frame_rate_hz=frame_rate_hz, model=model)
        _model_version(request, version)
        if bowl_start is not None or facing_rad is not None or to is not None or heights is not None:
            p = request.placement
            p.bowl_start_x_m, p.bowl_start_y_m = bowl_start if bowl_start is not None else (0.0, 0.0)
            p.facing_rad = facing_rad or 0.0
            if to is not None:
                p.bowl_end_x_m, p.bowl_end_y_m = to
            if heights is not None:
                p.start_table_height_m, p.end_table_height_m = heights
        request.labels["weight"] = weight
        request.labels["balance"] = balance
        if size is not None:
            request.labels["size"] = size
        if truncation is not None:
            request.truncation = truncation
        if animation:
            a = request.animation
            for f in animation.get("formats", ["glb"]):
                if f not in _FORMATS:
                    raise ValueError("animation format %r is not one of %s" % (f, ", ".join(_FORMATS)))
                a.formats.append(pb.AnimationFormat.Value("ANIMATION_FORMAT_" + f.upper()))
            if "frame_rate_hz" in animation:
                a.frame_rate_hz = animation["frame_rate_hz"]
            if "body_height_m" in animation:
                a.body_height_m = animation["body_height_m"]
            a.root_motion = pb.ROOT_MOTION_IN_PLACE if animation.get("in_place") else pb.ROOT_MOTION_WORLD
        return Generated(self._call(self._stub.Generate, request))

    def stream(self, frames_iterable, frame_rate_hz, marker_names=None, tasks=None, estimate_interval_s=0.0):
        """Classifies carries as frames arrive: `frames_iterable` yields chunks (n, markers, 3) or single
        frames (markers, 3) in metres. Yields events as dicts: {"kind": "started" | "estimate" | "finished",
        "carry", "start_s", ...} with "results" as classify() gives them. Ends when the iterable does."""

        def requests():
            first = True
            for chunk in frames_iterable:
                c = np.asarray(chunk, dtype=np.float32)
                if c.ndim == 2:
                    c = c[np.newaxis]
                r = pb.ClassifyStreamRequest()
                if first:
                    r.sequence.CopyFrom(_sequence(c, frame_rate_hz, marker_names))
                    r.tasks.extend(tasks or [])
                    r.estimate_interval_s = estimate_interval_s
                    first = False
                else:
                    r.sequence.frames = c.shape[0]
                    r.sequence.positions.extend(c.reshape(-1).tolist())
                yield r

        try:
            for event in self._stub.ClassifyStream(requests(), metadata=self._metadata):
                yield _event(event)
        except grpc.RpcError as e:
            raise from_rpc_error(e) from None
