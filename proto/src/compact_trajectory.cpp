#include "dlc_proto/compact_trajectory.hpp"

#include <cmath>
#include <cstdio>

namespace dlc::compact {
namespace {

using Packed = google::protobuf::RepeatedField<std::uint64_t>;

using Compact = dlc::v1::CompactTrajectory;
using Sample = dlc::v1::Sample;

// The protobuf accessors of field f (kLayout order): its tokens in a CompactTrajectory and its
// floats in a Sample.
struct Access {
  const Packed& (Compact::*tokens)() const;
  Packed* (Compact::*mutable_tokens)();
  google::protobuf::RepeatedField<float>* (Sample::*sample_values)();
};
const Access kAccess[kFields] = {
    {&Compact::q, &Compact::mutable_q, &Sample::mutable_q},
    {&Compact::qd, &Compact::mutable_qd, &Sample::mutable_qd},
    {&Compact::tau_ff, &Compact::mutable_tau_ff, &Sample::mutable_tau_ff},
    {&Compact::com_pos, &Compact::mutable_com_pos, &Sample::mutable_com_pos},
    {&Compact::com_vel, &Compact::mutable_com_vel, &Sample::mutable_com_vel},
    {&Compact::com_rpy, &Compact::mutable_com_rpy, &Sample::mutable_com_rpy},
    {&Compact::com_omega, &Compact::mutable_com_omega, &Sample::mutable_com_omega},
    {&Compact::foot_pos, &Compact::mutable_foot_pos, &Sample::mutable_foot_pos},
    {&Compact::whole_com_pos, &Compact::mutable_whole_com_pos, &Sample::mutable_whole_com_pos},
    {&Compact::whole_com_vel, &Compact::mutable_whole_com_vel, &Sample::mutable_whole_com_vel},
    {&Compact::h_ang, &Compact::mutable_h_ang, &Sample::mutable_h_ang},
    {&Compact::grf, &Compact::mutable_grf, &Sample::mutable_grf}};

const Packed& packed(const Compact& m, int f) {
  return (m.*kAccess[f].tokens)();
}
Packed* mutable_packed(Compact* m, int f) {
  return (m->*kAccess[f].mutable_tokens)();
}
google::protobuf::RepeatedField<float>* sample_field(Sample* s, int f) {
  return (s->*kAccess[f].sample_values)();
}

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// The zero-run tokens of d: a run of r zeros is 2r - 1, a nonzero value v is 2 zigzag(v).
void write_tokens(const std::vector<std::int64_t>& d, Packed* out) {
  out->Clear();
  out->Reserve(static_cast<int>(d.size()));
  std::uint64_t zeros = 0;
  for (const std::int64_t v : d) {
    if (v == 0) {
      ++zeros;
      continue;
    }
    if (zeros > 0) out->Add(2 * zeros - 1);
    zeros = 0;
    const std::uint64_t zigzag =
        (static_cast<std::uint64_t>(v) << 1) ^ static_cast<std::uint64_t>(v >> 63);
    out->Add(2 * zigzag);
  }
  if (zeros > 0) out->Add(2 * zeros - 1);
}

// The inverse of write_tokens, exactly count values into d; empty or why not.
std::string read_tokens(const Packed& tokens, std::size_t count, std::vector<std::int64_t>* d) {
  d->clear();
  d->reserve(count);
  for (const std::uint64_t u : tokens) {
    if (u == 0) return "a token 0 (neither a zero run nor a value)";
    if (u % 2 == 1) {
      const std::uint64_t zeros = u / 2 + 1;
      if (zeros > count - d->size()) return "more values than " + std::to_string(count);
      d->insert(d->end(), static_cast<std::size_t>(zeros), 0);
    } else {
      if (d->size() == count) return "more values than " + std::to_string(count);
      const std::uint64_t zigzag = u / 2;
      d->push_back(static_cast<std::int64_t>(zigzag >> 1) ^ -static_cast<std::int64_t>(zigzag & 1));
    }
  }
  if (d->size() != count)
    return std::to_string(d->size()) + " values, expected " + std::to_string(count);
  return "";
}

// First channel of field f.
int first_channel(int f) {
  int c = 0;
  for (int g = 0; g < f; ++g) c += kLayout[g].width;
  return c;
}

}  // namespace

double channel_step(int c) {
  for (const Field& f : kLayout) {
    if (c < f.width) return f.step;
    c -= f.width;
  }
  return 0.0;
}

std::string channel_name(int c) {
  for (const Field& f : kLayout) {
    if (c < f.width) return std::string(f.name) + "[" + std::to_string(c) + "]";
    c -= f.width;
  }
  return "channel " + std::to_string(c);
}

std::string encode(const Samples& in, double dt, dlc::v1::CompactTrajectory* out) {
  out->Clear();
  const std::size_t n = in.size();
  auto fail = [out](const std::string& why) {
    out->Clear();
    return "compact trajectory: " + why;
  };
  if (n == 0) return fail("no samples");
  if (n > kMaxSamples)
    return fail(std::to_string(n) + " samples, more than " + std::to_string(kMaxSamples));
  if (in.contact_mask.size() != n || in.values.size() != n * kChannels)
    return fail("inconsistent sample arrays");
  if (!(dt > 0) || !std::isfinite(dt)) return fail("dt " + num(dt) + " is not positive");
  for (std::size_t i = 0; i + 1 < n; ++i)
    if (in.t[i] != static_cast<double>(i) * dt)
      return fail("sample " + std::to_string(i) + ": t = " + num(in.t[i]) +
                  " s is not exactly i * dt");
  if (!std::isfinite(in.t[n - 1])) return fail("the last sample's t is not finite");
  std::vector<std::int64_t> differences;
  out->set_sample_count(static_cast<std::uint32_t>(n));
  out->set_t_last(in.t[n - 1]);
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i + 1;
    while (j < n && in.contact_mask[j] == in.contact_mask[i]) ++j;
    out->add_contact_runs(in.contact_mask[i]);
    out->add_contact_runs(static_cast<std::uint32_t>(j - i));
    i = j;
  }
  for (int f = 0; f < kFields; ++f) {
    const Field& field = kLayout[f];
    differences.resize(n * static_cast<std::size_t>(field.width));
    std::int64_t* d = differences.data();
    const int c0 = first_channel(f);
    for (int ch = 0; ch < field.width; ++ch) {
      const int c = c0 + ch;
      std::int64_t k1 = 0, k2 = 0;  // k of the previous two samples
      for (std::size_t i = 0; i < n; ++i) {
        const double x = in.values[i * kChannels + static_cast<std::size_t>(c)];
        if (!std::isfinite(x))
          return fail("sample " + std::to_string(i) + ": " + channel_name(c) + " = " + num(x) +
                      " is not finite");
        const double r = std::round(x / field.step);  // half away from zero
        if (!(std::abs(r) <= static_cast<double>(kMaxInteger)))
          return fail("sample " + std::to_string(i) + ": " + channel_name(c) + " = " + num(x) +
                      " is beyond the range +-" + num(field.step * kMaxInteger) + " of step " +
                      num(field.step));
        const auto k = static_cast<std::int64_t>(r);
        // d_0 = k_0, d_1 = k_1 - k_0, d_i = k_i - 2 k_{i-1} + k_{i-2}.
        *d++ = i == 0 ? k : (i == 1 ? k - k1 : k - 2 * k1 + k2);
        k2 = k1;
        k1 = k;
      }
    }
    write_tokens(differences, mutable_packed(out, f));
  }
  return "";
}

