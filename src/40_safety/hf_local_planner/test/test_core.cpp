#include <gtest/gtest.h>
#include <string>
#include "hf_local_planner/core.h"
TEST(Skeleton, Version) { EXPECT_EQ(std::string(hf_local_planner::version()), "0.1.0"); }
