# File formats: ROS 2 bags (sqlite3 and MCAP, CDR), datasets (KITTI, CASIA, CARMEN), description YAMLs.
# The strict YAML reader is its own small library (io/yaml, tread::yaml) so that yaml-cpp stays out of io's
# public headers; the other modules that read YAML link it privately.
add_subdirectory(yaml)
tread_module(io DEPS tread::core
  PRIVATE_DEPS tread::yaml yaml-cpp PkgConfig::SQLITE3 PkgConfig::LZ4 PkgConfig::ZSTD ZLIB::ZLIB tread_opencv)
