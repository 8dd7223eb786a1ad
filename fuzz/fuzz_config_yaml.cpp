// Harness: the parameter YAMLs, each loader on every input: features.yaml (loadFeatureConfig), baseline.yaml
// (loadCascadeConfig), pipeline.yaml (loadScanPipelineConfig) and terrain.yaml (loadTerrainConfig).
// Promise (doc/descriptions.md, doc/pipeline.md, doc/terrain3d.md): a configuration or a refusal (BadInput,
// NotFound) naming the file, never an exception; the features.yaml that saveFeatureConfig writes for an
// accepted configuration loads back and formats to the same text.
#include "FuzzSupport.hpp"
#include "tread/baseline/CascadeConfigFile.hpp"
#include "tread/features/FeatureConfigFile.hpp"
#include "tread/runtime/ScanPipelineConfigFile.hpp"
#include "tread/terrain/TerrainConfigFile.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tread;
  const std::string path = fuzz::writeInput({data, size}, "config.yaml");
  if (auto f = loadFeatureConfig(path); !f) {
    fuzz::checkRefusal(f.status(), "loadFeatureConfig", path);
  } else {
    const std::string copy = (fuzz::scratchDir() / "features.yaml").string();
    if (Status s = saveFeatureConfig(copy, *f); !s) fuzz::fail("saveFeatureConfig: " + s.message());
    auto again = loadFeatureConfig(copy);
    if (!again)
      fuzz::fail("saveFeatureConfig wrote a file loadFeatureConfig refuses: " + again.status().message());
    if (formatFeatureConfig(*again) != formatFeatureConfig(*f))
      fuzz::fail("features.yaml does not read back to the same configuration");
  }
  if (auto c = loadCascadeConfig(path); !c) fuzz::checkRefusal(c.status(), "loadCascadeConfig", path);
  if (auto p = loadScanPipelineConfig(path); !p)
    fuzz::checkRefusal(p.status(), "loadScanPipelineConfig", path);
  if (auto t = loadTerrainConfig(path); !t) fuzz::checkRefusal(t.status(), "loadTerrainConfig", path);
  return 0;
}
