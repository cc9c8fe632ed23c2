// dlc_model: the robot description and what is generated from it.
//   dlc_model  info  [--robot FILE]              masses, CoM, composite inertia, hash
//   dlc_model mjcf  [--robot FILE] [--out FILE] write the simulator's MJCF (default: stdout)
//   dlc_model  check [--robot FILE] [--mjcf FILE] exit 1 when the shipped MJCF is not the generated
// Exit codes: 0 ok, 1 the MJCF differs or cannot be written, 2 bad input.
#include <array>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "dlc/kinematics.hpp"
#include "dlc/robot_mjcf.hpp"
#include "dlc/whole_body.hpp"
#include "dlc_cli/atomic_file.hpp"
#include "dlc_cli/options.hpp"
#include "dlc_cli/output_paths.hpp"

namespace {

std::string default_mjcf_path(const dlc::RobotModel& m) {
  return dlc::default_data_dir() + "/sim/" + m.name + ".xml";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The robot description (library_data/robots) and the MJCF generated from it"};
  dlc::cli::setup(app, "dlc_model", "1 also: the MJCF differs (check)");
  app.require_subcommand(1);
  std::string robot_path = dlc::default_robot_path();
  app.add_option("--robot", robot_path, "robot description YAML");
  app.add_subcommand("info", "print masses, CoM, composite inertia and hash");
  CLI::App* mjcf = app.add_subcommand("mjcf", "write the MuJoCo model generated from the robot");
  std::string out;
  mjcf->add_option("--out", out, "file to write (atomically; default: standard output)");
  CLI::App* check = app.add_subcommand("check", "compare a MJCF file with the generated one");
  std::string mjcf_path;
  check->add_option("--mjcf", mjcf_path, "MJCF file (default: library_data/sim/<robot>.xml)");
  if (const auto rc = dlc::cli::parse(app, argc, argv)) return *rc;
  // The documented regeneration writes over the shipped MJCF, so --out replaces a file (through a
  // temporary file and a rename); its directory is checked before the model is loaded.
  if (!out.empty())
    if (const std::string err = dlc::cli::check_output_file("--out", out, /*overwrite=*/true);
        !err.empty())
      return dlc::cli::bad_input("dlc_model", err);
  dlc::RobotModel model;
  try {
    model = dlc::load_robot_model(robot_path);
  } catch (const std::exception& e) {
    std::cerr << "dlc_model: " << e.what() << "\n";
    return 2;
  }
  const std::string text = dlc::robot_mjcf(model);
  if (*mjcf) {
    if (out.empty()) {
      std::cout << text;
      return 0;
    }
    try {
      dlc::cli::write_file_atomically(out, text);
    } catch (const std::exception& e) {
      std::cerr << "dlc_model: " << e.what() << "\n";
      return 1;
    }
    std::printf("wrote %s (%zu bytes)\n", out.c_str(), text.size());
    return 0;
  }
  if (*check) {
    if (mjcf_path.empty()) mjcf_path = default_mjcf_path(model);
    std::ifstream f(mjcf_path, std::ios::binary);
    if (!f) {
      std::cerr << "dlc_model: cannot read " << mjcf_path << "\n";
      return 2;
    }
    std::ostringstream shipped;
    shipped << f.rdbuf();
    if (shipped.str() != text) {
      std::cerr << "dlc_model: " << mjcf_path << " is not the MJCF generated from " << robot_path
                << "; regenerate it with: dlc_model mjcf --out " << mjcf_path << "\n";
      return 1;
    }
    std::printf("%s matches %s\n", mjcf_path.c_str(), robot_path.c_str());
    return 0;
  }
  // info
  std::array<Eigen::Vector3d, dlc::kLegs> stand;
  stand.fill(model.stand_joints);
  const Eigen::Vector3d com = dlc::com_offset(model, stand);
  const Eigen::Matrix3d A = dlc::locked_inertia(model, stand);
  std::printf("robot            %s (hash %s)\n", model.name.c_str(), model.hash().c_str());
  std::printf("mass             %.4f kg (links and rotors)\n", model.mass);
  for (int k = 0; k < dlc::kLinkKinds; ++k) {
    const dlc::LinkInertia& l = model.links[k];
    std::printf("  %-6s         %.4f kg, CoM (%.4f, %.4f, %.4f) m (left legs)\n",
                dlc::to_string(static_cast<dlc::LinkKind>(k)), l.mass, l.com.x(), l.com.y(),
                l.com.z());
  }
  std::printf("standing CoM     (%.4f, %.4f, %.4f) m from the trunk origin\n", com.x(), com.y(),
              com.z());
  std::printf("standing inertia diag (%.4f, %.4f, %.4f) kg·m² about the CoM (joints locked)\n",
              A(0, 0), A(1, 1), A(2, 2));
  std::printf("armature         abad %.6f, hip %.6f, knee %.6f kg·m²\n", model.armature(0),
              model.armature(1), model.armature(2));
  return 0;
}
