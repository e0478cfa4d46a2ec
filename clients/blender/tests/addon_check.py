# Run by Blender (tests/clients/blender_addon.sh):
#   blender -b --factory-startup --python addon_check.py -- ADDON_DIR SERVER
# Registers the add-on, sets its panel's settings, runs its Generate operator
# against a live motiond and checks what it imported: one armature per motion
# with the rig's hand and bowl bones and an action whose frames are the clip's
# (frame rate x duration), and the scene's frame rate and range set from it.
# Then requests the chosen version's schema rules out, each refused by the
# operator itself (no Generate call) with an error naming the field and the
# choices or the range: a destination and a size for the version labelled
# "previous" (no scene inputs, no size label), a 0.3 m end table and a To X
# beyond the trained range for the served default; a version that does not
# serve is NOT_FOUND. Check version shows the served default's sizes and
# trained ranges in the panel. Then the served default with a destination and
# the bowl's size: it answers, the motions' bowl marker ends
# where asked (the placement puts its last sample there; the armatures keep it
# as motion_bowl_end) and the rig's bowl bone starts at the start (the origin)
# and ends in the direction asked. Not at the point asked: the rig is scaled to
# the character's height about the floor under the bowl's start
# (docs/character-rig.md) and the bowl follows the holding hand, so the bone
# ends near it, at a share of the way printed here (in place, the root would not
# travel at all).
import math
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

from motion_client import Client  # noqa: E402

with Client(server) as client:
    served = client.generator_info()
    previous = client.generator_info(version="previous")
generate_calls = []
real_generate = Client.generate


def counted_generate(self, *args, **kwargs):
    generate_calls.append(kwargs)
    return real_generate(self, *args, **kwargs)


Client.generate = counted_generate


def refusal(what, *expected):
    """Runs Generate expecting the add-on's own error, with each of `expected` in it and no Generate call."""
    calls = len(generate_calls)
    try:
        outcome = bpy.ops.motion.generate_carry()
    except RuntimeError as e:  # bpy.ops raises an operator's ERROR report
        outcome = str(e)
    check(isinstance(outcome, str) and all(x in outcome for x in expected),
          "%s: %s, expected an error with %s" % (what, outcome, expected))
    check(len(generate_calls) == calls, "%s: Generate was called" % what)
    print("blender: %s: %s" % (what, str(outcome).strip().splitlines()[-1]))


# The version labelled previous (10) knows neither the scene nor the size.
TO, HEIGHTS = (1.5, 0.8), (0.7, 0.9)  # where the bowl is to come to rest (lab x, y), the tables' heights
s.version, s.set_destination = "previous", True
s.to_x, s.to_y = TO
s.start_table_height, s.end_table_height = HEIGHTS
refusal("version %d with a destination" % previous["version"], "Set destination", "no scene inputs",
        "version %d (previous)" % previous["version"])
s.set_destination, s.size = False, "L"
refusal("version %d with size L" % previous["version"], "Size L", "no size label")
# The served default: a table and a destination outside its trained ranges.
s.version, s.set_destination, s.size, s.seed = "", True, "L", 11
s.end_table_height = 0.3
refusal("the served version with a 0.3 m end table", "End table 0.3 m", "[%g, %g]" % served["scene"][
    "end_table_height_m"], "version %d" % served["version"])
s.end_table_height, s.to_x = HEIGHTS[1], served["scene"]["bowl_end_x_m"][1] + 0.5
refusal("the served version with To X beyond its range", "To X", "[%g, %g]" % served["scene"]["bowl_end_x_m"])
s.to_x = TO[0]
s.version = "no-such-label"
refusal("a version that does not serve", "NOT_FOUND")
# Check version: the served default's sizes and ranges in the panel.
s.version = ""
check(bpy.ops.motion.check_version() == {"FINISHED"}, "Check version did not finish")
lines = motion_carry._checked.get((s.server, ""), [])
check(any(line.startswith("Size: S, M, L, XL") for line in lines), "Check version's lines: %s" % lines)
check("Start table: %g to %g m" % served["scene"]["start_table_height_m"] in lines,
      "Check version's lines: %s" % lines)
print("blender: Check version: %s" % " | ".join(lines))

# The served default: conditioned on the scene and the bowl's size, asked within its ranges.
before = set(bpy.data.objects)
check(bpy.ops.motion.generate_carry() == {"FINISHED"}, "the operator did not finish with a destination")
check(len(generate_calls) == 1, "%d Generate calls in all, expected 1 (with the destination)" % len(generate_calls))
placed = [o for o in bpy.data.objects if o.type == "ARMATURE" and o not in before]
check(len(placed) == 2, "%d armatures with the destination, expected 2" % len(placed))
asked_direction = math.atan2(TO[1], TO[0])
for a in placed:
    check(a.get("motion_version") == served["version"],
          "%s: version %s, expected %d" % (a.name, a.get("motion_version"), served["version"]))
    check("L to %g,%g" % TO in a.name, "%s: the name does not say what was asked" % a.name)
    end = a.get("motion_bowl_end")
    if end is None:
        check(False, "%s: no motion_bowl_end" % a.name)
        continue
    check(math.dist(end[:2], TO) < 0.1, "%s: the bowl marker ends at (%.3f, %.3f), asked %s" % (
        a.name, end[0], end[1], TO))
    action = a.animation_data.action if a.animation_data else None
    if not action or "bowl" not in a.pose.bones:
        check(False, "%s: no action or no bowl bone" % a.name)
        continue
    first, last = (int(round(f)) for f in action.frame_range)
    bpy.context.scene.frame_set(first)
    bowl_start = (a.matrix_world @ a.pose.bones["bowl"].head).copy()
    bpy.context.scene.frame_set(last)
    bowl_end = (a.matrix_world @ a.pose.bones["bowl"].head).copy()
    check(math.hypot(bowl_start.x, bowl_start.y) < 0.12, "%s: the bowl bone starts at (%.3f, %.3f), not at the "
          "origin" % (a.name, bowl_start.x, bowl_start.y))
    travel = bowl_end - bowl_start
    off_course = math.degrees(abs(math.remainder(math.atan2(travel.y, travel.x) - asked_direction, math.tau)))
    reach = math.hypot(travel.x, travel.y) / math.hypot(*TO)
    check(off_course < 10 and 0.3 < reach < 1.1, "%s: the bowl bone goes from (%.3f, %.3f) to (%.3f, %.3f), %.0f deg "
          "off the direction asked, %.2f of the way" % (a.name, bowl_start.x, bowl_start.y, bowl_end.x, bowl_end.y,
                                                        off_course, reach))
    print("blender: %s: version %d, bowl marker ends at (%.3f, %.3f) for %s; the bowl bone ends at (%.3f, %.3f), "
          "%.1f deg off the direction, %.2f of the way" % (a.name, a["motion_version"], end[0], end[1], TO, bowl_end.x,
                                                         bowl_end.y, off_course, reach))
motion_carry.unregister()
if failures:
    print("blender: FAIL\n  " + "\n  ".join(failures))
    sys.exit(1)
print("blender: the add-on generated and imported %d armatures, then %d with a destination" % (
    len(armatures), len(placed)))
