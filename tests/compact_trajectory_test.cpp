// TRAJECTORY_ENCODING_COMPACT_V1 (proto/README.md, "Compact trajectory"): round trips within half
// a step, the README's worked example byte for byte, values it refuses to encode, and corrupt,
// truncated or inconsistent messages refused by the decoder without a crash.
#include "dlc_proto/compact_trajectory.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "dlc/plan_file.hpp"
#include "dlc_client/plan_conversion.hpp"
#include "dlc_server/plan_encoding.hpp"
#include "test_support.hpp"

namespace {

using dlc::compact::kChannels;

// n samples of smooth motion on every channel, with the last one closer than dt.
dlc::compact::Samples smooth_samples(std::size_t n, double dt, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  dlc::compact::Samples s;
  for (std::size_t i = 0; i < n; ++i) {
    s.t.push_back(i + 1 < n ? static_cast<double>(i) * dt : (static_cast<double>(i) - 0.4) * dt);
    s.contact_mask.push_back(i < n / 3 ? 15u : (i < n / 2 ? 12u : 0u));
    for (int c = 0; c < kChannels; ++c)
      s.values.push_back(2.0 * std::sin(0.01 * static_cast<double>(i) * (c + 1) + c) +
                         1e-3 * u(rng));
  }
  return s;
}

// Every value of b within half a step of a (plus the rounding of the doubles themselves).
void check_within_half_step(const dlc::compact::Samples& a, const dlc::compact::Samples& b) {
  REQUIRE(b.size() == a.size());
  REQUIRE(b.values.size() == a.values.size());
  CHECK(b.t == a.t);
  CHECK(b.contact_mask == a.contact_mask);
  double worst = 0;  // largest error in steps
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int c = 0; c < kChannels; ++c) {
      const double x = a.values[i * kChannels + c], y = b.values[i * kChannels + c];
      const double step = dlc::compact::channel_step(c);
      INFO("sample " << i << " " << dlc::compact::channel_name(c) << ": " << x << " -> " << y);
      REQUIRE(std::abs(y - x) <= step / 2 + 4e-16 * std::abs(x));
      worst = std::max(worst, std::abs(y - x) / step);
    }
  CHECK(worst <= 0.5 + 1e-6);
}

std::string packed_bytes(const dlc::v1::CompactTrajectory& m) {
  dlc::v1::CompactTrajectory q;
  *q.mutable_q() = m.q();  // packed: tag, length, varints
  return q.SerializeAsString();
}

}  // namespace

TEST_CASE("compact: smooth samples round-trip within half a step", "[compact]") {
  const double dt = 0.002;
  for (const std::size_t n : {std::size_t(1), std::size_t(2), std::size_t(3), std::size_t(611)}) {
    INFO(n << " samples");
    const auto in = smooth_samples(n, dt, static_cast<unsigned>(n));
    dlc::v1::CompactTrajectory m;
    REQUIRE(dlc::compact::encode(in, dt, &m) == "");
    CHECK(m.sample_count() == n);
    dlc::v1::CompactTrajectory parsed;
    REQUIRE(parsed.ParseFromString(m.SerializeAsString()));
    dlc::compact::Samples out;
    REQUIRE(dlc::compact::decode(parsed, dt, &out) == "");
    check_within_half_step(in, out);
  }
}

TEST_CASE("compact: large jumps and the ends of the range round-trip", "[compact]") {
  const double dt = 0.002;
  auto in = smooth_samples(40, dt, 3);
  // Channel 0 (q[0], step 1e-5) jumps between the ends of its range, channel 59 (foot_pos[11])
  // steps by metres, channel 24 (tau_ff[0], step 1e-4) from -2e5 to 2e5: second differences up
  // to 4 * (2^31 - 1).
  const double q_end = 1e-5 * 2147483647.0;
  for (std::size_t i = 0; i < in.size(); ++i) {
    in.values[i * kChannels + 0] = (i % 2 == 0 ? 1 : -1) * q_end;
    in.values[i * kChannels + 59] = (i % 3 == 0) ? 1234.5 : -987.25;
    in.values[i * kChannels + 24] = (i % 2 == 0 ? -1 : 1) * 2e5;
  }
  in.values[5 * kChannels + 1] = 0.5e-5;  // exactly half a step: away from zero
  in.values[6 * kChannels + 1] = -0.5e-5;
  dlc::v1::CompactTrajectory m;
  REQUIRE(dlc::compact::encode(in, dt, &m) == "");
  dlc::compact::Samples out;
  REQUIRE(dlc::compact::decode(m, dt, &out) == "");
  check_within_half_step(in, out);
  CHECK(out.values[0] == Approx(q_end).epsilon(1e-12));
  CHECK(out.values[kChannels] == Approx(-q_end).epsilon(1e-12));
}

