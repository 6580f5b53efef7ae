// Axis-aligned image boxes (header-only, ROS-free): the C++ home of IoU. Python: hf_common's geometry module.
#pragma once

#include <algorithm>

namespace hf_geometry {

// Top-left corner (x, y) and size in pixels.
struct Box {
  double x = 0, y = 0, width = 0, height = 0;
  double area() const { return std::max(0.0, width) * std::max(0.0, height); }
};

// Intersection over union; 0 when either box is empty.
inline double iou(const Box& a, const Box& b) {
  const double iw = std::min(a.x + a.width, b.x + b.width) - std::max(a.x, b.x);
  const double ih = std::min(a.y + a.height, b.y + b.height) - std::max(a.y, b.y);
  if (iw <= 0 || ih <= 0) return 0.0;
  const double inter = iw * ih, uni = a.area() + b.area() - inter;
  return uni > 0 ? inter / uni : 0.0;
}

}  // namespace hf_geometry
