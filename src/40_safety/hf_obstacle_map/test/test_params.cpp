// obstacle_map_node's declarations: the docs table is their dump, the cores' defaults agree with them where
// the node does not deliberately differ, errors name the key.
#include <gtest/gtest.h>

#include <string>

#include <hf_param_check/docs_table.h>

#include "hf_obstacle_map/node_params.h"

using hf_obstacle_map::nodeDeclarations;
using hf_obstacle_map::NodeParams;

TEST(NodeParams, DocsTableIsTheDeclarations) {
  const std::string md = hf_param_check::readFile(HF_DOCS_FILE);
  if (md.empty()) GTEST_SKIP() << HF_DOCS_FILE << " not found (installed package?)";
  EXPECT_EQ(hf_param_check::docsTableDiff(md, "obstacle_map_node", nodeDeclarations().markdownRows("obstacle_map_node")),
            "");
}

TEST(NodeParams, CoreDefaultsAgreeExceptPeopleRadius) {
  // The node turns people decay on (the core's default keeps the plain OctoMap).
  EXPECT_EQ(nodeDeclarations().differencesFromDefaults(NodeParams{}), std::vector<std::string>{"people_radius"});
}

TEST(NodeParams, ErrorsNameTheKey) {
  auto error = [](const hf_param_check::ValueMap& m) -> std::string {
    try {
      nodeDeclarations().load(m, "/obstacle_map");
    } catch (const hf_param_check::ParamError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error({}), "");
  EXPECT_EQ(error({{"resolutoin", 0.1}}).rfind("/obstacle_map: unknown parameter(s): resolutoin (did you mean "
                                               "'resolution'?); known: ",
                                               0),
            0u);
  EXPECT_EQ(error({{"prob_hit", 0.4}}), "/obstacle_map: prob_hit=0.4 is invalid (must be in (0.5, 1))");
  EXPECT_EQ(error({{"prune_every", 0.5}}), "/obstacle_map: prune_every must be int, got double");
  EXPECT_EQ(error({{"ground_z", 2.0}}), "/obstacle_map: hf_obstacle_map filter: need finite ground_z < ceiling_z");
  EXPECT_EQ(error({{"clamp_min", 0.6}}),
            "/obstacle_map: hf_obstacle_map map: need 0 < clamp_min < occupancy_threshold < clamp_max < 1");
  EXPECT_EQ(error({{"odom_frame", std::string()}}), "/obstacle_map: odom_frame/base_frame empty");
}

TEST(NodeParams, BandsFollowTheFilter) {
  const NodeParams p = hf_obstacle_map::withDerivedBands(nodeDeclarations().load({{"ground_z", 0.1}}));
  EXPECT_DOUBLE_EQ(p.map.min_obstacle_z, 0.1 - p.map.resolution);
  EXPECT_DOUBLE_EQ(p.map.max_obstacle_z, p.filter.ceiling_z + p.map.resolution);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
