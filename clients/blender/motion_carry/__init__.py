"""Motion carry: a Blender add-on that asks motiond for carries of a bowl and imports them.

A sidebar panel (View3D > Sidebar > Motion) with the server, the carry's labels (weight, balance and the
bowl's size, for a generator conditioned on it), seed, count, frame rate, character height, the
generator version (a label such as "previous" or a number; empty: the one served by default) and an
optional destination: with "Set destination" on, the bowl starts at the origin (the person facing +X)
and comes to rest at (To X, To Y) in metres, lifted from a table of the start height and put down on
one of the end height (a version conditioned on the scene only: version 10, "previous", refuses them).
"Generate" calls motiond through the Python client (motion_client, clients/python) for each motion's
character animation as GLB and imports it with Blender's glTF importer: an armature (the 23-bone rig
with the `bowl` prop bone, a skinned body and a bowl mesh) playing the motion as its action, named with
what was asked. Motions are placed side by side, or all where asked with a destination. Each armature
keeps the request and the generated bowl marker's first and last positions (scene metres) as custom
properties motion_request, motion_model, motion_version, motion_bowl_start and motion_bowl_end.
Before generating, the operator reads the chosen version's schema (motion_client's generator_info: its
size values and the trained ranges of its scene inputs) and refuses, naming the field and the choices or
the range, a size the version does not know, a destination for a version without scene inputs and a
destination or table height outside its trained range; motiond judges the rest. "Check version" shows
that schema in the panel and as an INFO report.
"""
import os
import tempfile

import bpy

