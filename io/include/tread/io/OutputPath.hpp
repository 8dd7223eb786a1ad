#pragma once
/// @file OutputPath.hpp
/// The one check every command makes before it opens an input or writes an output (doc/conventions.md,
/// "Inputs and outputs"): an input is a regular file or, where a folder is expected, a folder; an output is
/// none of the inputs (nor inside an input bag folder), not another output, not something that is not a
/// regular file, and has a folder to go into. Files are compared by device and inode after resolving links,
/// so a link, a hard link or another spelling of an input is recognised.

#include <string>
#include <vector>

#include "tread/core/Status.hpp"

namespace tread {

/// What an input option names.
enum class InputKind {
  File,       ///< a regular file
  FileOrBag,  ///< a regular file or a folder (a bag); an output inside the folder is refused
  Folder      ///< a folder (a dataset, a truth folder, a boundary store)
};

/// What an output option names.
enum class OutputKind {
  File,      ///< a file, written atomically; an existing regular file is replaced
  NewFile,   ///< a file the user edits afterwards (a sensor description); it must not exist yet
  NewFolder  ///< a folder the command creates (a bag); it must not exist yet
};

/// The inputs and outputs of one command run, checked together before anything is read or written:
/// `PathCheck().input("--bag", bag, InputKind::FileOrBag).output("--out", out).check()`.
/// An empty path (an option not given) is skipped.
class PathCheck {
 public:
  /// Adds an input. @param option the option's name for messages ("--sensor"; "IN" for a positional).
  PathCheck& input(std::string option, std::string path, InputKind kind = InputKind::File);
  /// Adds a file a command reads without an option of its own (a robot's sensor file): only compared with
  /// the outputs, its own problems are reported by its loader.
  PathCheck& impliedInput(std::string what, std::string path);
  /// Adds an output. @param option the option's name for messages. @param if_exists for a NewFile or
  ///   NewFolder that exists: what the user can do instead, appended to the message ("give --force to
  ///   replace it"); empty: "give a new path".
  PathCheck& output(std::string option, std::string path, OutputKind kind = OutputKind::File,
                    std::string if_exists = "");

  /// Requires an output's name to end in `extension` (".png", compared without case): a command that writes
  /// one format must not leave it under another format's name, which viewers would open as that format.
  /// @param format the format's name for the message ("a PNG image").
  PathCheck& extension(std::string option, std::string path, std::string extension, std::string format);

  /// @return BadInput (NotFound for an absent input) naming the option and the path: an output whose name
  ///   lacks its required extension; an input that is not
  ///   what its kind says (a FIFO, a device, a folder where a file is expected, a link loop); an output that
  ///   is an input, lies inside an input folder, is another output, exists and is not a regular file (a
  ///   device, FIFO, socket or folder), exists although it must be new, or whose folder does not exist or is
  ///   not writable.
  [[nodiscard]] Status check() const;

 private:
  struct Entry {
    std::string option, path;
    int kind = 0;
    bool implied = false;
    std::string if_exists;  ///< outputs that must be new: the advice when one exists
  };
  std::vector<Entry> inputs_, outputs_;
  struct Extension {
    std::string option, path, extension, format;
  };
  std::vector<Extension> extensions_;

  [[nodiscard]] Status checkExtensions() const;
};

}  // namespace tread
