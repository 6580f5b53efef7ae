// Skeleton: replaced by the package's real ROS-free core.
#include "hf_visual_servo/core.h"
namespace hf_visual_servo { const char* version() { return "0.1.0"; } }
