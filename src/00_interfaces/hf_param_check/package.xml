<?xml version="1.0"?>
<package format="2">
  <name>hf_param_check</name>
  <version>0.1.0</version>
  <description>The one C++ parameter mechanism of the hf nodes (header-only): typed declarations bound to a
    parameter struct (default, range, doc), strict loading with "did you mean" errors, the docs table and the
    dynamic_reconfigure subset from the same declarations; thin adapters for a ROS private namespace and a
    dynamic_reconfigure server; shared CMake helpers (CFG_EXTRAS).</description>
  <maintainer email="dev@example.com">hf developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>dynamic_reconfigure</depend>
  <test_depend>rosunit</test_depend>
</package>
