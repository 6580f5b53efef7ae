// The ROS-free parameter table: defaults, strict unknown keys, types, ranges, enums, lists, rules, live
// updates, the docs rows and their check against a markdown text.
#include <gtest/gtest.h>

#include <array>
#include <string>

#include "hf_param_check/declarations.h"
#include "hf_param_check/docs_table.h"

using hf_param_check::Declarations;
using hf_param_check::DoubleList;
using hf_param_check::ParamError;
using hf_param_check::Range;
using hf_param_check::Unsupported;
using hf_param_check::ValueMap;

namespace {

enum class Mode { Fast, Safe };
struct Limits {
  double max_v = 1.0;
};
struct Params {
  double gain = 1.0;
  int samples = 5;
  bool enabled = true;
  std::string frame = "odom";
  Mode mode = Mode::Safe;
  std::array<double, 3> xyz{{0.0, 0.0, 0.0}};
  double decel = 0.0;
  Limits limits;
};

const Declarations<Params>& decl() {
  static const Declarations<Params> d = [] {
    Declarations<Params> t("test_node");
    t.add("gain", &Params::gain, 1.5, 0.0, 4.0, "1/s, a gain").live();
    t.add("samples", &Params::samples, 21, 1, 201, "samples per window");
    t.add("enabled", &Params::enabled, true, "switch");
    t.add("frame", &Params::frame, std::string("odom"), "frame | of things");
    t.add("mode", &Params::mode, "safe", {{"fast", Mode::Fast}, {"safe", Mode::Safe}}, "mode");
    t.add("xyz", &Params::xyz, {{0.2, 0.0, 0.9}}, Range::any(), "m, mount");
    t.add("decel", &Params::decel, 0, Range::offOrClosed(0.5, 20.0), "m/s^2");
    t.add("max_v", &Params::limits, &Limits::max_v, 1.6, Range::positive(), "m/s");
    t.check([](const Params& p) { return p.gain <= p.limits.max_v * 3 ? "" : "gain must be <= 3 max_v"; });
    return t;
  }();
  return d;
}

std::string errorOf(const ValueMap& m) {
  try {
    decl().load(m, "/node");
  } catch (const ParamError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Declarations, DefaultsAreTheDeclaredOnes) {
  const Params p = decl().load({});
  EXPECT_DOUBLE_EQ(p.gain, 1.5);
  EXPECT_EQ(p.samples, 21);
  EXPECT_EQ(p.mode, Mode::Safe);
  EXPECT_DOUBLE_EQ(p.xyz[2], 0.9);
  EXPECT_DOUBLE_EQ(p.limits.max_v, 1.6);
  const auto diff = decl().differencesFromDefaults(Params{});
  EXPECT_EQ(diff, (std::vector<std::string>{"gain", "samples", "xyz", "max_v"}));
}

TEST(Declarations, LoadsValuesIntAsDouble) {
  const Params p = decl().load({{"gain", 2}, {"samples", 7}, {"mode", std::string("fast")},
                                {"xyz", DoubleList{1, 2, 3}}, {"decel", 0.5}, {"max_v", 2.0}});
  EXPECT_DOUBLE_EQ(p.gain, 2.0);
  EXPECT_EQ(p.samples, 7);
  EXPECT_EQ(p.mode, Mode::Fast);
  EXPECT_DOUBLE_EQ(p.xyz[1], 2.0);
  EXPECT_DOUBLE_EQ(p.decel, 0.5);
  EXPECT_DOUBLE_EQ(p.limits.max_v, 2.0);
}

TEST(Declarations, UnknownKeyNamesTheClosest) {
  const std::string e = errorOf({{"gian", 1.0}, {"zzzzzzzzzzzzzzzz", 1}});
  EXPECT_NE(e.find("/node: unknown parameter(s): gian (did you mean 'gain'?), zzzzzzzzzzzzzzzz;"), std::string::npos)
      << e;
  EXPECT_NE(e.find("known: decel enabled frame gain"), std::string::npos) << e;
}

TEST(Declarations, TypeAndRangeErrorsNameTheKey) {
  EXPECT_EQ(errorOf({{"samples", 2.5}}), "/node: samples must be int, got double");
  EXPECT_EQ(errorOf({{"enabled", 1}}), "/node: enabled must be bool, got int");
  EXPECT_EQ(errorOf({{"gain", 5.0}}), "/node: gain=5.0 is invalid (must be in [0, 4])");
  EXPECT_EQ(errorOf({{"max_v", 0.0}}), "/node: max_v=0.0 is invalid (must be finite and > 0)");
  EXPECT_EQ(errorOf({{"max_v", std::nan("")}}), "/node: max_v=nan is invalid (must be finite and > 0)");
  EXPECT_EQ(errorOf({{"decel", 0.2}}), "/node: decel=0.2 is invalid (must be 0 (off) or in [0.5, 20])");
  EXPECT_EQ(errorOf({{"mode", std::string("slow")}}), "/node: mode=slow is invalid (must be one of 'fast' 'safe')");
  EXPECT_EQ(errorOf({{"xyz", DoubleList{1, 2}}}),
            "/node: xyz=[1.0, 2.0] is invalid (must be a list of 3 numbers, got 2)");
  EXPECT_EQ(errorOf({{"frame", Unsupported{"struct (a namespace)"}}}),
            "/node: frame must be string, got struct (a namespace)");
  EXPECT_EQ(errorOf({{"gain", 4.0}, {"max_v", 1.0}}), "/node: gain must be <= 3 max_v");
}

TEST(Declarations, OwnerPrefixWithoutNamespace) {
  try {
    decl().load({{"gain", -1.0}});
    FAIL();
  } catch (const ParamError& e) {
    EXPECT_EQ(std::string(e.what()), "test_node: gain=-1.0 is invalid (must be in [0, 4])");
  }
}

TEST(Declarations, LiveUpdatesAllOrNothing) {
  const Params p = decl().load({});
  const Params q = decl().update(p, {{"gain", 3.0}, {"samples", 21}});  // samples unchanged: allowed
  EXPECT_DOUBLE_EQ(q.gain, 3.0);
  EXPECT_THROW(decl().update(p, {{"gain", 3.0}, {"samples", 5}}), ParamError);  // not live
  EXPECT_THROW(decl().update(p, {{"gain", 9.0}}), ParamError);
  EXPECT_TRUE(decl().isLive("gain"));
  EXPECT_FALSE(decl().isLive("samples"));
}

TEST(Declarations, DuplicateNameIsAProgrammingError) {
  Declarations<Params> d;
  d.add("gain", &Params::gain, 1.0, Range::any(), "");
  EXPECT_THROW(d.add("gain", &Params::gain, 1.0, Range::any(), ""), std::logic_error);
}

TEST(Declarations, MarkdownRowsAndDocsCheck) {
  const auto rows = decl().markdownRows("test_node");
  ASSERT_EQ(rows.size(), 8u);
  EXPECT_EQ(rows[0], "| test_node | `gain` | double | `1.5` | 1/s, a gain (must be in [0, 4]); live |");
  EXPECT_EQ(rows[3], "| test_node | `frame` | string | `odom` | frame \\| of things |");
  EXPECT_EQ(rows[5], "| test_node | `xyz` | double[3] | `[0.2, 0.0, 0.9]` | m, mount (must be a list of 3 numbers) |");
  std::string md = "# doc\n\n| node | parameter | type | default | meaning |\n|---|---|---|---|---|\n";
  for (const auto& r : rows) md += r + "\n";
  md += "\ntext\n";
  EXPECT_EQ(hf_param_check::docsTableDiff(md, "test_node", rows), "");
  std::string stale = md;
  stale.replace(stale.find("`1.5`"), 5, "`1.0`");
  EXPECT_NE(hf_param_check::docsTableDiff(stale, "test_node", rows).find("docs row"), std::string::npos);
  auto fewer = rows;
  fewer.pop_back();
  EXPECT_NE(hf_param_check::docsTableDiff(md, "test_node", fewer).find("undeclared row"), std::string::npos);
  const std::string rewritten = hf_param_check::rewriteDocsRows(stale, "test_node", rows);
  EXPECT_EQ(rewritten, md);
  EXPECT_EQ(hf_param_check::rewriteDocsRows("no table\n", "test_node", rows), "");
  EXPECT_NE(decl().yaml().find("frame: 'odom'  # frame | of things\n"), std::string::npos);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
