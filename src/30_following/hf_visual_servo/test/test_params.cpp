// servo_node's declarations: the docs table is their dump, cfg/ServoGains.cfg offers exactly the live ones
// (names, types, defaults, ranges), the core's defaults are the declared ones.
#include <gtest/gtest.h>

#include <hf_param_check/docs_table.h>
#include <hf_param_check/dynamic_params.h>
#include <hf_visual_servo/ServoGainsConfig.h>

#include "hf_visual_servo/params.h"

using hf_visual_servo::nodeDeclarations;

TEST(NodeParams, DocsTableIsTheDeclarations) {
  const std::string md = hf_param_check::readFile(HF_DOCS_FILE);
  if (md.empty()) GTEST_SKIP() << HF_DOCS_FILE << " not found (installed package?)";
  EXPECT_EQ(hf_param_check::docsTableDiff(md, "servo_node", nodeDeclarations().markdownRows("servo_node")), "");
}

TEST(NodeParams, CfgOffersExactlyTheLiveDeclarations) {
  const auto drift = hf_param_check::cfgDrift<hf_visual_servo::NodeParams, hf_visual_servo::ServoGainsConfig>(
      nodeDeclarations());
  std::string all;
  for (const auto& d : drift) all += d + "\n";
  EXPECT_TRUE(drift.empty()) << all;
}

TEST(NodeParams, CfgDriftIsDetected) {
  // The same .cfg against a table whose gain_v default and range differ: the check must notice.
  hf_param_check::Declarations<hf_visual_servo::ServoParams> changed;
  changed.add("gain_v", &hf_visual_servo::ServoParams::gain_v, 1.0, 0.0, 8.0, "").live();
  const auto drift = hf_param_check::cfgDrift<hf_visual_servo::ServoParams, hf_visual_servo::ServoGainsConfig>(changed);
  bool default_seen = false, max_seen = false, missing_seen = false;
  for (const auto& d : drift) {
    default_seen = default_seen || d == "gain_v: .cfg default 1.5, declared 1.0";
    max_seen = max_seen || d == "gain_v: .cfg max 10, declared 8";
    missing_seen = missing_seen || d == "max_v: in the .cfg but not declared";
  }
  EXPECT_TRUE(default_seen && max_seen && missing_seen);
}

TEST(NodeParams, CoreDefaultsAreTheDeclaredOnes) {
  EXPECT_TRUE(nodeDeclarations().differencesFromDefaults(hf_visual_servo::NodeParams{}).empty());
}

TEST(NodeParams, LiveUpdateThroughTheConfig) {
  const auto& d = nodeDeclarations();
  const auto p = d.load({});
  auto config = hf_param_check::mapToConfig(hf_visual_servo::ServoGainsConfig::__getDefault__(), d.toMap(p));
  config.gain_v = 2.5;
  const auto q = d.update(p, hf_param_check::configToMap(config));
  EXPECT_DOUBLE_EQ(q.servo.gain_v, 2.5);
  config.gain_v = 0.0;  // the cfg's slider allows 0, the declaration (> 0) does not
  EXPECT_THROW(d.update(p, hf_param_check::configToMap(config)), hf_param_check::ParamError);
  const auto back = hf_param_check::configToMap(hf_param_check::mapToConfig(config, d.toMap(p)));
  EXPECT_DOUBLE_EQ(std::get<double>(back.at("gain_v")), 1.5);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
