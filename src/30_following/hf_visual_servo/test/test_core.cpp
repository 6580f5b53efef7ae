#include <gtest/gtest.h>
#include <string>
#include "hf_visual_servo/core.h"
TEST(Skeleton, Version) { EXPECT_EQ(std::string(hf_visual_servo::version()), "0.1.0"); }
