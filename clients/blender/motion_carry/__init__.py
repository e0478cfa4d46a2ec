"""Motion carry: a Blender add-on that asks motiond for carries of a bowl and imports them.

A sidebar panel (View3D > Sidebar > Motion) with the server, the carry's labels, seed, count,
frame rate and character height; "Generate" calls motiond through the Python client
(motion_client, clients/python) for each motion's character animation as GLB and imports it
with Blender's glTF importer: an armature (the 23-bone rig with the `bowl` prop bone, a skinned
body and a bowl mesh) playing the motion as its action. Motions are placed side by side.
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


def import_glb(path):
    """Imports a GLB with Blender's glTF importer; returns the objects it added."""
    import numpy

    # Debian 12's Blender 3.4 glTF importer uses numpy.bool, which NumPy 1.24 removed.
    if "bool" not in numpy.__dict__:
        numpy.bool = bool
    before = set(bpy.data.objects)
    bpy.ops.import_scene.gltf(filepath=path)
    return [o for o in bpy.data.objects if o not in before]


class MOTION_OT_generate_carry(bpy.types.Operator):
    """Generate carries with motiond and import their character animations"""

    bl_idname = "motion.generate_carry"
    bl_label = "Generate"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        s = context.scene.motion_carry
        try:
            from motion_client import Client, MotionError
        except ImportError:
            self.report({"ERROR"}, "motion_client is not installed (pip install ./clients/python)")
            return {"CANCELLED"}
        animation = {"formats": ["glb"], "frame_rate_hz": s.fps, "body_height_m": s.height, "in_place": s.in_place}
        try:
            with Client(s.server) as client:
                generated = client.generate(weight=s.weight, balance=s.balance, seed=s.seed, count=s.count,
                                            animation=animation)
        except MotionError as e:
            self.report({"ERROR"}, "motiond: %s" % e)
            return {"CANCELLED"}
        context.scene.render.fps = s.fps
        last_frame = 1
        with tempfile.TemporaryDirectory() as folder:
            for i, clip in enumerate(generated.animations):
                path = os.path.join(folder, "carry-%d.glb" % i)
                with open(path, "wb") as f:
                    f.write(clip["glb"])
                for obj in import_glb(path):
                    if obj.parent is None:
                        obj.location.x += i * SPACING_M
                    if obj.type == "ARMATURE":
                        obj.name = "carry %s %s seed %d #%d" % (s.weight, s.balance, s.seed, i)
                        if obj.animation_data and obj.animation_data.action:
                            last_frame = max(last_frame, int(obj.animation_data.action.frame_range[1]))
        context.scene.frame_start = 1
        context.scene.frame_end = last_frame
        self.report({"INFO"}, "%d carries from %s version %d" % (len(generated.animations), generated.model_name,
                                                                generated.model_version))
        return {"FINISHED"}


class MOTION_PT_carry(bpy.types.Panel):
    bl_label = "Motion carry"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Motion"

    def draw(self, context):
        s = context.scene.motion_carry
        for name in ("server", "weight", "balance", "seed", "count", "fps", "height", "in_place"):
            self.layout.prop(s, name)
        self.layout.operator(MOTION_OT_generate_carry.bl_idname)


CLASSES = (MotionCarrySettings, MOTION_OT_generate_carry, MOTION_PT_carry)


def register():
    for c in CLASSES:
        bpy.utils.register_class(c)
    bpy.types.Scene.motion_carry = bpy.props.PointerProperty(type=MotionCarrySettings)


def unregister():
    del bpy.types.Scene.motion_carry
    for c in reversed(CLASSES):
        bpy.utils.unregister_class(c)
