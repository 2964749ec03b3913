<?xml version="1.0"?>
<!-- Only so that roslaunch finds predikcs_node with ROS_PACKAGE_PATH=build/ros (docs/ros.md);
     the node is built with plain CMake, not catkin. -->
<package format="2">
  <name>predikcs_ros</name>
  <version>0.2.0</version>
  <description>predikcs_node: PrediKCS/PrediKCT twist teleoperation through the predikcs C ABI</description>
  <maintainer email="predikcs@example.invalid">predikcs</maintainer>
  <license>see the predikcs repository</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>std_msgs</depend>
  <depend>diagnostic_msgs</depend>
</package>
