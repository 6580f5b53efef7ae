// Skeleton: replaced by the package's real ROS-free core.
#include "hf_local_planner/core.h"
namespace hf_local_planner { const char* version() { return "0.1.0"; } }
