#!/usr/bin/env python3
"""Counts the issue-16 targets an evaluation meets.

Reads the JSON of `motion-lab eval generator --json` (one or more files) and
prints, per file, each target with its figure and whether it is met:
rigid groups at most 2 x real, toe sliding at most 1.5 x real, planted toes
within 2 cm of the real height, bowl-hand distance within 20 % of real,
strict impossible-motion rate under 1 %, weight and balance accuracy within
5 points of real, size-matched FID at most 2 x its floor, diversity within
10 % of the real training motions, multimodality within 15 % of real,
generated-to-train nearest-neighbour median at least real-unseen's.

An evaluation of a generator with scene inputs (it has "scene" and
"kinematic") is counted against the scene generator's targets instead: the
bowl's end error after the warp (held-out scenes: median at most 3 cm, p95
at most 8 cm; held-out grid: median at most 5 cm), the start-height error
median at most 2 cm, weight and balance accuracy within 5 points of the real
training people, the weight effect on tempo and on trunk flexion of the real
training people's sign and within 30 % of their size, the physics above
(rigid groups, sliding, toe height, strict rate), size-matched FID at most
2 x its floor in the recognizer's and the kinematic feature space,
diversity within 10 % and multimodality within 15 % of the real training
people, and the nearest-neighbour median against the augmented training set.
An evaluation with "stepping" also gets a check outside the count: whether
the generated feet travel with the body at least half as far as the real
training people's (kinematic_metrics.h's toe_over_pelvis).

  scripts/generator-targets.py docs/results/generator-cond-9-candidate-validation.json
"""
import json
import sys


def physics_targets(d):
    """(name, met, figure) for the rigid groups, sliding, toe height and strict rate."""
    r = d["real"]
    strict = d["strict"]
    t = []
    rigid = max(d[k] / r[k] for k in ["head_rigid_std_m", "shoulder_rigid_std_m", "waist_rigid_std_m"])
    t.append(("rigid", rigid <= 2, f"{rigid:.2f}x"))
    sliding = d["foot_sliding_mps"] / r["foot_sliding_mps"]
    t.append(("sliding", sliding <= 1.5, f"{sliding:.2f}x"))
    h = strict["planted_toe_height_m"]
    t.append(("toe height", abs(h - r["strict"]["planted_toe_height_m"]) <= 0.02, f"{h:.3f} m"))
    st = strict["impossible_rate"]
    t.append(("strict", st < 0.01, f"{st:.3f} (beyond reach {strict['overreach']:.3f}, hand through torso "
                                   f"{strict['hand_through_torso']:.3f}, bowl through body {strict['bowl_through_body']:.3f})"))
    return t


def targets(d):
    """(name, met, figure) for each target of evaluation d (a study-layout generator)."""
    r = d["real"]
    t = physics_targets(d)
    b = d["bowl_hand_distance_m"] / r["bowl_hand_distance_m"] - 1
    t.append(("bowl-hand", abs(b) <= 0.2, f"{b:+.1%}"))
    for factor in ["weight", "balance"]:
        g, real = d["accuracy_" + factor], r["accuracy_" + factor]
        t.append((factor, abs(g - real) <= 0.05, f"{g:.3f} vs {real:.3f} ({100 * (g - real):+.1f} points)"))
    t.append(fid_target("fid", d))
    t += spread_targets(d, d["real_train"]["diversity"], r["multimodality"])
    m = d["memorisation"]
    t.append(("nearest", m["generated_nn_median"] >= m["real_unseen_nn_median"],
              f"{m['generated_nn_median']:.2f} vs {m['real_unseen_nn_median']:.2f}"))
    return t


def fid_target(name, space):
    """The size-matched FID at most 2 x its floor."""
    ratio = space["fid_matched"] / space["fid_matched_floor"]
    return (name, ratio <= 2, f"{space['fid_matched']:.2f} / floor {space['fid_matched_floor']:.2f} = {ratio:.2f}x")


