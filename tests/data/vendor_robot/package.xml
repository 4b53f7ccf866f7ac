<?xml version="1.0"?>
<!-- Marks this folder as the ROS-style package "vendor_robot" so that
     package://vendor_robot/... resolves under the package path <repo>/tests/data.
     Test data for motiongen only; nothing here is built. -->
<package format="2">
  <name>vendor_robot</name>
  <version>0.0.1</version>
  <description>Made-up vendor-style arm with gripper, used by motiongen's URDF loader tests.</description>
  <maintainer email="motiongen@example.invalid">motiongen</maintainer>
  <license>Same as motiongen</license>
</package>
