#pragma once
// Result files are replaced atomically (temp file beside the target, then rename), so an
// interrupted benchmark never leaves a half-written bench.md/json/csv behind.
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include "dlc_cli/output_paths.hpp"

namespace dlc::bench {

inline void write_text_atomically(const std::string& path, const std::string& text) {
  cli::write_text_atomically(path, text);
}

}  // namespace dlc::bench