TEST_CASE("compact: the worked example of proto/README.md, byte for byte", "[compact]") {
  // q[0] = 0.10000, 0.10012, 0.10024, 0.10035 rad -> k = 10000, 10012, 10024, 10035 ->
  // d = 10000, 12, 0, -1, then 44 zeros (q[1] .. q[11]) -> tokens 40000, 48, 1, 2, 87 ->
  // varints c0 b8 02 | 30 | 01 | 02 | 57.
  dlc::compact::Samples in;
  const double q0[] = {0.10000, 0.10012, 0.10024, 0.10035};
  for (int i = 0; i < 4; ++i) {
    in.t.push_back(i < 3 ? i * 0.002 : 0.0055);
    in.contact_mask.push_back(i < 2 ? 15u : 0u);
    for (int c = 0; c < kChannels; ++c) in.values.push_back(c == 0 ? q0[i] : 0.0);
  }
  dlc::v1::CompactTrajectory m;
  REQUIRE(dlc::compact::encode(in, 0.002, &m) == "");
  CHECK(m.sample_count() == 4);
  REQUIRE(m.contact_runs_size() == 4);
  CHECK(m.contact_runs(0) == 15);
  CHECK(m.contact_runs(1) == 2);
  CHECK(m.contact_runs(2) == 0);
  CHECK(m.contact_runs(3) == 2);
  CHECK(m.t_last() == 0.0055);
  REQUIRE(m.q_size() == 5);
  CHECK(m.q(0) == 40000);
  CHECK(m.q(1) == 48);
  CHECK(m.q(2) == 1);
  CHECK(m.q(3) == 2);
  CHECK(m.q(4) == 87);
  REQUIRE(m.foot_pos_size() == 1);
  CHECK(m.foot_pos(0) == 95);  // 48 zeros
  // Field 4, wire type 2 (tag 0x22), 7 bytes of varints.
  const std::string bytes = packed_bytes(m);
  const unsigned char want[] = {0x22, 0x07, 0xc0, 0xb8, 0x02, 0x30, 0x01, 0x02, 0x57};
  REQUIRE(bytes.size() == sizeof want);
  for (std::size_t i = 0; i < sizeof want; ++i)
    CHECK(static_cast<unsigned char>(bytes[i]) == want[i]);
  dlc::compact::Samples out;
  REQUIRE(dlc::compact::decode(m, 0.002, &out) == "");
  check_within_half_step(in, out);
  CHECK(out.values[3 * kChannels] == 10035 * 1e-5);  // k * step, in double
}

TEST_CASE("compact: values it cannot carry are refused with the sample and the channel",
          "[compact]") {
  const double dt = 0.002;
  dlc::v1::CompactTrajectory m;
  auto in = smooth_samples(10, dt, 1);
  in.values[4 * kChannels + 13] = std::numeric_limits<double>::quiet_NaN();
  CHECK(dlc::compact::encode(in, dt, &m) ==
        "compact trajectory: sample 4: qd[1] = nan is not finite");
  CHECK(m.ByteSizeLong() == 0);  // nothing half written

  in = smooth_samples(10, dt, 1);
  in.values[7 * kChannels + 26] = -std::numeric_limits<double>::infinity();
  CHECK(dlc::compact::encode(in, dt, &m) ==
        "compact trajectory: sample 7: tau_ff[2] = -inf is not finite");

  in = smooth_samples(10, dt, 1);
  in.values[2 * kChannels + 0] = 3e4;  // q beyond 21474.8 rad at 1e-5
  CHECK_THAT(dlc::compact::encode(in, dt, &m),
             Catch::StartsWith("compact trajectory: sample 2: q[0] = 30000 is beyond the range"));

  in = smooth_samples(10, dt, 1);
  in.t[3] += 1e-12;  // off the grid: the decoder would put it back on, so not lossless
  CHECK_THAT(dlc::compact::encode(in, dt, &m), Catch::Contains("sample 3: t = "));
  CHECK(dlc::compact::encode(dlc::compact::Samples{}, dt, &m) == "compact trajectory: no samples");
}

