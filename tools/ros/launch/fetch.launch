<!-- predikcs_node in place of the authors' KCS_Controller on a Fetch (docs/ros.md).
     ROS_PACKAGE_PATH=build/ros roslaunch predikcs_ros fetch.launch [sim:=true] -->
<launch>
  <arg name="sim" default="false"/>
  <arg name="preset" default="predikcs_on_robot"/>
  <node name="KCS_Controller" pkg="predikcs_ros" type="predikcs_node" output="screen" required="true">
    <rosparam command="load" file="$(find predikcs_ros)/launch/fetch_predikcs.yaml"/>
    <param name="preset" value="$(arg preset)"/>
    <param name="publish_period" value="0.01"/>
    <param name="publish_recording" value="true"/>
    <remap from="joint_commands" to="/arm_controller/joint_velocity/joint_commands" unless="$(arg sim)"/>
  </node>
  <node if="$(arg sim)" name="arm_sim" pkg="predikcs_ros" type="pks_ros_arm_sim" output="screen"/>
</launch>
