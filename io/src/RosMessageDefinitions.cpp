#include "tread/io/RosMessageDefinitions.hpp"

#include <initializer_list>

namespace tread {
namespace {

constexpr const char* kHeader = "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n";
constexpr const char* kTime = "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n";

/// The main definition, then each dependency after the ros2msg separator line.
std::string joined(std::initializer_list<const char*> parts) {
  const std::string rule(80, '=');
  std::string out;
  for (const char* p : parts) {
    if (!out.empty()) out += rule + "\n";
    out += p;
  }
  return out;
}

}  // namespace

const std::string& occupancyGridDefinition() {
  static const std::string text = joined({
      "std_msgs/Header header\nMapMetaData info\nint8[] data\n",
      kHeader,
      kTime,
      "MSG: nav_msgs/MapMetaData\nbuiltin_interfaces/Time map_load_time\nfloat32 resolution\nuint32 width\n"
      "uint32 height\ngeometry_msgs/Pose origin\n",
      "MSG: geometry_msgs/Pose\nPoint position\nQuaternion orientation\n",
      "MSG: geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z\n",
      "MSG: geometry_msgs/Quaternion\nfloat64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n",
  });
  return text;
}

const std::string& pointCloud2Definition() {
  static const std::string text = joined({
      "std_msgs/Header header\nuint32 height\nuint32 width\nPointField[] fields\nbool is_bigendian\n"
      "uint32 point_step\nuint32 row_step\nuint8[] data\nbool is_dense\n",
      kHeader,
      kTime,
      "MSG: sensor_msgs/PointField\nuint8 INT8 = 1\nuint8 UINT8 = 2\nuint8 INT16 = 3\nuint8 UINT16 = 4\n"
      "uint8 INT32 = 5\nuint8 UINT32 = 6\nuint8 FLOAT32 = 7\nuint8 FLOAT64 = 8\nstring name\nuint32 offset\n"
      "uint8 datatype\nuint32 count\n",
  });
  return text;
}

}  // namespace tread
