// Harness: the simulator's scene YAML (loadScene, sim/Scene.hpp). The input sits in <scratch>/scenes/ beside
// copies of data/robots/ and data/sensors/, so the shipped scenes' `../robots/*.yaml` resolve.
// Promise (doc/simulator.md): a scene or a refusal (BadInput, NotFound) naming the file, never an exception;
// an accepted scene passes validateScene, which checks a scene "the same way loadScene does".
#include "FuzzSupport.hpp"
#include "tread/sim/Scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tread;
  static const bool provided = (fuzz::provideData("robots"), fuzz::provideData("sensors"), true);
  (void)provided;
  const std::string path = fuzz::writeInput({data, size}, "scenes/input.yaml");
  auto scene = loadScene(path);
  if (!scene) {
    fuzz::checkRefusal(scene.status(), "loadScene", path);
    return 0;
  }
  if (Status s = validateScene(*scene); !s)
    fuzz::fail("loadScene accepted what validateScene refuses: " + s.message());
  return 0;
}
