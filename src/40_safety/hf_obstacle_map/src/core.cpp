// Skeleton: replaced by the package's real ROS-free core.
#include "hf_obstacle_map/core.h"
namespace hf_obstacle_map { const char* version() { return "0.1.0"; } }
