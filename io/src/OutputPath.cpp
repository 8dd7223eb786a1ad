#include "tread/io/OutputPath.hpp"

#include <filesystem>

namespace tread {

namespace fs = std::filesystem;

std::vector<std::string> expandInputFiles(const std::vector<std::string>& inputs) {
  std::vector<std::string> files;
  for (const auto& g : inputs) {
    if (g.empty()) continue;
    files.push_back(g);
    std::error_code ec;
    if (!fs::is_directory(g, ec)) continue;
    for (auto it = fs::recursive_directory_iterator(g, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec))
      files.push_back(it->path().string());
  }
  return files;
}

Status checkOutputPath(const std::string& option, const std::string& out,
                       const std::vector<std::string>& inputs) {
  std::error_code ec;
  if (fs::exists(out, ec)) {
    if (!fs::is_regular_file(out, ec))
      return Status::badInput(option + " " + out + ": exists and is not a regular file");
    for (const auto& in : inputs)
      if (fs::equivalent(out, in, ec))
        return Status::badInput(option + " " + out + ": is the input file " + in + " (give a new path)");
  }
  const fs::path parent = fs::path(out).parent_path();
  if (!parent.empty() && !fs::is_directory(parent, ec))
    return Status::badInput(option + " " + out + ": folder " + parent.string() + " does not exist");
  return Status::ok();
}

}  // namespace tread
