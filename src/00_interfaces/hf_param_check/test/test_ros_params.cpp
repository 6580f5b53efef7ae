// The ROS adapter without a master: XmlRpc values (as a private namespace holds them) -> the table.
#include <gtest/gtest.h>

#include <string>

#include "hf_param_check/ros_params.h"

using hf_param_check::Declarations;
using hf_param_check::DoubleList;
using hf_param_check::Range;

namespace {
struct Params {
  double gain = 1.0;
  int n = 1;
  std::array<double, 3> xyz{{0, 0, 0}};
};
}  // namespace

TEST(RosParams, XmlRpcStructToValues) {
  XmlRpc::XmlRpcValue s;
  s["gain"] = 2;  // an int where a double is declared
  s["n"] = 3;
  s["xyz"][0] = 1.0;
  s["xyz"][1] = 2;
  s["xyz"][2] = 3.5;
  s["nested"]["a"] = 1;
  const auto m = hf_param_check::fromXmlRpcStruct(s);
  EXPECT_EQ(std::get<int>(m.at("gain")), 2);
  EXPECT_EQ(std::get<DoubleList>(m.at("xyz")), (DoubleList{1.0, 2.0, 3.5}));
  EXPECT_EQ(hf_param_check::typeOf(m.at("nested")), "struct (a namespace)");

  Declarations<Params> d;
  d.add("gain", &Params::gain, 1.0, Range::any(), "");
  d.add("n", &Params::n, 1, Range::closed(0, 5), "");
  d.add("xyz", &Params::xyz, {{0, 0, 0}}, Range::any(), "");
  try {
    d.load(m, "/servo");
    FAIL();
  } catch (const hf_param_check::ParamError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/servo: unknown parameter(s): nested;", 0), 0u) << e.what();
  }
  auto ok = m;
  ok.erase("nested");
  const Params p = d.load(ok, "/servo");
  EXPECT_DOUBLE_EQ(p.gain, 2.0);
  EXPECT_DOUBLE_EQ(p.xyz[2], 3.5);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
