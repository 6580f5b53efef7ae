#include "hf_visual_servo/params.h"

#include <stdexcept>

namespace hf_visual_servo {

using hf_param_check::Range;

const hf_param_check::Declarations<ServoParams>& servoDeclarations() {
  static const hf_param_check::Declarations<ServoParams> table = [] {
    hf_param_check::Declarations<ServoParams> d("hf_visual_servo");
    using P = ServoParams;
    d.add("gain_v", &P::gain_v, 1.5, Range::openClosed(0, 10), "1/s, forward gain on the law's v").live();
    d.add("gain_omega", &P::gain_omega, 2.0, Range::openClosed(0, 10), "1/s, rotation gain on the law's ω").live();
    d.add("desired_height_fraction", &P::desired_height_fraction, 0.70, Range::openClosed(0, 1.5),
          "wanted box height / image height, equidistant fisheye (≈ 1.2 m for 1.75 m)")
        .live();
    d.add("desired_height_fraction_pinhole", &P::desired_height_fraction_pinhole, 0.85, Range::openClosed(0, 1.5),
          "same for a pinhole camera (rgbd; ≈ 1.9 m)")
        .live();
    d.add("desired_bearing", &P::desired_bearing, 0.0, Range::open(-1.5, 1.5),
          "rad, wanted bearing of the box centre (+ = right)")
        .live();
    d.add("person_height", &P::person_height, 1.75, Range::positive(),
          "m, range estimate in the interaction matrix only");
    d.add("max_v", &P::max_v, 1.5, Range::openClosed(0, 5), "m/s forward limit").live();
    d.add("max_reverse", &P::max_reverse, 0.25, 0.0, 2.0, "m/s backward limit").live();
    d.add("max_omega", &P::max_omega, 1.8, Range::openClosed(0, 5), "rad/s").live();
    d.add("deadband_bearing", &P::deadband_bearing, 0.02, 0.0, 0.5, "rad").live();
    d.add("deadband_height", &P::deadband_height, 0.03, 0.0, 0.5, "on `log(α/α*)`, absolute").live();
    d.add("turn_slowdown_angle", &P::turn_slowdown_angle, 1.2, 0.0, 3.2,
          "rad; forward v × `max(0, 1 − abs(β err)/this)` (0 = off)")
        .live();
    d.add("min_box_height_px", &P::min_box_height_px, 4.0, Range::nonNegative(), "px; smaller boxes are rejected");
    d.add("camera_xyz", &P::camera_xyz, {{0.20, 0.0, 0.90}}, Range::any(),
          "m, camera body position on base_link (fallback when tf has no mount)");
    d.add("camera_rpy", &P::camera_rpy, {{0.0, 0.0, 0.0}}, Range::any(),
          "rad, camera body orientation (the optical rotation is added)");
    d.check([](const ServoParams& p) {
      try {
        p.validate();
      } catch (const std::invalid_argument& e) {
        return std::string(e.what());
      }
      return std::string();
    });
    return d;
  }();
  return table;
}

const hf_param_check::Declarations<NodeParams>& nodeDeclarations() {
  static const hf_param_check::Declarations<NodeParams> table = [] {
    hf_param_check::Declarations<NodeParams> d("hf_visual_servo");
    d.add("base_frame", &NodeParams::base_frame, "base_link", "robot frame of the command and the camera mount");
    d.add("tf_timeout", &NodeParams::tf_timeout, 0.05, Range::nonNegative(),
          "s to wait for the camera mount transform (once per camera)");
    d.add("max_target_age", &NodeParams::max_target_age, 0.5, Range::nonNegative(),
          "s; older `tracking/target` messages are ignored (0 = off)");
    d.include(&NodeParams::servo, servoDeclarations());
    d.check([](const NodeParams& p) { return p.base_frame.empty() ? "base_frame must not be empty" : ""; });
    return d;
  }();
  return table;
}

}  // namespace hf_visual_servo
