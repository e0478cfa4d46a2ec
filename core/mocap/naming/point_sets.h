// The point sets a sequence may come in besides lab markers: the joint
// centres of body trackers, each with the object's centre BOWL.
//
//  - markers:        skin markers (the canonical 16, a lab's names through
//                    aliases, Vicon's Plug-in Gait full-body set as it comes;
//                    marker_mapping.h);
//  - kinect-v2:      the 25 joints of Kinect v2's JointType, in its order and
//                    with its names (SpineBase ... ThumbRight);
//  - mediapipe-pose: BlazePose's 33 world landmarks (nose ... right_foot_index).
//
// Positions are in the lab frame as for markers (metres, z up, a gap is NaN):
// a client turns its camera frame into it. A tracker sequence becomes the
// canonical 16 through virtual markers placed on its joints in a body frame
// (forward, left and up from the shoulders and the vertical): the head's
// four markers around the head's centre, C7 behind the base of the neck, the
// pelvis markers from the hip joint centres, the hands and toes on the hand
// and foot joints (canonical_from_joints). A frame whose joints give no body
// frame (a missing shoulder) has gaps where the frame is needed.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/mocap/naming/marker_mapping.h"
#include "core/mocap/trial.h"

namespace motion {

class TrackerRepair;

enum class PointSet { kMarkers, kKinectV2, kMediaPipePose };

// "markers", "kinect-v2", "mediapipe-pose" (and "" for markers); throws std::invalid_argument listing them.
PointSet parse_point_set(const std::string& name);
std::string to_string(PointSet set);

// The set's point names in its order, BOWL last; empty for markers (any names).
const std::vector<std::string>& point_set_names(PointSet set);

// The column of each of the set's points in a tracker trial's names (after `aliases` renamed the client's
// names onto the set's). Throws std::invalid_argument naming an unknown point, a point listed twice, a
// missing BOWL, or a missing joint the virtual markers need.
std::map<std::string, int> tracker_point_columns(const Trial& tracker, PointSet set, const MarkerAliases& aliases = {});

// A tracker trial (any subset of its set's names, in any order) as a trial on
// the canonical 16, its left/right swaps repaired first (tracker_repair.h).
// Throws std::invalid_argument as tracker_point_columns does, and
// TrackerJumpError for a joint that jumps more than 1 m and stays.
Trial canonical_from_joints(const Trial& tracker, PointSet set, const MarkerAliases& aliases = {});

// One chunk of a stream (the stream's point names), repaired by the stream's `repair` (made from its
// tracker_point_columns, whose columns it reuses), which carries over to the next chunk.
Trial canonical_from_joints(const Trial& chunk, PointSet set, TrackerRepair& repair);

}  // namespace motion
