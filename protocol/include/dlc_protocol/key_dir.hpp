#pragma once
// A directory of robot keys, one file per robot: DIR/ROBOT.key in the key file format
// (key_file.hpp), mode 0600. dlc_keys manages it; dlc_server --key-dir loads it.
#include <string>
#include <vector>

#include "dlc_protocol/key_file.hpp"
#include "dlc_protocol/robot_key.hpp"

namespace dlc::protocol {

constexpr std::size_t kMaxRobotKeys = 1024;

// Empty when name can name a robot (1-64 of A-Z a-z 0-9 _ - ., starting with a letter or a
// digit), otherwise why not.
std::string check_robot_name(const std::string& name);
std::string robot_key_path(const std::string& dir, const std::string& robot);
// Creates DIR/ROBOT.key with a new random key (the directory 0700 when missing); refuses an
// invalid name or an existing file (KeyFileError). Returns the key.
Key add_robot_key(const std::string& dir, const std::string& robot);
// Removes DIR/ROBOT.key; KeyFileError when there is none.
void revoke_robot_key(const std::string& dir, const std::string& robot);

struct RobotKeyFile {
  std::string robot, path;
  Key key{};
};
// Every DIR/*.key, sorted by robot name, each checked as read_key_file does; KeyFileError naming
// the file when one is bad, when none is there, or when two hold the same key.
std::vector<RobotKeyFile> read_key_dir(const std::string& dir);
// read_key_dir as a key ring.
KeyRing load_key_ring(const std::string& dir);

}  // namespace dlc::protocol