bl_info = {
    "name": "Motion carry",
    "author": "motion",
    "version": (1, 0, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Sidebar > Motion",
    "description": "Generate carries of a bowl with motiond and import them as animated armatures",
    "category": "Animation",
}

SPACING_M = 1.6


class MotionCarrySettings(bpy.types.PropertyGroup):
    server: bpy.props.StringProperty(name="Server", default="127.0.0.1:50051", description="motiond's gRPC HOST:PORT")
    weight: bpy.props.EnumProperty(name="Weight", items=[(w, w, "") for w in ("heavy", "heavier", "heaviest")])
    balance: bpy.props.EnumProperty(name="Balance", items=[(b, b, "") for b in ("balanced", "unbalanced")])
    seed: bpy.props.IntProperty(name="Seed", default=42, min=0)
    count: bpy.props.IntProperty(name="Count", default=1, min=1, max=16)
    fps: bpy.props.IntProperty(name="Frame rate", default=30, min=24, max=240)
    height: bpy.props.FloatProperty(name="Height (m)", default=1.75, min=1.45, max=2.05)
    in_place: bpy.props.BoolProperty(name="In place", default=False, description="The root stays at the origin")
    version: bpy.props.StringProperty(
        name="Version", default="",
        description="The generator version: a label (e.g. previous) or a number; empty: the served default")
    size: bpy.props.EnumProperty(
        name="Size", default="default",
        items=[("default", "default", "Leave the size out: the version's default (a version without a size "
                                      "label accepts only this)")]
        + [(z, z, "The bowl's size %s, for a version with it (Check version lists them)" % z)
           for z in ("S", "M", "L", "XL")])
    set_destination: bpy.props.BoolProperty(
        name="Set destination", default=False,
        description="Start the bowl at the origin and bring it to rest at To X, To Y between tables of these "
                    "heights (a generator conditioned on the scene only)")
    to_x: bpy.props.FloatProperty(name="To X (m)", default=1.5, description="Where the bowl comes to rest, x")
    to_y: bpy.props.FloatProperty(name="To Y (m)", default=0.0, description="Where the bowl comes to rest, y")
    start_table_height: bpy.props.FloatProperty(
        name="Start table (m)", default=0.75, min=0.0, max=3.0,
        description="The table the bowl is lifted from (within the version's trained range: Check version)")
    end_table_height: bpy.props.FloatProperty(
        name="End table (m)", default=0.75, min=0.0, max=3.0,
        description="The table the bowl is put down on (within the version's trained range: Check version)")


def import_glb(path):
    """Imports a GLB with Blender's glTF importer; returns the objects it added."""
    import numpy

    # Debian 12's Blender 3.4 glTF importer uses numpy.bool, which NumPy 1.24 removed.
    if "bool" not in numpy.__dict__:
        numpy.bool = bool
    before = set(bpy.data.objects)
    bpy.ops.import_scene.gltf(filepath=path)
    return [o for o in bpy.data.objects if o not in before]


def request_of(s):
    """The panel's settings as motion_client.Client.generate's arguments (without the animation); lengths
    to 0.1 mm, as the panel shows them."""
    kwargs = {"weight": s.weight, "balance": s.balance, "seed": s.seed, "count": s.count}
    version = s.version.strip()
    if version:
        kwargs["version"] = int(version) if version.isdigit() else version
    if s.size != "default":
        kwargs["size"] = s.size
    if s.set_destination:
        kwargs["to"] = (round(s.to_x, 4), round(s.to_y, 4))
        kwargs["heights"] = (round(s.start_table_height, 4), round(s.end_table_height, 4))
    return kwargs


def asked_beyond_the_labels(kwargs):
    """The size, version and destination asked, for the armatures' names: "L to 1.5,0.8 h 0.7/0.9", "previous"."""
    words = []
    if "size" in kwargs:
        words.append(kwargs["size"])
    if "version" in kwargs:
        words.append(kwargs["version"] if isinstance(kwargs["version"], str) else "v%d" % kwargs["version"])
    if "to" in kwargs:
        words.append("to %g,%g h %g/%g" % (kwargs["to"] + kwargs["heights"]))
    return " ".join(words)


# The panel's destination fields, the request's values and the scene inputs they are checked against
# (the bowl starts at the origin facing +X, so To X, To Y are the end's distance ahead and left).
SCENE_FIELDS = (("To X", "to", 0, "bowl_end_x_m"), ("To Y", "to", 1, "bowl_end_y_m"),
                ("Start table", "heights", 0, "start_table_height_m"),
                ("End table", "heights", 1, "end_table_height_m"))

# Check version's lines per (server, version text), shown in the panel while those are chosen.
_checked = {}


def version_schema(client, version):
    """The default generator's entry with the schema of the version asked (None: the default version;
    motion_client's generator_version), from one ListModels call, or None when the server lists no
    version schemas (then Generate alone judges the request). Raises NotFound for a version that does
    not serve, ValueError for a malformed one."""
    from motion_client import generator_version

    entry = client.generator_info()
    if not entry.get("version_schemas"):
        return None
    return generator_version(entry, version)


def version_name(info):
    """'generator-cond version 10 (previous)': the generator, version number and its labels."""
    labels = sorted(label for label, number in info["version_labels"].items() if number == info["version"])
    return "%s version %d%s" % (info["name"], info["version"], " (%s)" % ", ".join(labels) if labels else "")


def size_refusal(kwargs, info):
    """Why the version does not take the size asked, or None."""
    if "size" not in kwargs:
        return None
    size = info["labels"].get("size")
    if size is None:
        return "Size %s: %s has no size label (choose default)" % (kwargs["size"], version_name(info))
    if kwargs["size"] not in size["values"]:
        return "Size %s: %s takes %s or default" % (kwargs["size"], version_name(info), ", ".join(size["values"]))
    return None


def scene_refusals(kwargs, info):
    """Why the version does not take the destination asked: no scene inputs, or each field outside the
    input's trained range."""
    if "to" not in kwargs:
        return []
    scene = info["scene"]
    if not scene:
        return ["Set destination: %s has no scene inputs (turn it off or choose a version trained on the "
                "scene)" % version_name(info)]
    refusals = []
    for field, key, i, name in SCENE_FIELDS:
        value = kwargs[key][i]
        if name not in scene:
            refusals.append("%s: %s has no scene input %s" % (field, version_name(info), name))
        elif not scene[name][0] <= value <= scene[name][1]:
            refusals.append("%s %g m is outside %s's trained range [%g, %g] m" % (
                (field, value, version_name(info)) + tuple(scene[name])))
    return refusals


def refusals_of(kwargs, info):
    """Everything in the request the version's schema rules out, as messages naming the field."""
    return [r for r in [size_refusal(kwargs, info)] + scene_refusals(kwargs, info) if r]


def schema_lines(info):
    """The version's sizes and trained ranges as the panel shows them."""
    size = info["labels"].get("size")
    lines = [version_name(info),
             "Size: %s (default %s)" % (", ".join(size["values"]), size["default"] or "none") if size
             else "Size: default only (no size label)"]
    if not info["scene"]:
        return lines + ["Destination: none (no scene inputs)"]
    for field, _, _, name in SCENE_FIELDS:
        lines.append("%s: %g to %g m" % ((field,) + tuple(info["scene"][name])) if name in info["scene"]
                     else "%s: not an input" % field)
    return lines


def remember(s, info):
    """Keeps the version's schema lines for the panel, for the server and version now chosen."""
    _checked[(s.server, s.version.strip())] = schema_lines(info)


def import_generated(context, s, kwargs, generated):
    """Imports each generated motion's GLB as an armature named and tagged with the request; sets the
    scene's frame rate and range from the clips."""
    from motion_client import CANONICAL_MARKERS

    context.scene.render.fps = s.fps
    last_frame = 1
    extra = asked_beyond_the_labels(kwargs)
    asked = ", ".join("%s=%r" % item for item in kwargs.items())
    bowl = CANONICAL_MARKERS.index("BOWL")
    with tempfile.TemporaryDirectory() as folder:
        for i, clip in enumerate(generated.animations):
            path = os.path.join(folder, "carry-%d.glb" % i)
            with open(path, "wb") as f:
                f.write(clip["glb"])
            # Side by side, unless they were asked to go somewhere: then each is where it was put.
            offset = 0.0 if s.set_destination else i * SPACING_M
            for obj in import_glb(path):
                if obj.parent is None:
                    obj.location.x += offset
                if obj.type == "ARMATURE":
                    # Blender keeps 63 bytes of a name (the request is kept whole in motion_request):
                    # "carry " when it fits.
                    name = " ".join(w for w in (s.weight, s.balance, "seed %d #%d" % (s.seed, i), extra) if w)
                    obj.name = "carry " + name if len(name) <= 57 else name
                    obj["motion_request"] = asked
                    obj["motion_model"] = generated.model_name
                    obj["motion_version"] = generated.model_version
                    marker = generated.motions[i, :generated.frames[i], bowl] + (offset, 0.0, 0.0)
                    obj["motion_bowl_start"] = [float(v) for v in marker[0]]
                    obj["motion_bowl_end"] = [float(v) for v in marker[-1]]
                    if obj.animation_data and obj.animation_data.action:
                        last_frame = max(last_frame, int(obj.animation_data.action.frame_range[1]))
    context.scene.frame_start = 1
    context.scene.frame_end = last_frame


def motion_client_or_report(operator):
    """The motion_client module, or None after reporting that it is not installed."""
    try:
        import motion_client
    except ImportError:
        operator.report({"ERROR"}, "motion_client is not installed (pip install ./clients/python)")
        return None
    return motion_client


class MOTION_OT_generate_carry(bpy.types.Operator):
    """Generate carries with motiond and import their character animations"""

    bl_idname = "motion.generate_carry"
    bl_label = "Generate"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        s = context.scene.motion_carry
        mc = motion_client_or_report(self)
        if mc is None:
            return {"CANCELLED"}
        animation = {"formats": ["glb"], "frame_rate_hz": s.fps, "body_height_m": s.height, "in_place": s.in_place}
        kwargs = request_of(s)
        try:
            with mc.Client(s.server) as client:
                info = version_schema(client, kwargs.get("version"))
                refusals = refusals_of(kwargs, info) if info else []
                if info:
                    remember(s, info)
                if refusals:
                    self.report({"ERROR"}, "; ".join(refusals))
                    return {"CANCELLED"}
                generated = client.generate(animation=animation, **kwargs)
        except mc.MotionError as e:
            self.report({"ERROR"}, "motiond: %s" % e)
            return {"CANCELLED"}
        except ValueError as e:  # e.g. version 0
            self.report({"ERROR"}, str(e))
            return {"CANCELLED"}
        import_generated(context, s, kwargs, generated)
        self.report({"INFO"}, "%d carries from %s version %d" % (len(generated.animations), generated.model_name,
                                                                generated.model_version))
        return {"FINISHED"}


class MOTION_OT_check_version(bpy.types.Operator):
    """Show the chosen generator version's sizes and trained destination and table height ranges"""

    bl_idname = "motion.check_version"
    bl_label = "Check version"

    def execute(self, context):
        s = context.scene.motion_carry
        mc = motion_client_or_report(self)
        if mc is None:
            return {"CANCELLED"}
        version = request_of(s).get("version")
        try:
            with mc.Client(s.server) as client:
                info = version_schema(client, version)
        except mc.MotionError as e:
            self.report({"ERROR"}, "motiond: %s" % e)
            return {"CANCELLED"}
        except ValueError as e:
            self.report({"ERROR"}, str(e))
            return {"CANCELLED"}
        if info is None:
            self.report({"INFO"}, "motiond does not describe its versions: Generate asks it directly")
            return {"FINISHED"}
        remember(s, info)
        self.report({"INFO"}, "; ".join(schema_lines(info)))
        return {"FINISHED"}


class MOTION_PT_carry(bpy.types.Panel):
    bl_label = "Motion carry"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Motion"

    def draw(self, context):
        s = context.scene.motion_carry
        for name in ("server", "version"):
            self.layout.prop(s, name)
        self.layout.operator(MOTION_OT_check_version.bl_idname)
        lines = _checked.get((s.server, s.version.strip()))
        if lines:
            box = self.layout.box()
            for line in lines:
                box.label(text=line)
        for name in ("weight", "balance", "size", "seed", "count", "fps", "height", "in_place", "set_destination"):
            self.layout.prop(s, name)
        destination = self.layout.column()
        destination.enabled = s.set_destination
        for name in ("to_x", "to_y", "start_table_height", "end_table_height"):
            destination.prop(s, name)
        self.layout.operator(MOTION_OT_generate_carry.bl_idname)


CLASSES = (MotionCarrySettings, MOTION_OT_generate_carry, MOTION_OT_check_version, MOTION_PT_carry)


def register():
    for c in CLASSES:
        bpy.utils.register_class(c)
    bpy.types.Scene.motion_carry = bpy.props.PointerProperty(type=MotionCarrySettings)


def unregister():
    del bpy.types.Scene.motion_carry
    for c in reversed(CLASSES):
        bpy.utils.unregister_class(c)