TEST_CASE("compact: inconsistent messages are refused, never crash", "[compact]") {
  const double dt = 0.002;
  const auto in = smooth_samples(50, dt, 2);
  dlc::v1::CompactTrajectory good;
  REQUIRE(dlc::compact::encode(in, dt, &good) == "");
  dlc::compact::Samples out;
  auto refused = [&](const dlc::v1::CompactTrajectory& m, const std::string& what) {
    const std::string e = dlc::compact::decode(m, dt, &out);
    INFO(e);
    CHECK_THAT(e, Catch::Contains(what));
    CHECK(out.size() == 0);
  };
  auto m = good;
  m.set_sample_count(0);
  refused(m, "sample_count is 0");
  m = good;
  m.set_sample_count(51);
  refused(m, "contact_runs cover 50 samples, not sample_count 51");
  m.set_contact_runs(m.contact_runs_size() - 1, m.contact_runs(m.contact_runs_size() - 1) + 1);
  refused(m, "q: 600 values, expected 612 (12 x 51)");
  m = good;
  m.set_sample_count(4000000000u);  // no allocation of that many samples
  refused(m, "sample_count 4000000000 is more than 32768");
  m = good;
  m.mutable_foot_pos()->RemoveLast();
  refused(m, "foot_pos: ");
  m = good;
  m.add_tau_ff(1);  // one zero more
  refused(m, "tau_ff: more values than 600");
  m = good;
  m.add_tau_ff(2);  // one value more
  refused(m, "tau_ff: more values than 600");
  m = good;
  m.add_com_vel(std::numeric_limits<std::uint64_t>::max());  // a run of 2^63 zeros
  refused(m, "com_vel: more values than 150");
  m = good;
  m.set_com_rpy(0, 0);
  refused(m, "com_rpy: a token 0");
  m = good;
  m.add_contact_runs(3);
  refused(m, "odd number");
  m = good;
  m.set_contact_runs(1, m.contact_runs(1) + 1);
  refused(m, "cover more than");
  m = good;
  m.set_contact_runs(1, 0);
  refused(m, "length 0");
  m = good;
  m.set_t_last(std::numeric_limits<double>::quiet_NaN());
  refused(m, "t_last is not finite");
  // The first token of qd[0] is its first value: make it 2^61 (beyond any sum), then 3 (2^31 - 1)
  // (within the first check, out of range as k).
  REQUIRE(good.qd(0) % 2 == 0);
  m = good;
  m.set_qd(0, 2 * (std::uint64_t(1) << 62));
  refused(m, "qd[0] of sample 0 leaves the 32-bit range");
  m = good;
  m.set_qd(0, 2 * (2 * std::uint64_t(3 * 2147483647ll)));
  refused(m, "qd[0] of sample 0 leaves the 32-bit range");
  CHECK(dlc::compact::decode(good, 0.0, &out) == "compact trajectory: dt 0 is not positive");
  REQUIRE(dlc::compact::decode(good, dt, &out) == "");
}

TEST_CASE("compact: truncated or bit-flipped bytes are refused, never crash", "[compact]") {
  const double dt = 0.002;
  dlc::v1::CompactTrajectory good;
  REQUIRE(dlc::compact::encode(smooth_samples(30, dt, 5), dt, &good) == "");
  const std::string bytes = good.SerializeAsString();
  // Every truncation: either protobuf refuses the bytes or the decoder does (counts no longer
  // match).
  for (std::size_t len = 0; len < bytes.size(); ++len) {
    dlc::v1::CompactTrajectory m;
    if (!m.ParseFromString(bytes.substr(0, len))) continue;
    dlc::compact::Samples out;
    INFO("truncated to " << len << " of " << bytes.size() << " bytes");
    CHECK(dlc::compact::decode(m, dt, &out) != "");
  }
  // Random bit flips: whatever parses decodes or is refused; decoded values stay in range.
  std::mt19937 rng(11);
  int decoded = 0, refused = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    std::string b = bytes;
    const std::size_t at = rng() % b.size();
    b[at] = static_cast<char>(b[at] ^ (1u << (rng() % 8)));
    dlc::v1::CompactTrajectory m;
    if (!m.ParseFromString(b)) continue;
    dlc::compact::Samples out;
    if (dlc::compact::decode(m, dt, &out).empty()) {
      ++decoded;
      for (int c = 0; c < kChannels; ++c)
        CHECK(std::abs(out.values[c]) <= dlc::compact::channel_step(c) * 2147483647.0);
    } else {
      ++refused;
    }
  }
  CHECK(refused > 0);
  CHECK(decoded > 0);  // a flipped low bit of a difference is still a valid message
}

