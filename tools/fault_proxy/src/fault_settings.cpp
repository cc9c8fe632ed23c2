#include "dlc_fault/fault_settings.hpp"

#include <cmath>
#include <cstdio>

namespace dlc::fault {
namespace {

std::string check_probability(const char* name, double p) {
  if (std::isfinite(p) && p >= 0 && p <= 1) return "";
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s = %g is not a probability in [0, 1]", name, p);
  return buf;
}

std::string check_duration(const char* name, double ms) {
  if (std::isfinite(ms) && ms >= 0 && ms <= 60000) return "";
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s = %g is not a duration in [0, 60000] ms", name, ms);
  return buf;
}

}  // namespace

std::string validate(const FaultSettings& s) {
  for (const std::string& e :
       {check_probability("loss", s.loss), check_probability("duplicate", s.duplicate),
        check_probability("reorder", s.reorder), check_probability("corrupt", s.corrupt),
        check_duration("delay_ms", s.delay_ms), check_duration("jitter_ms", s.jitter_ms),
        check_duration("reorder_ms", s.reorder_ms)})
    if (!e.empty()) return e;
  return "";
}

std::string describe(const FaultSettings& s) {
  std::string out;
  char buf[64];
  auto add_share = [&](const char* name, double p) {
    if (p <= 0) return;
    std::snprintf(buf, sizeof buf, "%s%s %g%%", out.empty() ? "" : " ", name, 100 * p);
    out += buf;
  };
  add_share("loss", s.loss);
  add_share("dup", s.duplicate);
  add_share("reorder", s.reorder);
  add_share("corrupt", s.corrupt);
  if (s.delay_ms > 0 || s.jitter_ms > 0) {
    std::snprintf(buf, sizeof buf, "%sdelay %g+%g ms", out.empty() ? "" : " ", s.delay_ms,
                  s.jitter_ms);
    out += buf;
  }
  return out.empty() ? "none" : out;
}

}  // namespace dlc::fault
