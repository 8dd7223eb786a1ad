<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>tread_ros</name>
  <version>0.1.0</version>
  <description>
    ROS 2 node of tread: classifies every beam of a tilted 2D lidar (SVDD boundaries per floor material, or the
    conventional baseline) and publishes the obstacle grid (nav_msgs/OccupancyGrid) and a labelled PointCloud2.
    All logic lives in tread's libraries, built from the repository this package is part of (doc/ros.md).
  </description>
  <maintainer email="tread@example.org">tread maintainers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>ament_cmake</buildtool_depend>

  <depend>rclcpp</depend>
  <depend>rclcpp_components</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>std_srvs</depend>

  <!-- tread's own libraries (built from source by this package's CMakeLists.txt) need these system packages.
       rosdep keys where rosdep has one; libsvm-dev, libcli11-dev, liblz4-dev and libzstd-dev come from apt
       (doc/ros.md lists the one apt-get line). The installed tread_node links the shared libraries among
       them, so they are needed at run time too (depend); Eigen is headers only. -->
  <build_depend>eigen</build_depend>
  <depend>yaml-cpp</depend>
  <depend>libceres-dev</depend>
  <depend>libopencv-dev</depend>
  <depend>sqlite3</depend>
  <depend>zlib</depend>
  <build_depend>pkg-config</build_depend>

  <!-- tread.launch.py: `ros2 launch` itself, and what the file imports. -->
  <exec_depend>ros2launch</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>ament_index_python</exec_depend>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