std::string decode(const dlc::v1::CompactTrajectory& in, double dt, Samples* out) {
  *out = Samples{};
  auto fail = [out](const std::string& why) {
    *out = Samples{};
    return "compact trajectory: " + why;
  };
  const std::uint64_t n = in.sample_count();
  if (n == 0) return fail("sample_count is 0");
  if (n > kMaxSamples)
    return fail("sample_count " + std::to_string(n) + " is more than " +
                std::to_string(kMaxSamples));
  if (!(dt > 0) || !std::isfinite(dt)) return fail("dt " + num(dt) + " is not positive");
  if (!std::isfinite(in.t_last())) return fail("t_last is not finite");
  if (in.contact_runs_size() % 2 != 0) return fail("contact_runs has an odd number of values");
  std::uint64_t covered = 0;
  for (int r = 0; r < in.contact_runs_size(); r += 2) {
    const std::uint32_t length = in.contact_runs(r + 1);
    if (length == 0) return fail("contact run " + std::to_string(r / 2) + " has length 0");
    covered += length;
    if (covered > n) break;
  }
  if (covered != n)
    return fail("contact_runs cover " + std::string(covered > n ? "more than " : "") +
                std::to_string(covered) + " samples, not sample_count " + std::to_string(n));

  Samples s;
  s.t.resize(n);
  for (std::uint64_t i = 0; i + 1 < n; ++i) s.t[i] = static_cast<double>(i) * dt;
  s.t[n - 1] = in.t_last();
  s.contact_mask.reserve(n);
  for (int r = 0; r < in.contact_runs_size(); r += 2)
    s.contact_mask.insert(s.contact_mask.end(), in.contact_runs(r + 1), in.contact_runs(r));
  s.values.resize(n * kChannels);
  std::vector<std::int64_t> differences;
  for (int f = 0; f < kFields; ++f) {
    const Field& field = kLayout[f];
    const std::size_t count = n * static_cast<std::size_t>(field.width);
    if (std::string e = read_tokens(packed(in, f), count, &differences); !e.empty())
      return fail(std::string(field.name) + ": " + e + " (" + std::to_string(field.width) + " x " +
                  std::to_string(n) + ")");
    const std::int64_t* d = differences.data();
    const int c0 = first_channel(f);
    for (int ch = 0; ch < field.width; ++ch) {
      const int c = c0 + ch;
      std::int64_t k1 = 0, k2 = 0;
      for (std::uint64_t i = 0; i < n; ++i) {
        const std::int64_t di = *d++;
        // |prediction| <= 3 * kMaxInteger, so a d beyond 4 * kMaxInteger cannot land in range
        // (and checking it first keeps the sum from overflowing).
        if (di > 4 * kMaxInteger || di < -4 * kMaxInteger)
          return fail(channel_name(c) + " of sample " + std::to_string(i) +
                      " leaves the 32-bit range (corrupt data)");
        const std::int64_t prediction = i == 0 ? 0 : (i == 1 ? k1 : 2 * k1 - k2);
        const std::int64_t k = prediction + di;
        if (k > kMaxInteger || k < -kMaxInteger)
          return fail(channel_name(c) + " of sample " + std::to_string(i) +
                      " leaves the 32-bit range (corrupt data)");
        s.values[i * kChannels + static_cast<std::uint64_t>(c)] =
            static_cast<double>(k) * field.step;
        k2 = k1;
        k1 = k;
      }
    }
  }
  *out = std::move(s);
  return "";
}

