// dlc_keys: manages the robot keys of a dlc_server (protocol dlc.v2, proto/README.md, "Keys").
//   dlc_keys add ROBOT --key-dir DIR     creates DIR/ROBOT.key (mode 0600; never replaces one)
//   dlc_keys list --key-dir DIR          robot, key id and file of every key
//   dlc_keys revoke ROBOT --key-dir DIR  removes DIR/ROBOT.key (the server refuses the robot
//                                        from its next start)
// Exit codes: 0 done, 2 bad usage or robot name, 1 a key file or directory problem.
#include <cstdio>
#include <iostream>

#include "dlc_cli/options.hpp"
#include "dlc_protocol/key_dir.hpp"
#include "dlc_protocol/robot_key.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "Manage the per-robot keys of dlc_server: one file DIR/ROBOT.key per robot, loaded by "
      "dlc_server --key-dir DIR; copy a robot's file to it (scp -p) and give it to dlc_client "
      "--key-file"};
  dlc::cli::setup(app, "dlc_keys");
  app.require_subcommand(1);
  std::string dir, robot;
  auto* add = app.add_subcommand("add", "create DIR/ROBOT.key with a new random key");
  auto* list = app.add_subcommand("list", "list the robots of DIR with their key ids");
  auto* revoke = app.add_subcommand("revoke", "remove DIR/ROBOT.key (restart the server)");
  for (auto* cmd : {add, revoke})
    cmd->add_option("ROBOT", robot, "robot name: 1-64 of A-Z a-z 0-9 _ - .")->required();
  for (auto* cmd : {add, list, revoke})
    cmd->add_option("--key-dir", dir, "the key directory (created 0700 by add when missing)")
        ->required();
  if (const auto rc = dlc::cli::parse(app, argc, argv)) return *rc;
  if (!list->parsed())
    if (const std::string err = dlc::protocol::check_robot_name(robot); !err.empty())
      return dlc::cli::bad_input("dlc_keys", err);
  try {
    if (add->parsed()) {
      const dlc::protocol::Key key = dlc::protocol::add_robot_key(dir, robot);
      std::printf("created %s (robot %s, key id %08x)\n",
                  dlc::protocol::robot_key_path(dir, robot).c_str(), robot.c_str(),
                  dlc::protocol::key_id(key));
    } else if (list->parsed()) {
      for (const auto& f : dlc::protocol::read_key_dir(dir))
        std::printf("%-24s %08x  %s\n", f.robot.c_str(), dlc::protocol::key_id(f.key),
                    f.path.c_str());
    } else {
      dlc::protocol::revoke_robot_key(dir, robot);
      std::printf("removed %s; dlc_server refuses robot %s from its next start\n",
                  dlc::protocol::robot_key_path(dir, robot).c_str(), robot.c_str());
    }
  } catch (const std::exception& e) {
    std::cerr << "dlc_keys: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
