# File formats: ROS 2 bags (sqlite3 and MCAP, CDR), datasets (KITTI, CASIA, CARMEN), description YAMLs.
tread_module(io DEPS tread::core yaml-cpp PkgConfig::SQLITE3 PkgConfig::LZ4 PkgConfig::ZSTD ZLIB::ZLIB)
