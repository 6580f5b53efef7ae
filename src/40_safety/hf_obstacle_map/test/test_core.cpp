#include <gtest/gtest.h>
#include <string>
#include "hf_obstacle_map/core.h"
TEST(Skeleton, Version) { EXPECT_EQ(std::string(hf_obstacle_map::version()), "0.1.0"); }
