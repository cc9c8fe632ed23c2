#pragma once
// A JSON input file read with messages naming it, for the file formats of dlc_types and the tools.
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace dlc::types {

// The document of the JSON file at path. Throws std::runtime_error "<what> <path>: cannot open"
// or "<what> <path>: not valid JSON (<the parser's reason>)"; what names the kind of file, e.g.
// "obstacle file".
inline nlohmann::json read_json_file(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(what + " " + path + ": cannot open");
  nlohmann::json doc;
  try {
    in >> doc;
  } catch (const std::exception& e) {
    throw std::runtime_error(what + " " + path + ": not valid JSON (" + e.what() + ")");
  }
  return doc;
}

}  // namespace dlc::types