TEST_CASE("compact: planned jumps, encoded by the server, within half a step of the plan file",
          "[compact][server]") {
  const dlc::PlannerContext& ctx = dlc_test::context();
  const double dt = 1.0 / ctx.model.control_rate_hz;
  for (const char* motion : {"vertical_jump", "backflip"}) {
    const dlc::Plan& plan = dlc_test::default_plan(motion);
    INFO(motion);
    dlc::v1::PlanResponse samples, compact;
    dlc::server::encode_plan(ctx.model, plan, dt, &samples);
    dlc::server::encode_plan(ctx.model, plan, dt, &compact,
                             dlc::v1::TRAJECTORY_ENCODING_COMPACT_V1);
    for (auto* r : {&samples, &compact}) {  // as the server sets them
      r->set_schema_version(1);
      r->set_status(dlc::v1::STATUS_OK);
    }
    REQUIRE(compact.trajectory().has_compact());
    CHECK(compact.trajectory().samples_size() == 0);
    CHECK_FALSE(samples.trajectory().has_compact());
    // Everything but the trajectory is the same message.
    auto a = samples, b = compact;
    a.clear_trajectory();
    b.clear_trajectory();
    CHECK(a.SerializeAsString() == b.SerializeAsString());
    const std::size_t plain = samples.ByteSizeLong(), small = compact.ByteSizeLong();
    INFO(plain << " bytes as samples, " << small << " compact");
    CHECK(small * 5 < plain);

    // The client's expansion: within half a step of the planner's doubles (plus float32).
    dlc::v1::PlanResponse parsed;
    REQUIRE(parsed.ParseFromString(compact.SerializeAsString()));
    REQUIRE(dlc::compact::expand_response(&parsed) == "");
    const auto want = dlc::plan_samples(ctx.model, plan, dt);
    REQUIRE(parsed.trajectory().samples_size() == static_cast<int>(want.size()));
    for (int i = 0; i < parsed.trajectory().samples_size(); ++i) {
      const auto& got = parsed.trajectory().samples(i);
      const auto& w = want[static_cast<std::size_t>(i)];
      REQUIRE(got.t() == w.t);
      auto near = [i](float g, double x, double step, const char* what) {
        INFO("sample " << i << " " << what << ": " << x << " -> " << g);
        CHECK(std::abs(g - x) <= step / 2 + 6e-8 * std::abs(x) + 1e-15);
      };
      for (int j = 0; j < 12; ++j) {
        near(got.q(j), w.q[j], 1e-5, "q");
        near(got.qd(j), w.qd[j], 1e-4, "qd");
        near(got.tau_ff(j), w.tau[j], 1e-4, "tau_ff");
        near(got.foot_pos(j), w.foot_pos[j / 3][j % 3], 1e-5, "foot_pos");
      }
      for (int j = 0; j < 3; ++j) {
        // The wire's com_* channels carry the plan's trunk frame (base_*).
        near(got.com_pos(j), w.base_pos[j], 1e-5, "com_pos");
        near(got.com_vel(j), w.base_vel[j], 1e-4, "com_vel");
        near(got.com_rpy(j), w.base_rpy[j], 1e-5, "com_rpy");
        near(got.com_omega(j), w.base_omega[j], 1e-4, "com_omega");
      }
    }
    CHECK(dlc::client::verify_response(compact, nullptr) == "");  // not expanded: decodes itself
    CHECK(dlc::client::verify_response(parsed, nullptr) == "");
  }
}

TEST_CASE("compact: a response that carries both forms, or a corrupt compact one, is refused",
          "[compact]") {
  const double dt = 0.002;
  dlc::v1::PlanResponse r;
  r.set_schema_version(1);
  r.set_status(dlc::v1::STATUS_OK);
  r.mutable_trajectory()->set_dt(dt);
  REQUIRE(dlc::compact::encode(smooth_samples(5, dt, 1), dt,
                               r.mutable_trajectory()->mutable_compact()) == "");
  auto both = r;
  both.mutable_trajectory()->add_samples();
  CHECK(dlc::compact::expand_response(&both) ==
        "compact trajectory: the trajectory carries both samples and compact");
  CHECK(dlc::client::verify_response(both, nullptr) ==
        "compact trajectory: the trajectory carries both samples and compact");
  auto corrupt = r;
  corrupt.mutable_trajectory()->mutable_compact()->add_q(2);
  const auto before = corrupt.SerializeAsString();
  CHECK_THAT(dlc::compact::expand_response(&corrupt), Catch::Contains("q: more values than 60"));
  CHECK(corrupt.SerializeAsString() == before);  // left as it was
  CHECK_THAT(dlc::client::verify_response(corrupt, nullptr),
             Catch::Contains("q: more values than 60"));
}
