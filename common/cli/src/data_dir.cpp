#include "dlc_cli/data_dir.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace dlc::cli {
namespace {

// <prefix>/share/dlc when this program runs from an installed <prefix>/bin, else empty.
std::filesystem::path installed_share_dir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec || exe.empty()) return {};
  const std::filesystem::path share = exe.parent_path().parent_path() / "share" / "dlc";
  return std::filesystem::is_regular_file(share / "library_data" / "motions.yaml", ec) ? share : "";
}

}  // namespace

std::string default_data_dir() {
  if (const char* env = std::getenv("DLC_DATA_DIR"); env && *env) return env;
  if (const std::filesystem::path share = installed_share_dir(); !share.empty())
    return (share / "library_data").string();
  return DLC_SOURCE_DATA_DIR;
}

std::string default_scripts_dir() {
  if (const std::filesystem::path share = installed_share_dir(); !share.empty())
    return (share / "scripts").string();
  return DLC_SOURCE_SCRIPTS_DIR;
}

}  // namespace dlc::cli
