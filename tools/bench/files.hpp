#pragma once
// Result files are replaced atomically (temp file beside the target, then rename), so an
// interrupted benchmark never leaves a half-written bench.md/json/csv behind.
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

namespace dlc::bench {

inline void write_text_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::trunc | std::ios::binary);
    if (!f) throw std::runtime_error("cannot write " + tmp);
    f << text;
    f.flush();
    if (!f) throw std::runtime_error("write failed: " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename " + tmp + " to " + path);
}

}  // namespace dlc::bench
