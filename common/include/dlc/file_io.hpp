#pragma once
// Small file helpers shared by every loader and writer of the core: YAML loading with errors that
// name the file and the FNV-1a checksum (the atomic write: dlc_cli/atomic_file.hpp).
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>

namespace dlc {

// Parses a YAML file; throws std::runtime_error "<what> <path>: cannot open file" or
// "...: invalid YAML: ...". hint is appended to the cannot-open message.
YAML::Node load_yaml_file(const std::string& path, const std::string& what,
                          const std::string& hint = "");
// 64-bit FNV-1a of bytes, as 16 hex digits.
std::string fnv1a64_hex(const void* data, std::size_t size);

}  // namespace dlc
