#pragma once
/// @file OutputPath.hpp
/// The check every command makes before it writes: an output must not be one of its inputs, must not
/// replace something that is not a regular file, and must have a folder to go into.

#include <string>
#include <vector>

#include "tread/core/Status.hpp"

namespace tread {

/// The files the inputs name: each path itself and, for a folder (a bag), every file below it.
std::vector<std::string> expandInputFiles(const std::vector<std::string>& inputs);

/// @param option the output's option, for the message (e.g. "--out"). @param inputs from expandInputFiles.
/// @return BadInput naming both paths when `out` is an input (the same file after resolving links), naming
///   `out` when it exists and is not a regular file, or when its folder does not exist.
Status checkOutputPath(const std::string& option, const std::string& out,
                       const std::vector<std::string>& inputs);

}  // namespace tread
