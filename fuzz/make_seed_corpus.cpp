// dlc_fuzz_seeds OUT_DIR: writes the seed corpus of the fuzz targets, OUT_DIR/<target>/<name>
// (the committed one: dlc_fuzz_seeds fuzz/corpus). The datagram and reassembler seeds are
// programs in the formats of fuzz_formats.hpp (valid traffic, replays, damage, eviction, memory
// bounds); the request seeds are PlanRequests as dlc_client sends them for every motion of the
// catalogue (with and without terrain, heading, obstacles) and a few bad ones; the response seeds
// are a real plan of the default vertical jump, cut to its first samples so that the files stay
// small, and the answers without a plan; the lowlevel seeds are RobotIO datagrams of the
// low-level protocol, valid and damaged. Deterministic: the same build writes the same files.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <stdexcept>

#include "dlc.pb.h"
#include "dlc/plan_file.hpp"
#include "dlc/planner.hpp"
#include "dlc_cli/options.hpp"
#include "dlc_cli/output_paths.hpp"
#include "dlc_proto/compact_trajectory.hpp"
#include "dlc_protocol/chunker.hpp"
#include "dlc_protocol/framing.hpp"
#include "dlc_robot/lowlevel_protocol.hpp"
#include "dlc_server/plan_encoding.hpp"
#include "fuzz_formats.hpp"
#include "fuzz_input.hpp"

