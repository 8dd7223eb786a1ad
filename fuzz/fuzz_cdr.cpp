// Harness: the CDR decoders of every message type io decodes (io/RosMessages.hpp); the first input byte picks
// the type, the rest is the payload (encapsulation header included).
// Promise: decode returns a message or BadInput ("CDR payload ..."), never an exception or a read past the
// payload; a decoded message re-encodes to bytes that decode again and re-encode to the same bytes; Imu and
// Odometry messages convert to the core's samples (io/MessageConversion.hpp).
#include <cstring>

#include "FuzzSupport.hpp"

namespace {

using namespace tread;

template <typename T>
void roundTrip(const Expected<T>& m, Expected<T> (*decode)(std::span<const uint8_t>),
               std::vector<uint8_t> (*encode)(const T&), const char* type) {
  if (!m) {
    if (m.status().code() != StatusCode::BadInput)
      fuzz::fail(std::string(type) + ": " + m.status().message());
    return;
  }
  const std::vector<uint8_t> once = encode(*m);
  const auto again = decode(once);
  if (!again)
    fuzz::fail(std::string(type) + ": its own encoding does not decode: " + again.status().message());
  if (encode(*again) != once) fuzz::fail(std::string(type) + ": encode(decode(encode(m))) != encode(m)");
}

std::vector<uint8_t> encodeInt32Ref(const int32_t& v) {
  return encodeInt32(v);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::span<const uint8_t> cdr(data + 1, size - 1);
  switch (data[0] % 7) {
    case 0:
      roundTrip<LaserScan>(decodeLaserScan(cdr), decodeLaserScan, encodeLaserScan, ros_types::kLaserScan);
      break;
    case 1: {
      const auto m = decodeImu(cdr);
      if (m) (void)toImuSample(*m, 1);
      roundTrip<ImuMessage>(m, decodeImu, encodeImu, ros_types::kImu);
      break;
    }
    case 2: {
      const auto m = decodeOdometry(cdr);
      if (m) (void)toOdometrySample(*m, 1);
      roundTrip<OdometryMessage>(m, decodeOdometry, encodeOdometry, ros_types::kOdometry);
      break;
    }
    case 3:
      roundTrip<TfMessage>(decodeTf(cdr), decodeTf, encodeTf, ros_types::kTf);
      break;
    case 4:
      roundTrip<int32_t>(decodeInt32(cdr), decodeInt32, encodeInt32Ref, ros_types::kInt32);
      break;
    case 5:
      roundTrip<PointCloud2Message>(decodePointCloud2(cdr), decodePointCloud2, encodePointCloud2,
                                    ros_types::kPointCloud2);
      break;
    default:
      roundTrip<OccupancyGridMessage>(decodeOccupancyGrid(cdr), decodeOccupancyGrid, encodeOccupancyGrid,
                                      ros_types::kOccupancyGrid);
      break;
  }
  return 0;
}
