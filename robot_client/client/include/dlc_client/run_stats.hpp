#pragma once
// Figures the replay and benchmark tools report: latency percentiles and the machine's load.

#include <string>
#include <vector>

namespace dlc::client {

// Linear interpolation between closest ranks, p in [0, 1]; 0 for no values.
double percentile(std::vector<double> values, double p);
// The first three fields of /proc/loadavg ("-" where there is none).
std::string load_average();

}  // namespace dlc::client