namespace {

namespace fs = std::filesystem;
using dlc::protocol::MessageType;
using dlc_fuzz::FuzzOutput;

std::size_t files_written = 0;

void write(const fs::path& dir, const std::string& name, const std::string& bytes) {
  fs::create_directories(dir);
  std::ofstream f(dir / name, std::ios::binary | std::ios::trunc);
  f << bytes;
  if (!f) throw std::runtime_error("cannot write " + (dir / name).string());
  ++files_written;
}

std::string as_string(const dlc::protocol::Bytes& b) {
  return std::string(b.begin(), b.end());
}

// ---- fuzz_datagram -----------------------------------------------------------------------------

FuzzOutput datagram_options(std::size_t max_datagram, std::uint8_t window_words_minus_one,
                            std::uint8_t max_senders_minus_one) {
  FuzzOutput o;
  o.in_range(dlc::protocol::kMinDatagram, max_datagram)
      .u8(window_words_minus_one)
      .u8(max_senders_minus_one);
  return o;
}

void sealed(FuzzOutput& o, std::uint8_t sender_minus_one, std::uint8_t sequence_mode,
            std::uint64_t sequence, std::uint8_t type, std::uint64_t request_id,
            std::uint16_t index, std::uint16_t count, const std::string& payload,
            std::uint8_t damage = dlc_fuzz::kDamageNone, std::uint16_t damage_arg = 0) {
  o.u8(dlc_fuzz::kSealedDatagram).u8(sender_minus_one).u64(1767225600000000ull).u8(sequence_mode);
  if (sequence_mode == dlc_fuzz::kSequenceRaw) o.u64(sequence);
  if (sequence_mode == dlc_fuzz::kSequenceNext) o.u8(static_cast<std::uint8_t>(sequence));
  o.u8(type).u64(request_id).u16(index).u16(count).blob(payload).u8(damage);
  if (damage == dlc_fuzz::kDamageFlip) o.u16(damage_arg).u8(0x40);
  if (damage == dlc_fuzz::kDamageTruncate) o.u16(damage_arg);
  if (damage == dlc_fuzz::kDamageAppend) o.blob(std::string(damage_arg, 'x'));
  if (damage == dlc_fuzz::kDamageVersion) o.u8(static_cast<std::uint8_t>(damage_arg));
}

void raw(FuzzOutput& o, const std::string& bytes) {
  o.u8(dlc_fuzz::kRawDatagram).blob(bytes);
}

void datagram_seeds(const fs::path& dir) {
  const auto key = dlc_fuzz::fuzz_key();
  {  // a client's traffic: request, acks, status; then a replay and sequence 0
    FuzzOutput o = datagram_options(1400, 15, 2);
    dlc::v1::PlanRequest r;
    r.set_request_id(77);
    r.set_motion("front_jump");
    sealed(o, 0, dlc_fuzz::kSequenceRaw, 1, 1, 77, 0, 1, r.SerializeAsString());
    sealed(o, 0, dlc_fuzz::kSequenceNext, 1, 3, 77, 0, 1, "\x08\x4d\x10\x03");
    sealed(o, 0, dlc_fuzz::kSequenceNext, 1, 4, 78, 0, 1, "\x08\x4e");
    sealed(o, 0, dlc_fuzz::kSequenceAgain, 0, 4, 78, 0, 1, "\x08\x4e");
    sealed(o, 0, dlc_fuzz::kSequenceZero, 0, 1, 77, 0, 1, "");
    write(dir, "client_traffic", o.str());
  }
  {  // the server's chunked answer, out of order, with one chunk index out of range
    FuzzOutput o = datagram_options(200, 15, 3);
    const auto chunks = dlc::protocol::split_message(std::string(500, 'r'), 200);
    for (std::size_t i = chunks.size(); i-- > 0;)
      sealed(o, 1, dlc_fuzz::kSequenceRaw, 10 + i, 2, 5, static_cast<std::uint16_t>(i),
             static_cast<std::uint16_t>(chunks.size()), chunks[i]);
    sealed(o, 1, dlc_fuzz::kSequenceNext, 1, 2, 5, 9, 4, "late");
    sealed(o, 1, dlc_fuzz::kSequenceNext, 1, 2, 5, 0, 0, "");
    write(dir, "chunked_out_of_order", o.str());
  }
  {  // the replay window's edges: far ahead, just inside, just outside, again
    FuzzOutput o = datagram_options(1400, 0, 0);  // 64-sequence window, one sender
    for (const std::uint64_t s : {1000ull, 937ull, 936ull, 1000ull, 999ull, 1064ull, 1001ull})
      sealed(o, 0, dlc_fuzz::kSequenceRaw, s, 4, s, 0, 1, "");
    sealed(o, 0, dlc_fuzz::kSequenceRaw, std::numeric_limits<std::uint64_t>::max(), 4, 1, 0, 1, "");
    write(dir, "window_edges", o.str());
  }
  {  // more senders than remembered: the least recently active one is forgotten
    FuzzOutput o = datagram_options(1400, 15, 1);  // two senders
    for (std::uint8_t s = 0; s < 5; ++s) sealed(o, s, dlc_fuzz::kSequenceRaw, 5, 4, s, 0, 1, "");
    for (std::uint8_t s = 0; s < 5; ++s) sealed(o, s, dlc_fuzz::kSequenceAgain, 0, 4, s, 0, 1, "");
    write(dir, "sender_eviction", o.str());
  }
  {  // damage: a flipped bit anywhere, truncation, trailing bytes, another version, oversize
    FuzzOutput o = datagram_options(300, 15, 3);
    std::uint64_t seq = 1;
    for (const std::uint16_t at : {0, 4, 5, 9, 13, 21, 29, 31, 33, 40, 77})
      sealed(o, 2, dlc_fuzz::kSequenceRaw, seq++, 1, 9, 0, 1, std::string(10, 'p'),
             dlc_fuzz::kDamageFlip, at);
    sealed(o, 2, dlc_fuzz::kSequenceRaw, seq++, 1, 9, 0, 1, "abc", dlc_fuzz::kDamageTruncate, 60);
    sealed(o, 2, dlc_fuzz::kSequenceRaw, seq++, 1, 9, 0, 1, "abc", dlc_fuzz::kDamageAppend, 3);
    sealed(o, 2, dlc_fuzz::kSequenceRaw, seq++, 1, 9, 0, 1, "abc", dlc_fuzz::kDamageVersion, 2);
    sealed(o, 2, dlc_fuzz::kSequenceRaw, seq++, 1, 9, 0, 1, std::string(400, 'o'));
    sealed(o, 2, dlc_fuzz::kSequenceRaw, seq++, 9, 9, 0, 1, "unknown type");
    sealed(o, 251, dlc_fuzz::kSequenceRaw, seq++, 1, 9, 0, 1, "session 0");
    write(dir, "damaged", o.str());
  }
  {  // raw bytes: real sealed datagrams, then garbage, short and foreign ones
    FuzzOutput o = datagram_options(1400, 15, 3);
    dlc::protocol::Sealer sealer(key, 3, 1);
    raw(o, as_string(sealer.seal(MessageType::status_request, 42, 0, 1, "\x08\x2a")));
    raw(o, as_string(sealer.seal(MessageType::plan_request, 43, 1, 2, std::string(100, 'q'))));
    auto forged = sealer.seal(MessageType::status_request, 44, 0, 1, "\x08\x2c");
    forged.back() ^= 1;
    raw(o, as_string(forged));
    raw(o, "");
    raw(o, "DLC");
    raw(o, "DLCP");
    raw(o, std::string("DLCP\x01\x01", 6) + std::string(62, '\0'));  // dlc.v1
    raw(o, std::string("DLCP\x02\x01", 6) + std::string(62, '\0'));
    raw(o, "GET / HTTP/1.1\r\nHost: robot\r\n\r\n");
    write(dir, "raw_bytes", o.str());
  }
}

// ---- fuzz_reassembler --------------------------------------------------------------------------

FuzzOutput reassembler_options(std::size_t max_datagram, std::size_t max_partials,
                               std::size_t max_bytes, std::size_t timeout_ms,
                               const std::vector<std::string>& messages) {
  FuzzOutput o;
  o.in_range(dlc::protocol::kMinDatagram, max_datagram)
      .in_range(1, max_partials)
      .in_range(0, max_bytes)
      .in_range(1, timeout_ms)
      .u8(static_cast<std::uint8_t>(messages.size() - 1));
  for (const std::string& m : messages) o.blob(m);
  return o;
}

std::string pattern(std::size_t n, char seed) {
  std::string s(n, '\0');
  for (std::size_t i = 0; i < n; ++i) s[i] = static_cast<char>(seed + 31 * i);
  return s;
}

void chunk(FuzzOutput& o, std::uint8_t message, std::uint16_t index) {
  o.u8(dlc_fuzz::kChunk).u8(message).u16(index);
}
void junk(FuzzOutput& o, std::uint8_t sender_minus_one, std::uint8_t type, std::uint64_t id,
          std::uint16_t index, std::uint16_t count, const std::string& payload) {
  o.u8(dlc_fuzz::kJunk).u8(sender_minus_one).u8(type).u64(id).u16(index).u16(count).blob(payload);
}

void reassembler_seeds(const fs::path& dir) {
  {  // the server's defaults: two messages, in order and reversed, then again (a retry)
    FuzzOutput o =
        reassembler_options(1400, 64, 16u << 20, 2000, {pattern(5000, 'a'), pattern(10, 'b')});
    o.u8(dlc_fuzz::kAllChunks).u8(0).u8(0);
    o.u8(dlc_fuzz::kAllChunks).u8(1).u8(1);
    o.u8(dlc_fuzz::kAllChunks).u8(0).u8(1);
    write(dir, "defaults_in_order", o.str());
  }
  {  // the smallest datagrams: many chunks, odd then even, duplicates, an empty message
    FuzzOutput o =
        reassembler_options(132, 64, 16u << 20, 2000, {pattern(700, 'c'), "", pattern(64, 'd')});
    chunk(o, 0, 3);
    chunk(o, 0, 3);
    o.u8(dlc_fuzz::kAllChunks).u8(0).u8(2);
    o.u8(dlc_fuzz::kAllChunks).u8(1).u8(0);
    o.u8(dlc_fuzz::kAllChunks).u8(2).u8(1);
    write(dir, "small_datagrams", o.str());
  }
  {  // a partial message evicted after the timeout, then completed by a retry
    FuzzOutput o = reassembler_options(400, 8, 1u << 20, 500, {pattern(2000, 'e')});
    chunk(o, 0, 0);
    chunk(o, 0, 2);
    o.u8(dlc_fuzz::kAdvance).u16(800);
    o.u8(dlc_fuzz::kExpire);
    o.u8(dlc_fuzz::kAllChunks).u8(0).u8(1);
    write(dir, "eviction", o.str());
  }
  {  // junk: inconsistent chunk counts, bad indices, oversize payloads, bounds reached
    FuzzOutput o = reassembler_options(300, 2, 4000, 2000, {pattern(1500, 'f')});
    chunk(o, 0, 1);
    junk(o, 1, 2, 9, 0, 5, pattern(200, 'g'));
    junk(o, 1, 2, 9, 1, 6, pattern(200, 'g'));
    junk(o, 2, 1, 1, 7, 3, "bad index");
    junk(o, 2, 1, 1, 0, 0, "zero count");
    junk(o, 3, 4, 2, 0, 2, pattern(400, 'h'));
    junk(o, 0, 2, 1, 0, 65535, "huge count");
    junk(o, 0, 2, 2, 0, 40, "");
    o.u8(dlc_fuzz::kAllChunks).u8(0).u8(0);
    write(dir, "junk_and_bounds", o.str());
  }
}

// ---- fuzz_request ------------------------------------------------------------------------------

void request_seeds(const fs::path& dir, const dlc::PlannerContext& ctx) {
  std::uint64_t id = 1;
  for (const std::string& motion : ctx.catalogue.names()) {
    dlc::v1::PlanRequest r;
    r.set_request_id(id++);
    r.set_motion(motion);
    r.set_use_library(true);
    r.set_seed(1);
    write(dir, motion, r.SerializeAsString());
  }
  dlc::v1::PlanRequest r;
  r.set_request_id(id++);
  r.set_motion("front_jump");
  r.mutable_target()->set_x(0.5);
  r.mutable_target()->set_z(0.3);
  r.mutable_target()->set_pitch(0);
  r.set_deadline_ms(500);
  write(dir, "front_jump_target", r.SerializeAsString());
  r.set_trajectory_encoding(dlc::v1::TRAJECTORY_ENCODING_COMPACT_V1);
  write(dir, "front_jump_target_compact", r.SerializeAsString());
  r.set_trajectory_encoding(dlc::v1::TRAJECTORY_ENCODING_SAMPLES);

  r.Clear();
  r.set_request_id(id++);
  r.set_motion("vertical_jump");
  r.mutable_target()->set_apex(0.7);
  auto* terrain = r.mutable_terrain();
  terrain->set_heading(0.3);
  auto* o = terrain->add_obstacles();
  o->set_u_min(-1.5);
  o->set_u_max(-1.4);
  o->set_z_min(0);
  o->set_z_max(1);
  write(dir, "vertical_heading_obstacle", r.SerializeAsString());

  r.Clear();
  r.set_request_id(id++);
  r.set_motion("desk_jump");
  r.mutable_terrain()->set_ground_start(0);
  r.mutable_terrain()->set_ground_land(0.3);
  r.mutable_terrain()->set_edge(0.35);
  write(dir, "desk_terrain", r.SerializeAsString());

  r.Clear();
  r.set_request_id(id++);
  r.set_motion("side_jump");
  r.mutable_target()->set_y(-0.3);
  r.mutable_target()->set_roll(0);
  write(dir, "side_jump_left", r.SerializeAsString());

  r.Clear();
  r.set_request_id(id++);
  r.set_motion("front_jump");
  r.mutable_target()->set_x(std::nan(""));
  write(dir, "bad_nan_target", r.SerializeAsString());

  r.Clear();
  r.set_request_id(id++);
  r.set_motion("backflip");
  r.mutable_start()->set_z(0.3);
  for (int i = 0; i < 12; ++i) r.mutable_start()->add_q(0.1 * i);
  write(dir, "bad_start_state", r.SerializeAsString());
}

// ---- fuzz_response -----------------------------------------------------------------------------

// r with its samples as a compact trajectory (TRAJECTORY_ENCODING_COMPACT_V1), from their floats.
dlc::v1::PlanResponse compact_of(dlc::v1::PlanResponse r) {
  dlc::compact::Samples s;
  for (const auto& x : r.trajectory().samples()) {
    s.t.push_back(x.t());
    s.contact_mask.push_back(x.contact_mask());
    for (const auto* field : {&x.q(), &x.qd(), &x.tau_ff(), &x.com_pos(), &x.com_vel(),
                              &x.com_rpy(), &x.com_omega(), &x.foot_pos()})
      for (const float v : *field) s.values.push_back(v);
    // The whole-robot channels (plan/2), zeros where the sample has none.
    const std::pair<const google::protobuf::RepeatedField<float>*, int> whole[] = {
        {&x.whole_com_pos(), 3}, {&x.whole_com_vel(), 3}, {&x.h_ang(), 3}, {&x.grf(), 12}};
    for (const auto& [field, size] : whole)
      for (int k = 0; k < size; ++k) s.values.push_back(k < field->size() ? field->Get(k) : 0.0f);
  }
  auto* tr = r.mutable_trajectory();
  const std::string e = dlc::compact::encode(s, tr->dt(), tr->mutable_compact());
  if (!e.empty()) throw std::runtime_error("compact seed: " + e);
  tr->clear_samples();
  return r;
}

void response_seeds(const fs::path& dir, const dlc::PlannerContext& ctx) {
  const std::string motion = "vertical_jump";
  dlc::PlannerParameters params;
  params.seed = 1;
  const dlc::Plan plan =
      dlc::plan_jump(ctx, motion, ctx.catalogue.get(motion).default_target, params, nullptr);
  dlc::v1::PlanResponse full;
  dlc::server::encode_plan(ctx.model, plan, 1.0 / ctx.model.control_rate_hz, &full);
  full.set_request_id(7);
  full.set_schema_version(1);
  full.set_status(plan.feasible ? dlc::v1::STATUS_OK : dlc::v1::STATUS_INFEASIBLE_BEST_EFFORT);
  // Times differ from run to run; the seeds should not.
  full.mutable_summary()->set_solve_ms(0);
  full.mutable_summary()->set_queue_ms(0);
  full.mutable_summary()->set_server_ms(0);
  for (const int keep : {1, 2, 6}) {
    dlc::v1::PlanResponse r = full;
    auto* samples = r.mutable_trajectory()->mutable_samples();
    samples->DeleteSubrange(keep, samples->size() - keep);
    write(dir, motion + "_first_" + std::to_string(keep) + "_samples", r.SerializeAsString());
    write(dir, motion + "_first_" + std::to_string(keep) + "_samples_compact",
          compact_of(r).SerializeAsString());
  }
  write(dir, motion + "_compact", compact_of(full).SerializeAsString());
  dlc::v1::PlanResponse r = full;
  auto* samples = r.mutable_trajectory()->mutable_samples();
  samples->DeleteSubrange(0, samples->size() - 3);  // the last three: off the grid from t = 0
  write(dir, motion + "_last_3_samples", r.SerializeAsString());
  for (const auto& [name, status] :
       {std::pair<const char*, dlc::v1::Status>{"bad_request", dlc::v1::STATUS_BAD_REQUEST},
        {"busy", dlc::v1::STATUS_BUSY}}) {
    dlc::v1::PlanResponse answer;
    answer.set_request_id(8);
    answer.set_schema_version(1);
    answer.set_status(status);
    answer.set_error(std::string("seed: ") + name);
    write(dir, name, answer.SerializeAsString());
  }
}

// The low-level protocol's datagrams as SimRobotIO and dlc_sim serve send them, and damaged: one
// of each check of docs/lowlevel-protocol.md failing.
void lowlevel_seeds(const fs::path& dir) {
  namespace ll = dlc::robot::lowlevel;
  auto bytes = [](const ll::Buffer& b, std::size_t n) {
    return std::string(reinterpret_cast<const char*>(b.data()), n);
  };
  ll::Buffer buf;
  write(dir, "hello", bytes(buf, ll::encode_hello(1, &buf)));
  ll::SensorsMessage s;
  s.seq = 2;
  s.ack = 1;
  s.flags = ll::kFlagDamping | ll::kFlagLockstep;
  s.tick = 500;
  s.data.time = 1.0;
  for (int i = 0; i < dlc::robot::kJoints; ++i) {
    s.data.q[i] = (i % 3 == 0) ? 0.43 : (i % 3 == 1 ? -1.53 : 3.12);
    s.data.qd[i] = 0.01 * i;
    s.data.tau_est[i] = -0.5 + 0.1 * i;
  }
  s.data.accel = {0, 0, 9.81};
  const std::string sensors = bytes(buf, ll::encode_sensors(s, &buf));
  write(dir, "sensors", sensors);
  ll::CommandMessage c;
  c.seq = 3;
  c.ack = 2;
  for (int i = 0; i < dlc::robot::kJoints; ++i) {
    c.command.q_des[i] = (i % 3 == 0) ? 0.0 : (i % 3 == 1 ? -0.8 : 1.6);
    c.command.kp[i] = 60;
    c.command.kd[i] = 1.5;
    c.command.tau_ff[i] = 0.5;
  }
  const std::string command = bytes(buf, ll::encode_command(c, &buf));
  write(dir, "command", command);
  auto damaged = [&](const std::string& name, std::string d, std::size_t at, char v) {
    d[at] = v;
    write(dir, name, d);
  };
  write(dir, "short", command.substr(0, 15));
  damaged("bad_magic", command, 0, 'X');
  damaged("bad_version", command, 4, 2);
  damaged("bad_header_size", command, 6, 20);
  damaged("unknown_type", command, 5, 9);
  write(dir, "truncated", command.substr(0, command.size() - 1));
  write(dir, "trailing_byte", sensors + std::string(1, '\0'));
  damaged("reserved", sensors, 14, 1);
  damaged("sensor_flag", sensors, 20, 4);
  auto real = [&](const std::string& name, std::string d, std::size_t at, double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, 8);
    for (int k = 0; k < 8; ++k) d[at + k] = static_cast<char>(bits >> (8 * k));
    write(dir, name, d);
  };
  real("nan_q_des", command, 24, std::numeric_limits<double>::quiet_NaN());
  real("infinite_tau_ff", command, 408, std::numeric_limits<double>::infinity());
  real("infinite_accel", sensors, 408, -std::numeric_limits<double>::infinity());
  real("negative_kp", command, 216, -1.0);
  real("huge_kd", command, 312 + 8 * 11, 1e6);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Write the seed corpus of the fuzz targets, OUT_DIR/<target>/<name>"};
  dlc::cli::setup(app, "dlc_fuzz_seeds");
  std::string out_dir;
  app.add_option("OUT_DIR", out_dir, "where to write (the committed corpus: fuzz/corpus)")
      ->required();
  if (const auto rc = dlc::cli::parse(app, argc, argv)) return *rc;
  if (const std::string err = dlc::cli::prepare_output_dir("OUT_DIR", out_dir); !err.empty())
    return dlc::cli::bad_input("dlc_fuzz_seeds", err);
  try {
    const fs::path out = out_dir;
    const dlc::PlannerContext ctx = dlc::PlannerContext::load(dlc::default_data_dir());
    datagram_seeds(out / "datagram");
    reassembler_seeds(out / "reassembler");
    lowlevel_seeds(out / "lowlevel");
    request_seeds(out / "request", ctx);
    response_seeds(out / "response", ctx);
    std::printf("dlc_fuzz_seeds: %zu seed files written under %s\n", files_written,
                out.string().c_str());
  } catch (const std::exception& e) {
    std::cerr << "dlc_fuzz_seeds: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
