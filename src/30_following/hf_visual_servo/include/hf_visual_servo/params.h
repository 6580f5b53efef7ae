// The servo's parameters, declared once (hf_param_check): servoDeclarations() for the core (ServoParams: the
// Python module's dict and the node use it), nodeDeclarations() for servo_node (its own keys + the core's).
// The live ones (gains, targets, dead-bands, limits) are offered through dynamic_reconfigure
// (cfg/ServoGains.cfg; a gtest checks the .cfg against these declarations). ROS-free.
#pragma once

#include <string>

#include <hf_param_check/declarations.h>

#include "hf_visual_servo/visual_servo.h"

namespace hf_visual_servo {

const hf_param_check::Declarations<ServoParams>& servoDeclarations();

struct NodeParams {
  std::string base_frame = "base_link";
  double tf_timeout = 0.05;      // s
  double max_target_age = 0.5;   // s (0 = off)
  ServoParams servo;
};
const hf_param_check::Declarations<NodeParams>& nodeDeclarations();

}  // namespace hf_visual_servo