def spread_targets(d, real_diversity, real_multimodality):
    """Diversity within 10 % and multimodality within 15 % of the real figures given."""
    dv = d["diversity"] / real_diversity - 1
    mm = d["multimodality"] / real_multimodality - 1
    return [("diversity", abs(dv) <= 0.1, f"{d['diversity']:.2f} vs {real_diversity:.2f} ({dv:+.1%})"),
            ("multimodality", abs(mm) <= 0.15, f"{d['multimodality']:.2f} vs {real_multimodality:.2f} ({mm:+.1%})")]


def effect_target(name, effects, key):
    """Same sign as the real effect and within 30 % of its size. Each effect's standard error is
    shown beside it when the evaluation has one (key + "_se" in place of the unit's "_"), and a real
    effect within two of its errors of zero is marked: its sign is not known from those motions."""
    se_key = key.replace("_effect_", "_effect_se_")
    generated, real = effects["generated"][key], effects["real_train"][key]
    met = generated * real > 0 and abs(generated - real) <= 0.3 * abs(real)
    g_se, r_se = effects["generated"].get(se_key), effects["real_train"].get(se_key)
    if g_se is None or r_se is None:
        return (name, met, f"{generated:+.3f} vs {real:+.3f}")
    figure = f"{generated:+.3f} +/- {g_se:.3f} vs {real:+.3f} +/- {r_se:.3f}"
    if abs(real) < 2 * r_se:
        figure += " (real within 2 errors of 0)"
    return (name, met, figure)


def scene_targets(d):
    """(name, met, figure) for each target of evaluation d (a generator with scene inputs)."""
    sc = d["scene"]
    held, grid = sc["held_out"], sc["grid"]
    t = [("end median", held["end_error_median_m"] <= 0.03, f"{100 * held['end_error_median_m']:.1f} cm"),
         ("end p95", held["end_error_p95_m"] <= 0.08, f"{100 * held['end_error_p95_m']:.1f} cm"),
         ("grid median", grid["end_error_median_m"] <= 0.05, f"{100 * grid['end_error_median_m']:.1f} cm"),
         ("start height", held["start_height_error_median_m"] <= 0.02,
          f"{100 * held['start_height_error_median_m']:.1f} cm")]
    rt = d["real_train"]
    for factor in ["weight", "balance"]:
        g, real = d["accuracy_" + factor], rt["accuracy_" + factor]
        t.append((factor, abs(g - real) <= 0.05, f"{g:.3f} vs {real:.3f} ({100 * (g - real):+.1f} points)"))
    we = d["weight_effects"]
    t.append(effect_target("tempo effect", we, "tempo_effect_mps"))
    t.append(effect_target("flexion effect", we, "flexion_effect_deg"))
    t += physics_targets(d)
    t += [fid_target("fid", d), fid_target("kinematic fid", d["kinematic"])]
    t += spread_targets(d, rt["diversity"], rt["multimodality"])
    m = d["memorisation_augmented"]
    t.append(("nearest (augmented)", m["generated_nn_median"] >= m["real_unseen_nn_median"],
              f"{m['generated_nn_median']:.3f} vs {m['real_unseen_nn_median']:.3f}"))
    return t


def stepping_check(d):
    """(met, figure) for the stepping check, or None when the evaluation has no stepping figures."""
    st = d.get("stepping")
    if not st or st["generated"]["motions"] == 0 or st["real_train"]["motions"] == 0:
        return None
    g, real = st["generated"]["toe_over_pelvis"], st["real_train"]["toe_over_pelvis"]
    return (g >= 0.5 * real, f"toes travel {g:.2f} of the pelvis's, real {real:.2f} (at least half); "
                             f"legs p99 {st['generated']['leg_p99_m']:.2f} m, real {st['real_train']['leg_p99_m']:.2f} m")


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for path in sys.argv[1:]:
        d = json.load(open(path))
        t = scene_targets(d) if "scene" in d and "kinematic" in d else targets(d)
        print(f"{path}: {sum(ok for _, ok, _ in t)} of {len(t)} targets met")
        for name, ok, figure in t:
            print(f"  {'met   ' if ok else 'missed'} {name:20s} {figure}")
        check = stepping_check(d)
        if check:
            print(f"  check: {'met   ' if check[0] else 'missed'} {'stepping':13s} {check[1]}")


if __name__ == "__main__":
    main()
