#pragma once
/// @file InputFile.hpp
/// What an input file may be: a regular file (after resolving links), read under a size bound. Every loader
/// reads through here, so a folder, a FIFO, a device, a socket or a symbolic link loop named as an input is
/// one BadInput line naming the file, never a blocked read, an empty read or a library's exception.

#include <sys/types.h>

#include <cstdint>
#include <string>

#include "tread/core/Status.hpp"

namespace tread {

/// What a file of this stat mode is, for messages: "a folder", "a FIFO", "a device", "a socket", else "not a
/// regular file".
std::string fileTypeText(mode_t mode);

/// Checks that `path` names a regular file (links resolved), without opening it.
/// @return NotFound naming the path when it does not exist; BadInput naming the path and what it is when it
///   is a folder, a FIFO, a device, a socket, a symbolic link loop or cannot be examined.
Status checkInputFile(const std::string& path);

/// Reads a whole input file. The file is opened non-blocking and examined on the open descriptor, so a FIFO
/// swapped in after a check still cannot block the read.
/// @param max_bytes the largest accepted size. @return the bytes; NotFound or BadInput as checkInputFile,
///   BadInput naming the path and the bound when the file is larger, IoError on a read error.
Expected<std::string> readInputFile(const std::string& path, uint64_t max_bytes = UINT64_MAX);

}  // namespace tread
