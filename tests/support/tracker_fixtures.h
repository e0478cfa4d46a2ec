// Tracker recordings for tests: the joint centres a body tracker would report
// on a marker trial's stick figure (centres between its markers).
#pragma once

#include "core/mocap/trial.h"

namespace motion::testing_support {

// Kinect v2's 25 joints (in JointType order) and BOWL from a trial on the
// canonical 16; joints the markers do not place (elbows, knees, thumbs) are gaps.
Trial kinect_joints_from_markers(const Trial& markers);

// BlazePose's 33 landmarks and BOWL the same way: ears either side of the head
// centre, shoulders, hips, the hand's wrist, index and pinky at the hand marker,
// the foot index at the toe; the other landmarks are gaps.
Trial mediapipe_landmarks_from_markers(const Trial& markers);

}  // namespace motion::testing_support
