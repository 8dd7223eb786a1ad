// Uses an installed tread as a user's program would (doc/install.md): simulates the shipped flat-floor scene
// of the URG-04LX and classifies its scans with the conventional baseline of the scene's robot, through the
// library calls the ROS 2 node makes. Usage: flat_floor_baseline SHARE_DIR (PREFIX/share/tread).
#include <cstdio>
#include <string>

#include "tread/io/MessageConversion.hpp"
#include "tread/runtime/ClassifierSetup.hpp"
#include "tread/sim/Simulator.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: flat_floor_baseline SHARE_DIR\n");
    return 2;
  }
  const std::string share = argv[1];
  auto scene = tread::loadScene(share + "/data/scenes/flat_urg04lx.yaml");
  if (!scene) {
    std::fprintf(stderr, "%s\n", scene.status().message().c_str());
    return 2;
  }
  tread::ClassifierFiles files;
  files.method = "baseline";
  files.robot = share + "/data/robots/tetra_ds.yaml";
  files.baseline_config = share + "/baseline/config/baseline.yaml";
  files.runtime_config = share + "/runtime/config/runtime.yaml";
  auto setup = tread::makeClassifier(files);
  if (!setup) {
    std::fprintf(stderr, "%s\n", setup.status().message().c_str());
    return 2;
  }
  tread::Classifier& classifier = *setup->classifier;
  tread::Simulator simulator(*scene, 1);
  tread::SimulatedFrame frame;
  while (simulator.next(frame)) {
    classifier.onImu(tread::toImuSample(frame.imu));
    classifier.onOdometry(tread::toOdometrySample(frame.odom));
    if (tread::Status s = classifier.onScan(frame.scan); !s) {
      std::fprintf(stderr, "%s\n", s.message().c_str());
      return 2;
    }
  }
  const tread::ClassifierStats& st = classifier.stats();
  std::printf("scans %lld beams %lld traversable %lld obstacle %lld unknown %lld\n",
              static_cast<long long>(st.scans), static_cast<long long>(st.beams),
              static_cast<long long>(st.traversable), static_cast<long long>(st.obstacle),
              static_cast<long long>(st.unknown));
  return 0;
}
