#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "hf_param_check/closest_key.h"

using hf_param_check::closestKey;
using hf_param_check::editDistance;

TEST(EditDistance, Basics) {
  EXPECT_EQ(editDistance("", ""), 0u);
  EXPECT_EQ(editDistance("abc", ""), 3u);
  EXPECT_EQ(editDistance("kitten", "sitting"), 3u);
  EXPECT_EQ(editDistance("gain_v", "gain_v"), 0u);
}

TEST(ClosestKey, TyposFoundNonsenseNot) {
  const std::vector<std::string> known = {"gain_v", "gain_omega", "max_v", "safety_margin"};
  EXPECT_EQ(closestKey("gian_v", known), "gain_v");
  EXPECT_EQ(closestKey("safety_margn", known), "safety_margin");
  EXPECT_EQ(closestKey("completely_unrelated_name", known), "");
  const std::set<std::string> as_set(known.begin(), known.end());  // any container of strings
  EXPECT_EQ(closestKey("max_w", as_set), "max_v");
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