std::string expand(const dlc::v1::CompactTrajectory& in, double dt,
                   google::protobuf::RepeatedPtrField<dlc::v1::Sample>* out) {
  out->Clear();
  Samples s;
  if (std::string e = decode(in, dt, &s); !e.empty()) return e;
  const std::size_t n = s.size();
  out->Reserve(static_cast<int>(n));
  for (std::size_t i = 0; i < n; ++i) {
    dlc::v1::Sample* x = out->Add();
    x->set_t(s.t[i]);
    x->set_contact_mask(s.contact_mask[i]);
    const double* v = s.values.data() + i * kChannels;
    for (int f = 0; f < kFields; ++f) {
      auto* dst = sample_field(x, f);
      dst->Resize(kLayout[f].width, 0.0f);
      float* p = dst->mutable_data();
      for (int ch = 0; ch < kLayout[f].width; ++ch) p[ch] = static_cast<float>(*v++);
    }
  }
  return "";
}

std::string expand_response(dlc::v1::PlanResponse* response) {
  if (!response->has_trajectory() || !response->trajectory().has_compact()) return "";
  const dlc::v1::Trajectory& tr = response->trajectory();
  if (tr.samples_size() > 0)
    return "compact trajectory: the trajectory carries both samples and compact";
  google::protobuf::RepeatedPtrField<dlc::v1::Sample> samples;
  if (std::string e = expand(tr.compact(), tr.dt(), &samples); !e.empty()) return e;
  dlc::v1::Trajectory* mt = response->mutable_trajectory();
  mt->mutable_samples()->Swap(&samples);
  mt->clear_compact();
  return "";
}

}  // namespace dlc::compact
