# Run by Blender (character_exchange.sh):
#   blender -b --factory-startup --python character_import_check.py -- \
#       EXPECTED.json FILE.bvh FILE.glb [EXPECTED.json FILE.bvh FILE.glb ...]
# Imports each character animation's BVH with Blender's BVH importer and its
# glb with the glTF importer, and checks against EXPECTED.json
# (character_fixture.cpp): one armature with the 23 rig bones, each a bone
# of its own with the expected parent; the frame count and rate; the hand
# and bowl bones' heads within 1 cm of the rig's in the checked frames, the
# bowl within 35 cm of a holding hand bone (25 cm from its
# marker, which sits 8 cm beyond the wrist); and that every clip imports with the
# same rest pose (bone heads and tails equal across clips). Exits 1 on a failure.
#
# Axes: the files are Y up; both importers turn Y up into Blender's Z up,
# Blender (x, y, z) = file (X, -Z, Y), as the expected points are given.
import builtins
import json
import math
import sys

import bpy
import numpy

# Debian 12's Blender 3.4 glTF importer uses numpy.bool for meshes, an alias
# NumPy 1.24 (Debian 12's) removed: give it back while this script runs.
if "bool" not in numpy.__dict__:
    numpy.bool = bool

TOLERANCE_M = 0.01
HOLDING_M = 0.35
failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
    return condition


def distance(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))


def import_bvh(path):
    # Debian 12's Blender 3.4 BVH importer opens the file with mode 'rU',
    # which Python 3.11 refuses: drop the 'U' while it runs.
    real_open = builtins.open

    def open_without_u(file, mode="r", *args, **kwargs):
        return real_open(file, mode.replace("U", ""), *args, **kwargs)

    builtins.open = open_without_u
    try:
        bpy.ops.import_anim.bvh(filepath=path, axis_forward="-Z", axis_up="Y", global_scale=1.0,
                                update_scene_fps=True, update_scene_duration=True, frame_start=1)
    finally:
        builtins.open = real_open


def the_armature(kind):
    armatures = [o for o in bpy.data.objects if o.type == "ARMATURE"]
    if check(len(armatures) == 1, "%s: expected one armature, got %d" % (kind, len(armatures))):
        return armatures[0]
    return None


def check_bones(kind, arm, expected):
    bones = arm.data.bones
    names = sorted(b.name for b in bones)
    check(names == sorted(expected["bones"]), "%s: bones %s, expected %s" % (kind, names, sorted(expected["bones"])))
    for name, parent in expected["bones"].items():
        bone = bones.get(name)
        got = bone.parent.name if bone and bone.parent else ""
        check(bone is not None and got == parent, "%s: %s's parent is '%s', expected '%s'" % (kind, name, got, parent))


def rest_pose(arm):
    return {b.name: (tuple(b.head_local), tuple(b.tail_local)) for b in arm.data.bones}


def check_points(kind, arm, expected, frame_of):
    scene = bpy.context.scene
    worst = 0.0
    for i, frame in enumerate(expected["checked_frames"]):
        at = frame_of(frame)
        scene.frame_set(int(math.floor(at)), subframe=at - math.floor(at))
        heads = {}
        for bone, points in expected["points"].items():
            heads[bone] = arm.matrix_world @ arm.pose.bones[bone].head
            error = distance(heads[bone], points[i])
            worst = max(worst, error)
            check(error < TOLERANCE_M, "%s: frame %d %s off by %.1f mm" % (kind, frame, bone, error * 1000))
        for side, hand in enumerate(("leftHand", "rightHand")):
            if expected["holding"][i][side]:
                d = distance(heads["bowl"], heads[hand])
                check(d < HOLDING_M, "%s: frame %d the bowl is %.3f m from the holding %s" % (kind, frame, d, hand))
    return worst


def check_bvh(expected, path):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    import_bvh(path)
    arm = the_armature("BVH")
    if not arm:
        return None
    check_bones("BVH", arm, expected)
    scene = bpy.context.scene
    fps = scene.render.fps / scene.render.fps_base
    check(abs(fps - expected["frame_rate_hz"]) < 1e-3, "BVH: scene fps %.5f, expected %.5f" % (fps, expected["frame_rate_hz"]))
    first, last = arm.animation_data.action.frame_range
    frames = int(round(last - first)) + 1
    check(frames == expected["frames"], "BVH: keys on frames %g-%g, expected %d frames" % (first, last, expected["frames"]))
    worst = check_points("BVH", arm, expected, lambda f: scene.frame_start + f)
    print("blender BVH: %d bones, %d frames at %.4f fps, worst hand/bowl error %.3f mm"
          % (len(arm.data.bones), frames, fps, worst * 1000))
    return rest_pose(arm)


def check_glb(expected, path):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_scene.gltf(filepath=path)
    arm = the_armature("glb")
    if not arm:
        return None
    check_bones("glb", arm, expected)
    skinned = [o for o in bpy.data.objects if o.type == "MESH" and any(m.type == "ARMATURE" for m in o.modifiers)]
    check(len(skinned) == 1, "glb: expected one mesh skinned to the armature, got %d" % len(skinned))
    action = arm.animation_data.action if arm.animation_data else None
    if not check(action is not None, "glb: the armature is not animated"):
        return None
    scene = bpy.context.scene
    keys = [k.co[0] for k in action.fcurves[0].keyframe_points]
    check(len(keys) == expected["frames"], "glb: %d keys, expected %d" % (len(keys), expected["frames"]))
    frame_time = (keys[-1] - keys[0]) / (len(keys) - 1) / scene.render.fps
    check(abs(frame_time - 1 / expected["frame_rate_hz"]) < 1e-5,
          "glb: frame time %.7f s, expected %.7f s" % (frame_time, 1 / expected["frame_rate_hz"]))
    worst = check_points("glb", arm, expected, lambda f: keys[f])
    print("blender glb: %d bones, %d keys, frame time %.6f s, worst hand/bowl error %.3f mm"
          % (len(arm.data.bones), len(keys), frame_time, worst * 1000))
    return rest_pose(arm)


def same_rest(kind, a, b):
    if a is None or b is None:
        return
    worst = max(distance(a[n][e], b[n][e]) for n in a if n in b for e in (0, 1))
    check(set(a) == set(b) and worst < 1e-6, "%s: two clips import with different rest poses (%.2e m)" % (kind, worst))


def main():
    args = sys.argv[sys.argv.index("--") + 1:]
    rests = {"BVH": [], "glb": []}
    for i in range(0, len(args), 3):
        with open(args[i]) as f:
            expected = json.load(f)
        rests["BVH"].append(check_bvh(expected, args[i + 1]))
        rests["glb"].append(check_glb(expected, args[i + 2]))
    for kind, poses in rests.items():
        for other in poses[1:]:
            same_rest(kind, poses[0], other)
    print("blender: %d clip(s), rest pose shared across clips: %s" % (len(args) // 3, "yes" if not failures else "see failures"))
    for message in failures:
        print("FAIL: " + message, file=sys.stderr)
    sys.stdout.flush()
    sys.exit(1 if failures else 0)


try:
    main()
except SystemExit:
    raise
except BaseException as e:  # an exception in a --python script does not end Blender with an error
    import traceback

    traceback.print_exc()
    sys.exit(1)
