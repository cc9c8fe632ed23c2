#pragma once
// The one atomic file write of the project: every program and library writes its result files
// with it, so a reader never sees a half-written file and an old file survives a failed write or
// a kill. Only the standard library and POSIX, so the robot-side programs link it too.
#include <string>

namespace dlc::cli {

// Writes bytes to path + ".tmp" (beside the target, so the rename stays on one file system),
// fsyncs it, renames it over path and fsyncs the directory, so the new content is durable once
// this returns. A fixed temp name: the next write replaces a temp file a kill left behind.
// On any failure the temp file is removed, path is untouched (old content or still missing) and
// std::runtime_error says "cannot write <path> (<step>): <the system's reason>".
void write_file_atomically(const std::string& path, const std::string& bytes);

}  // namespace dlc::cli
