// gtest: the planner's and the node's parameter declarations (docs table, .cfg drift, robot.yaml's tree,
// errors that name the key).
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <hf_param_check/docs_table.h>
#include <hf_param_check/dynamic_params.h>

#include "hf_local_planner/LocalPlannerConfig.h"
#include "hf_local_planner/ros_adapters.h"

using namespace hf_local_planner;

namespace {
std::string splitError(const ParamMap& m) {
  PlannerParams p;
  NodeParams n;
  try {
    splitParams(m, "/local_planner", &p, &n);
  } catch (const ParamError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Params, DocsTableIsTheDeclarations) {
  const std::string md = hf_param_check::readFile(HF_DOCS_FILE);
  if (md.empty()) GTEST_SKIP() << HF_DOCS_FILE << " not found (installed package?)";
  std::vector<std::string> rows = plannerDeclarations().markdownRows("local_planner");
  for (const auto& r : nodeDeclarations().markdownRows("local_planner")) rows.push_back(r);
  // HF_WRITE_DOCS=1 rewrites the rows (then python3 docs/tools/merge_param_tables.py for docs/interfaces.md)
  if (std::getenv("HF_WRITE_DOCS")) std::ofstream(HF_DOCS_FILE) << hf_param_check::rewriteDocsRows(md, "local_planner", rows);
  EXPECT_EQ(hf_param_check::docsTableDiff(hf_param_check::readFile(HF_DOCS_FILE), "local_planner", rows), "")
      << "regenerate: HF_WRITE_DOCS=1 test_hf_local_planner_params";
}

TEST(Params, CfgIsTheLiveDeclarations) {
  const auto drift = hf_param_check::cfgDrift<PlannerParams, hf_local_planner::LocalPlannerConfig>(plannerDeclarations());
  EXPECT_EQ(drift, std::vector<std::string>{});
  EXPECT_TRUE(plannerDeclarations().isLive("w_clearance"));
  EXPECT_FALSE(plannerDeclarations().isLive("max_dec"));  // a live lower braking limit would outgrow the grid
}

TEST(Params, DefaultsAreTheStruct) {
  EXPECT_EQ(plannerDeclarations().differencesFromDefaults(PlannerParams{}), std::vector<std::string>{});
  EXPECT_EQ(nodeDeclarations().differencesFromDefaults(NodeParams{}), std::vector<std::string>{});
}

TEST(Params, RobotYamlTreeFeedsPlannerAndNode) {
  PlannerParams p;
  NodeParams n;
  splitParams({{"robot/limits/max_v", 1.2}, {"robot/footprint_radius", 0.35}, {"robot/base_frame", std::string("base")},
               {"robot/height", 1.3}, {"sensors/lidar/frame", std::string("livox")}, {"w_ttc", 0.3}, {"lidar_cell", 0.1}},
              "/local_planner", &p, &n);
  EXPECT_DOUBLE_EQ(p.limits.max_v, 1.2);
  EXPECT_DOUBLE_EQ(p.footprint_radius, 0.35);
  EXPECT_DOUBLE_EQ(p.w_ttc, 0.3);
  EXPECT_EQ(n.base_frame, "base");
  EXPECT_DOUBLE_EQ(n.lidar_body_height, 1.3);
  EXPECT_DOUBLE_EQ(n.lidar_cell, 0.1);
}

TEST(Params, ErrorsNameTheKey) {
  EXPECT_EQ(splitError({}), "");
  EXPECT_EQ(splitError({{"safety_margn", 0.3}}),
            "/local_planner: unknown parameter safety_margn (did you mean 'safety_margin'?)");
  EXPECT_NE(splitError({{"max_v", 1.0}, {"robot/limits/max_v", 1.0}}).find("given twice"), std::string::npos);
  EXPECT_EQ(splitError({{"max_v", -1.0}}), "/local_planner: max_v=-1.0 is invalid (must be in (0, 5])");
  EXPECT_EQ(splitError({{"lidar_min_z", 2.0}}), "/local_planner: lidar_min_z must be below lidar_max_z");
  EXPECT_EQ(splitError({{"samples_v", 2.5}}), "/local_planner: samples_v must be int, got double");
  EXPECT_EQ(splitError({{"horizon", 0.04}}), "/local_planner: control_period must be shorter than horizon");
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
