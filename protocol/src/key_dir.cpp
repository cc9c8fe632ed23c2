#include "dlc_protocol/key_dir.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>

namespace dlc::protocol {

namespace fs = std::filesystem;

std::string check_robot_name(const std::string& name) {
  if (name.empty() || name.size() > 64) return "robot name must have 1 to 64 characters";
  if (!std::isalnum(static_cast<unsigned char>(name[0])))
    return "robot name '" + name + "' must start with a letter or a digit";
  for (const char c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.')
      return "robot name '" + name + "' may hold only letters, digits, '_', '-' and '.'";
  return "";
}

std::string robot_key_path(const std::string& dir, const std::string& robot) {
  return (fs::path(dir) / (robot + ".key")).string();
}

Key add_robot_key(const std::string& dir, const std::string& robot) {
  if (const std::string err = check_robot_name(robot); !err.empty()) throw KeyFileError(err);
  return create_key_file(robot_key_path(dir, robot));
}

void revoke_robot_key(const std::string& dir, const std::string& robot) {
  if (const std::string err = check_robot_name(robot); !err.empty()) throw KeyFileError(err);
  const std::string path = robot_key_path(dir, robot);
  if (::unlink(path.c_str()) != 0)
    throw KeyFileError("key file " + path + ": cannot remove: " + std::strerror(errno));
}

std::vector<RobotKeyFile> read_key_dir(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw KeyFileError("key directory " + dir + " does not exist or is not a directory");
  std::vector<RobotKeyFile> out;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const fs::path& p = entry.path();
    if (p.extension() != ".key") continue;
    const std::string robot = p.stem().string();
    if (const std::string err = check_robot_name(robot); !err.empty())
      throw KeyFileError("key file " + p.string() + ": " + err);
    out.push_back({robot, p.string(), read_key_file(p.string())});
    if (out.size() > kMaxRobotKeys)
      throw KeyFileError("key directory " + dir + " holds more than " +
                         std::to_string(kMaxRobotKeys) + " keys");
  }
  if (ec) throw KeyFileError("key directory " + dir + ": cannot list: " + ec.message());
  if (out.empty())
    throw KeyFileError("key directory " + dir +
                       " holds no ROBOT.key file; add one with: dlc_keys add ROBOT --key-dir " +
                       dir);
  std::sort(out.begin(), out.end(),
            [](const RobotKeyFile& a, const RobotKeyFile& b) { return a.robot < b.robot; });
  for (std::size_t i = 0; i < out.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (out[i].key == out[j].key)
        throw KeyFileError("key files " + out[j].path + " and " + out[i].path +
                           " hold the same key; give each robot its own (dlc_keys add)");
  return out;
}

KeyRing load_key_ring(const std::string& dir) {
  KeyRing ring;
  for (const RobotKeyFile& f : read_key_dir(dir)) {
    try {
      ring.add(RobotKey(f.key, f.robot));
    } catch (const std::invalid_argument& e) {
      throw KeyFileError("key directory " + dir + ": " + e.what());
    }
  }
  return ring;
}

}  // namespace dlc::protocol
