<?xml version="1.0"?>
<package format="2">
  <name>hf_param_check</name>
  <version>0.1.0</version>
  <description>Header-only C++ helper shared by the C++ nodes' strict parameter checks: the closest known key
    to a misspelled one (edit distance), for "did you mean" errors.</description>
  <maintainer email="dev@example.com">hf developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <test_depend>rosunit</test_depend>
</package>
