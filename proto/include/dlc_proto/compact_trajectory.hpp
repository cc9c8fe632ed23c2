#pragma once
// TRAJECTORY_ENCODING_COMPACT_V1 (proto/README.md, "Compact trajectory"): the samples of a plan as
// fixed-point integers, per channel second differences, zero runs and zigzag values as packed
// varint tokens. Lossless to the stated steps: every reconstructed value is within half a step
// of the encoded one.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dlc.pb.h"

namespace dlc::compact {

// The fields of a Sample in wire order, with their element counts and fixed-point steps.
struct Field {
  const char* name;
  int width;    // channels (elements per sample)
  double step;  // fixed-point step (SI unit of the field)
};
constexpr int kFields = 12;
constexpr std::array<Field, kFields> kLayout{{{"q", 12, 1e-5},
                                              {"qd", 12, 1e-4},
                                              {"tau_ff", 12, 1e-4},
                                              {"com_pos", 3, 1e-5},
                                              {"com_vel", 3, 1e-4},
                                              {"com_rpy", 3, 1e-5},
                                              {"com_omega", 3, 1e-4},
                                              {"foot_pos", 12, 1e-5},
                                              {"whole_com_pos", 3, 1e-5},
                                              {"whole_com_vel", 3, 1e-4},
                                              {"h_ang", 3, 1e-5},
                                              {"grf", 12, 1e-3}}};
// Channels per sample: the 81 values of the fields above in that order.
constexpr int kChannels = 81;
static_assert([] {
  int n = 0;
  for (const Field& f : kLayout) n += f.width;
  return n;
}() == kChannels);
// |value / step| must not exceed this (the integers are 32-bit).
constexpr std::int64_t kMaxInteger = 2147483647;
// Most samples a compact trajectory carries: about what the 8 MiB message bound allows as
// samples (about 360 bytes each), 65 s at 500 Hz. Bounds the decoder's memory.
constexpr std::uint64_t kMaxSamples = 32768;

// Samples as plain numbers: sample i's channel c is values[i * kChannels + c].
struct Samples {
  std::vector<double> t;
  std::vector<std::uint32_t> contact_mask;
  std::vector<double> values;
  std::size_t size() const { return t.size(); }
};

// The step of channel c (0 <= c < kChannels).
double channel_step(int c);
// "q[3]", "foot_pos[11]": the Sample field element of channel c.
std::string channel_name(int c);

// Encodes in (n >= 1 samples, t_i = i * dt exactly for i < n - 1) into out. Empty on success;
// otherwise why not (a value not finite or too large for its step, times off the grid,
// inconsistent sizes), and out is left cleared.
std::string encode(const Samples& in, double dt, dlc::v1::CompactTrajectory* out);

// Reconstructs the samples (values k * step in double). Empty on success; otherwise why the
// message is refused (wrong counts, truncated or inconsistent data, integers out of range), and
// out is left empty. Never throws on any input.
std::string decode(const dlc::v1::CompactTrajectory& in, double dt, Samples* out);

// decode(), then the Sample messages the plain encoding would carry (float32 values).
std::string expand(const dlc::v1::CompactTrajectory& in, double dt,
                   google::protobuf::RepeatedPtrField<dlc::v1::Sample>* out);

// The whole response: when its trajectory is compact, replaces it by the expanded samples (so
// the response reads as one of TRAJECTORY_ENCODING_SAMPLES). Empty on success or when there was
// nothing to expand; otherwise why, and the response is left unchanged.
std::string expand_response(dlc::v1::PlanResponse* response);

}  // namespace dlc::compact
