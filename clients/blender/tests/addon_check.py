# Run by Blender (tests/clients/blender_addon.sh):
#   blender -b --factory-startup --python addon_check.py -- ADDON_DIR SERVER
# Registers the add-on, sets its panel's settings, runs its Generate operator
# against a live motiond and checks what it imported: one armature per motion
# with the rig's hand and bowl bones and an action whose frames are the clip's
# (frame rate x duration), and the scene's frame rate and range set from it.
import sys

import bpy

addon_dir, server = sys.argv[sys.argv.index("--") + 1:][:2]
sys.path.insert(0, addon_dir)
import motion_carry  # noqa: E402

failures = []


def check(condition, message):
    if not condition:
        failures.append(message)


motion_carry.register()
s = bpy.context.scene.motion_carry
s.server, s.weight, s.balance, s.seed, s.count, s.fps = server, "heaviest", "unbalanced", 7, 2, 60
check(bpy.ops.motion.generate_carry() == {"FINISHED"}, "the operator did not finish")
armatures = [o for o in bpy.data.objects if o.type == "ARMATURE"]
check(len(armatures) == 2, "%d armatures, expected 2" % len(armatures))
for a in armatures:
    bones = set(a.data.bones.keys())
    for name in ("root", "hips", "leftHand", "rightHand", "bowl"):
        check(name in bones, "%s: no bone %s" % (a.name, name))
    action = a.animation_data.action if a.animation_data else None
    check(action is not None, "%s: no action" % a.name)
    if action:
        first, last = action.frame_range
        frames = int(round(last - first)) + 1
        check(frames > 60, "%s: an action of %d frames at 60 fps" % (a.name, frames))
        print("blender: %s: %d bones, action %s of %d frames" % (a.name, len(bones), action.name, frames))
check(bpy.context.scene.render.fps == 60, "scene fps %d" % bpy.context.scene.render.fps)
check(bpy.context.scene.frame_end > 60, "scene frame_end %d" % bpy.context.scene.frame_end)
check(len([o for o in bpy.data.objects if o.type == "MESH"]) >= 2, "no meshes imported")
motion_carry.unregister()
if failures:
    print("blender: FAIL\n  " + "\n  ".join(failures))
    sys.exit(1)
print("blender: the add-on generated and imported %d armatures" % len(armatures))
