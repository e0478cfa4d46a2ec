# Run by Blender (blender_import.sh):
#   blender -b --factory-startup --python blender_import_check.py -- EXPECTED.json FILE.bvh FILE.glb
# Imports the BVH with Blender's BVH importer and the glb with its glTF
# importer, and checks against EXPECTED.json (export_fixture.cpp): the joint
# hierarchy, the frame count, the frame time (scene fps) and the head, hand
# and toe positions in the checked frames, within 2 cm. Exits 1 on a failure.
#
# Axes: the files are Y up (rig (X, Y, Z) = trial (x, z, -y)). Both importers
# turn Y up into Blender's Z up: Blender (x, y, z) = file (X, -Z, Y) (BVH
# importer: axis_forward='-Z', axis_up='Y', its defaults, given explicitly
# here; glTF importer: always). So Blender's world coordinates are the
# trial's, and the expected points are compared as they are.
import builtins
import json
import math
import sys

import bpy

TOLERANCE_M = 0.02
failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
    return condition


def distance(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))


def reset_scene():
    bpy.ops.wm.read_factory_settings(use_empty=True)


# Where each expected point is in the BVH armature: a joint's head, or the
# tail its end site gives the bone before it.
BVH_POINTS = {
    "head": ("head", "head"),
    "left_hand": ("left_elbow", "tail"),
    "right_hand": ("right_elbow", "tail"),
    "left_toe": ("left_ankle", "tail"),
    "right_toe": ("right_ankle", "tail"),
}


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


def check_bvh(expected, path):
    reset_scene()
    import_bvh(path)
    armatures = [o for o in bpy.data.objects if o.type == "ARMATURE"]
    if not check(len(armatures) == 1, "BVH: expected one armature, got %d" % len(armatures)):
        return
    arm = armatures[0]
    bones = arm.data.bones
    check(sorted(b.name for b in bones) == sorted(expected["joints"]),
          "BVH: bones %s, expected %s" % (sorted(b.name for b in bones), sorted(expected["joints"])))
    for name, parent in expected["joints"].items():
        bone = bones.get(name)
        got = bone.parent.name if bone and bone.parent else ""
        check(bone is not None and got == parent, "BVH: %s's parent is '%s', expected '%s'" % (name, got, parent))
    scene = bpy.context.scene
    fps = scene.render.fps / scene.render.fps_base
    check(abs(fps - expected["frame_rate_hz"]) < 1e-3, "BVH: scene fps %.5f, expected %.5f" % (fps, expected["frame_rate_hz"]))
    # One key per BVH frame on frames frame_start ... frame_start + frames - 1
    # (the importer's scene range ends one frame later, at frame_start + frames).
    first, last = arm.animation_data.action.frame_range
    frames = int(round(last - first)) + 1
    check(first == scene.frame_start and frames == expected["frames"],
          "BVH: keys on frames %g-%g, expected %d frames from %d" % (first, last, expected["frames"], scene.frame_start))
    curve = arm.animation_data.action.fcurves[0]
    check(len(curve.keyframe_points) == expected["frames"],
          "BVH: %d keyframes, expected %d" % (len(curve.keyframe_points), expected["frames"]))
    worst = 0.0
    for i, frame in enumerate(expected["checked_frames"]):
        scene.frame_set(scene.frame_start + frame)
        for point, (bone, end) in BVH_POINTS.items():
            pose_bone = arm.pose.bones[bone]
            got = arm.matrix_world @ (pose_bone.head if end == "head" else pose_bone.tail)
            error = distance(got, expected["points"][point][i])
            worst = max(worst, error)
            check(error < TOLERANCE_M, "BVH: frame %d %s off by %.1f mm" % (frame, point, error * 1000))
    print("blender BVH: %d bones, %d frames at %.4f fps, worst point error %.4f mm"
          % (len(bones), frames, fps, worst * 1000))


def check_glb(expected, path):
    reset_scene()
    scene = bpy.context.scene
    bpy.ops.import_scene.gltf(filepath=path)
    objects = bpy.data.objects
    parents = dict(expected["joints"], **expected["end_joints"])
    for name, parent in parents.items():
        obj = objects.get(name)
        got = obj.parent.name if obj and obj.parent else ""
        check(obj is not None and got == (parent or "skeleton"),
              "glb: %s's parent is '%s', expected '%s'" % (name, got, parent or "skeleton"))
    pelvis = objects.get("pelvis")
    if not check(pelvis and pelvis.animation_data and pelvis.animation_data.action, "glb: pelvis is not animated"):
        return
    # The glTF importer puts the key at time t on frame t * scene.render.fps.
    keys = pelvis.animation_data.action.fcurves[0].keyframe_points
    check(len(keys) == expected["frames"], "glb: %d keys, expected %d" % (len(keys), expected["frames"]))
    seconds = [k.co[0] / scene.render.fps for k in keys]
    frame_time = (seconds[-1] - seconds[0]) / (len(seconds) - 1)
    check(abs(frame_time - 1 / expected["frame_rate_hz"]) < 1e-6,
          "glb: frame time %.7f s, expected %.7f s" % (frame_time, 1 / expected["frame_rate_hz"]))
    worst = 0.0
    for i, frame in enumerate(expected["checked_frames"]):
        at = keys[frame].co[0]
        scene.frame_set(int(math.floor(at)), subframe=at - math.floor(at))
        for point in BVH_POINTS:
            error = distance(objects[point].matrix_world.translation, expected["points"][point][i])
            worst = max(worst, error)
            check(error < TOLERANCE_M, "glb: frame %d %s off by %.1f mm" % (frame, point, error * 1000))
    print("blender glb: %d nodes, %d keys, frame time %.6f s, worst point error %.4f mm"
          % (len(parents), len(keys), frame_time, worst * 1000))


def main():
    args = sys.argv[sys.argv.index("--") + 1:]
    expected_path, bvh_path, glb_path = args
    with open(expected_path) as f:
        expected = json.load(f)
    check_bvh(expected, bvh_path)
    check_glb(expected, glb_path)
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
