#include "dlc/file_io.hpp"

#include <cstdio>
#include <stdexcept>

namespace dlc {

YAML::Node load_yaml_file(const std::string& path, const std::string& what,
                          const std::string& hint) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(what + " " + path + ": cannot open file" + hint);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(what + " " + path + ": invalid YAML: " + e.what());
  }
}

std::string fnv1a64_hex(const void* data, std::size_t size) {
  std::uint64_t h = 14695981039346656037ULL;
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    h ^= p[i];
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace dlc
