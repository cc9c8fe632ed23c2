#pragma once
// Output paths are checked before a program starts its work, so that a long run never ends in a
// file-system error that loses its results. Each check returns "" when the path is usable,
// otherwise one line naming the option and the path.
#include <string>

namespace dlc::cli {

// An output file: refused when it is a directory, when it exists and overwrite is false (the
// message names force_flag, e.g. "--force"), or when its directory is missing or not writable
// (checked by creating and removing a probe file there).
std::string check_output_file(const std::string& option, const std::string& path, bool overwrite,
                              const std::string& force_flag = "--force");
// An output directory: created with its parents when missing; refused when it (or a parent) is
// not a directory or when it cannot be written.
std::string prepare_output_dir(const std::string& option, const std::string& path);

}  // namespace dlc::cli
