#include "dlc_cli/options.hpp"
#include "dlc_cli_build_commit.hpp"  // generated at build time: DLC_GIT_COMMIT, DLC_GIT_MODIFIED

namespace dlc::cli {

std::string version() {
  std::string v = DLC_PROJECT_VERSION;
  const std::string commit = DLC_GIT_COMMIT;
  if (!commit.empty()) v += " (commit " + commit + (DLC_GIT_MODIFIED ? ", modified)" : ")");
  return v;
}

}  // namespace dlc::cli
