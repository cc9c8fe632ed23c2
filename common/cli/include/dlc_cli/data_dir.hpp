#pragma once
// Where a program finds the shipped data at run time (one lookup for every program):
//   1. the DLC_DATA_DIR environment variable, when set and not empty;
//   2. an installed program's <prefix>/share/dlc/library_data (the program in <prefix>/bin);
//   3. the library_data of the source tree this build was configured from.
// A --data-dir option, where a program has one, overrides all three.
#include <string>

namespace dlc::cli {

std::string default_data_dir();
// The helper scripts (plots): <prefix>/share/dlc/scripts when installed, else the source tree's.
std::string default_scripts_dir();

}  // namespace dlc::cli
