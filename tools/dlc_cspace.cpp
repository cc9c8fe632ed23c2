// dlc_cspace: generates the C-space tables (one per contact mode) for a robot model.
//   dlc_cspace [--robot FILE] [--out DIR]
// Exit codes: 0 done, 1 failure, 2 bad input.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "dlc/cspace.hpp"
#include "dlc/motion_kind.hpp"
#include "dlc_cli/options.hpp"
#include "dlc_cli/output_paths.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Generate the configuration-space tables of every contact mode"};
  dlc::cli::setup(app, "dlc_cspace");
  std::string robot_path = dlc::default_robot_path();
  std::string out_dir;
  app.add_option("--robot", robot_path, "robot model YAML");
  app.add_option(
      "--out", out_dir,
      "output directory (default: library_data/cspace/<robot>); its tables are replaced");
  if (const auto rc = dlc::cli::parse(app, argc, argv)) return *rc;
  if (!std::filesystem::is_regular_file(robot_path))
    return dlc::cli::bad_input("dlc_cspace", "--robot " + robot_path + ": no such file");
  try {
    const dlc::RobotModel model = dlc::load_robot_model(robot_path);
    if (out_dir.empty()) out_dir = dlc::CSpaceSet::default_dir(model);
    if (const std::string err = dlc::cli::prepare_output_dir("--out", out_dir); !err.empty())
      return dlc::cli::bad_input("dlc_cspace", err);
    for (const dlc::PlaneKind plane : dlc::plane_kinds())
      for (auto mode : {dlc::ContactMode::four_feet, dlc::ContactMode::rear_pair,
                        dlc::ContactMode::front_pair}) {
        const auto t0 = std::chrono::steady_clock::now();
        const dlc::CSpaceGrid grid =
            dlc::CSpaceGrid::generate(model, plane, mode, dlc::default_cspace_box(plane));
        const std::string path = out_dir + "/" + dlc::cspace_table_name(plane, mode);
        grid.save(path);
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count();
        std::printf("%-8s %-10s %6zu / %zu cells feasible (%.1f %%)  %.0f ms  -> %s\n",
                    dlc::to_string(plane), dlc::to_string(mode), grid.feasible_count(),
                    grid.cell_count(), 100.0 * grid.feasible_count() / grid.cell_count(), ms,
                    path.c_str());
      }
    std::printf("robot-model hash %s\n", model.hash().c_str());
  } catch (const std::exception& e) {
    std::cerr << "dlc_cspace: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
