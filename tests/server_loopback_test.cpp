// The plan server and the robot client over real UDP datagrams on loopback: an in-process server
// on an ephemeral port, the client library and the dlc_client / dlc_replay binaries.
#include <sys/stat.h>

#include <boost/asio.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <thread>

#include "dlc/plan_file.hpp"
#include "dlc/premotion_library.hpp"
#include "dlc_client/plan_client.hpp"
#include "dlc_client/plan_conversion.hpp"
#include "dlc_client/request_log.hpp"
#include "dlc_fault/fault_proxy.hpp"
#include "dlc_protocol/key_file.hpp"
#include "dlc_robot/trajectory.hpp"
#include "dlc_server/plan_server.hpp"
#include "loopback_support.hpp"
#include "test_support.hpp"

namespace {

using dlc::protocol::DropReason;
using dlc_test::client_options;
using dlc_test::key_a;
using dlc_test::loopback_config;
using dlc_test::vertical_jump_request;
using Server = dlc_test::LoopbackServer;

// A stand-in solver that takes 300 ms and answers best effort: enough to fill the queue.
dlc::v1::PlanResponse slow_solve(const dlc::v1::PlanRequest&, const dlc::server::PreparedRequest*,
                                 std::chrono::steady_clock::time_point) {
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  dlc::v1::PlanResponse r;
  r.set_status(dlc::v1::STATUS_INFEASIBLE_BEST_EFFORT);
  return r;
}

}  // namespace

// The largest |udp - offline| over the samples of the client's plan file and the planner's (both
// dlc.plan/2), in units of the
// allowed error of each key: half the compact encoding's step when compact (proto/README.md,
// "Compact trajectory"), else 0, plus float32 rounding and the plan file's shortest decimal of it
// (together at most 2^-23 relative) either way. <= 1 passes.
double worst_error(const nlohmann::ordered_json& udp, const nlohmann::ordered_json& offline,
                   bool compact, std::string* where) {
  struct Key {
    const char* udp;
    const char* offline;
    double step;
  };
  const Key keys[] = {{"q", "q", 1e-5},
                      {"qd", "qd", 1e-4},
                      {"tau", "tau", 1e-4},
                      {"base_pos", "base_pos", 1e-5},
                      {"base_vel", "base_vel", 1e-4},
                      {"base_rpy", "base_rpy", 1e-5},
                      {"base_omega", "base_omega", 1e-4},
                      {"foot_pos", "foot_pos", 1e-5},
                      {"com_pos", "com_pos", 1e-5},
                      {"com_vel", "com_vel", 1e-4},
                      {"h_ang", "h_ang", 1e-5},
                      {"grf", "grf", 1e-3}};
  double worst = 0;
  if (udp.at("samples").size() != offline.at("samples").size()) {
    *where = "sample counts differ";
    return 1e30;
  }
  for (std::size_t i = 0; i < udp.at("samples").size(); ++i) {
    const auto& a = udp.at("samples")[i];
    const auto& b = offline.at("samples")[i];
    if (a.at("t") != b.at("t") || a.at("contact") != b.at("contact")) {
      *where = "sample " + std::to_string(i) + ": t or contact differ";
      return 1e30;
    }
    for (const Key& k : keys) {
      const char* key = k.udp;
      const double step = k.step;
      auto flat = [](const nlohmann::ordered_json& v) {
        std::vector<double> out;
        for (const auto& x : v) {
          if (x.is_array())
            for (const auto& y : x) out.push_back(y.get<double>());
          else
            out.push_back(x.get<double>());
        }
        return out;
      };
      const auto x = flat(a.at(key)), y = flat(b.at(k.offline));
      if (x.size() != y.size()) {
        *where = "sample " + std::to_string(i) + ": " + key + " lengths differ";
        return 1e30;
      }
      for (std::size_t j = 0; j < x.size(); ++j) {
        const double allowed = (compact ? step / 2 : 0.0) + 1.2e-7 * std::abs(y[j]) + 1e-15;
        const double e = std::abs(x[j] - y[j]) / allowed;
        if (e > worst) {
          worst = e;
          *where = "sample " + std::to_string(i) + " " + key + "[" + std::to_string(j) + "]: udp " +
                   std::to_string(x[j]) + ", offline " + std::to_string(y[j]);
        }
      }
    }
  }
  return worst;
}

TEST_CASE("loopback: a plan round trip gives a verified plan the robot loader accepts",
          "[server][udp]") {
  Server s;
  dlc::client::PlanClient client(client_options(s.server.port(), key_a()));
  const dlc::PlannerContext& ctx = dlc_test::context();
  const auto offline = dlc::plan_to_json(ctx.model, dlc_test::default_plan("vertical_jump"),
                                         1.0 / ctx.model.control_rate_hz);
  std::size_t chunks[2] = {0, 0};
  for (const bool compact : {false, true}) {
    INFO((compact ? "compact" : "samples"));
    auto request = vertical_jump_request();
    request.set_trajectory_encoding(compact ? dlc::v1::TRAJECTORY_ENCODING_COMPACT_V1
                                            : dlc::v1::TRAJECTORY_ENCODING_SAMPLES);
    const auto ex = client.plan(request);
    REQUIRE(ex.complete);
    CHECK(ex.compact == compact);
    const auto& r = ex.response;
    CHECK(r.status() == dlc::v1::STATUS_OK);
    CHECK(r.schema_version() == 1);
    CHECK(r.motion() == "vertical_jump");
    CHECK(r.target().apex() == Approx(0.6));
    CHECK(r.summary().feasible());
    CHECK(ex.chunks > 1);  // a real multi-chunk response
    chunks[compact] = ex.chunks;
    CHECK_FALSE(r.trajectory().has_compact());  // expanded on arrival
    dlc::robot::JointTrajectory traj;
    REQUIRE(dlc::client::verify_response(r, &traj) == "");
    CHECK(traj.samples.size() == static_cast<std::size_t>(r.trajectory().samples_size()));

    dlc_test::TempDir dir("loopback_plan");
    const std::string path = dir.file("plan.json");
    const auto doc = dlc::client::response_to_plan_json(r);
    dlc_test::write_text(path, doc.dump(1));
    dlc::robot::JointTrajectory loaded;
    CHECK(dlc::robot::load_plan_file(path, &loaded) == "");
    CHECK(loaded.samples.size() == traj.samples.size());
    // The leg geometry and the body state reach the robot both ways, so its stance feedback
    // runs on plans from the server as on plan files from dlc_plan.
    for (const dlc::robot::JointTrajectory* t : {&traj, &loaded}) {
      CHECK(t->has_stance_model());
      CHECK(t->robot.geometry.thigh == Approx(ctx.model.l2));
      CHECK(t->robot.geometry.hip_offset[0] == Approx(ctx.model.hip_offset.x()));
      CHECK(t->robot.mass == Approx(ctx.model.mass));
    }
    const std::size_t mid = traj.samples.size() / 2;
    for (int k = 0; k < 3; ++k) {
      CHECK(traj.samples[mid].base_pos[k] == Approx(loaded.samples[mid].base_pos[k]).margin(1e-6));
      CHECK(traj.samples[mid].foot_pos[2][k] ==
            Approx(loaded.samples[mid].foot_pos[2][k]).margin(1e-6));
    }
    // Same seed, same plan as the planner called directly, and the samples the robot gets within
    // the encoding's stated error of the offline plan file's (float32 only, or half a step).
    CHECK(r.summary().fitness() == Approx(dlc_test::default_plan("vertical_jump").fitness));
    std::string where;
    const double worst = worst_error(doc, offline, compact, &where);
    INFO("worst " << worst << " of the allowed error at " << where);
    CHECK(worst <= 1.0);
  }
  CHECK(s.server.metrics().solves == 2);
  CHECK(chunks[1] * 3 < chunks[0]);  // compact: under a third of the datagrams
}

TEST_CASE("loopback: a client with the wrong key gets no answer and the drop is counted",
          "[server][udp]") {
  Server s;
  dlc::protocol::Key wrong = key_a();
  wrong[0] ^= 1;
  auto o = client_options(s.server.port(), wrong);
  o.timeout = std::chrono::milliseconds(700);
  dlc::client::PlanClient intruder(o);
  const auto ex = intruder.plan(vertical_jump_request());
  CHECK_FALSE(ex.complete);
  CHECK(ex.timed_out);
  CHECK(ex.attempts >= 2);  // it retried, and still nothing came back
  CHECK(s.server.metrics().datagrams_sent == 0);
  CHECK(s.server.metrics().requests == 0);

  dlc::client::PlanClient friendly(client_options(s.server.port(), key_a()));
  const auto st = friendly.status();
  REQUIRE(st.complete);
  // A key the server does not hold has a key id it does not know.
  CHECK(st.response.drops().at("unknown_key") == static_cast<std::uint64_t>(ex.attempts));
  CHECK(st.response.solves() == 0);
}

TEST_CASE("loopback: a retried request id is answered from the cache, not solved again",
          "[server][udp]") {
  Server s;
  dlc::client::PlanClient client(client_options(s.server.port(), key_a()));
  auto req = vertical_jump_request();
  req.set_request_id(0x1234abcd);
  const auto first = client.plan(req);
  REQUIRE(first.complete);
  const auto again = client.plan(req);
  REQUIRE(again.complete);
  CHECK(s.server.metrics().solves == 1);
  CHECK(s.server.metrics().cache_hits == 1);
  CHECK(again.response.SerializeAsString() == first.response.SerializeAsString());

  // The same id for a different request is refused, not answered with the old plan.
  auto other = req;
  other.mutable_target()->set_apex(0.7);
  const auto clash = client.plan(other);
  REQUIRE(clash.complete);
  CHECK(clash.response.status() == dlc::v1::STATUS_BAD_REQUEST);
  CHECK_THAT(clash.response.error(), Catch::Contains("already used"));
}

TEST_CASE("loopback: a full queue answers busy, and the client's retry gets served",
          "[server][udp]") {
  auto config = loopback_config();
  config.queue = 1;
  std::atomic<int> solves{0};
  auto slow = [&solves](const dlc::v1::PlanRequest&, const dlc::server::PreparedRequest*,
                        std::chrono::steady_clock::time_point) {
    ++solves;
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    dlc::v1::PlanResponse r;
    r.set_status(dlc::v1::STATUS_INFEASIBLE_BEST_EFFORT);
    r.set_error("fake solver");
    return r;
  };
  Server s(config, slow);
  std::vector<dlc::client::PlanExchange> results(3);
  std::vector<std::thread> threads;
  threads.reserve(3);
  for (int i = 0; i < 3; ++i)
    threads.emplace_back([&, i] {
      dlc::client::PlanClient c(client_options(s.server.port(), key_a()));
      results[i] = c.plan(vertical_jump_request());
    });
  for (auto& t : threads) t.join();
  int busy_answers = 0;
  for (const auto& r : results) {
    CHECK(r.complete);
    CHECK(r.response.status() == dlc::v1::STATUS_INFEASIBLE_BEST_EFFORT);
    busy_answers += r.busy_answers;
  }
  CHECK(busy_answers >= 1);
  CHECK(s.server.metrics().busy == static_cast<std::uint64_t>(busy_answers));
  CHECK(solves == 3);
}

TEST_CASE("loopback: bad requests are answered with the reason, and the server keeps serving",
          "[server][udp]") {
  Server s;
  dlc::client::PlanClient client(client_options(s.server.port(), key_a()));
  auto expect_bad = [&](const dlc::v1::PlanRequest& req, const std::string& mention) {
    const auto ex = client.plan(req);
    REQUIRE(ex.complete);
    CHECK(ex.response.status() == dlc::v1::STATUS_BAD_REQUEST);
    CHECK_THAT(ex.response.error(), Catch::Contains(mention));
    CHECK(ex.response.trajectory().samples_size() == 0);
  };
  auto req = vertical_jump_request();
  req.mutable_terrain()->set_ground_land(0.2);  // a higher landing ground without its edge
  expect_bad(req, "edge");
  req = vertical_jump_request();
  req.set_motion("moonwalk");
  expect_bad(req, "moonwalk");
  req = vertical_jump_request();
  req.mutable_target()->set_apex(5);
  expect_bad(req, "apex");
  req = vertical_jump_request();
  req.mutable_target()->set_x(std::nan(""));
  expect_bad(req, "target.x is not a finite number");
  req = vertical_jump_request();
  req.mutable_terrain()->set_heading(std::numeric_limits<double>::infinity());
  expect_bad(req, "terrain.heading is not a finite number");
  dlc::v1::PlanRequest turned;
  turned.set_motion("front_jump");
  turned.mutable_target()->set_y(0.2);
  turned.mutable_terrain()->set_heading(0);  // the target is off the requested plane
  expect_bad(turned, "off the jump plane");
  turned.mutable_target()->set_x(0.4);
  turned.mutable_terrain()->clear_heading();  // the plane through it: turned 0.46 rad
  expect_bad(turned, "outside its range (at most 0.35 rad)");
  dlc::v1::PlanRequest window;
  window.set_motion("front_jump");
  auto* o = window.mutable_terrain()->add_obstacles();
  o->set_u_min(0.3);
  o->set_u_max(0.2);  // empty interval
  o->set_z_min(0.0);
  o->set_z_max(0.1);
  expect_bad(window, "obstacle 0");
  CHECK(s.server.metrics().solves == 0);
  CHECK(s.server.metrics().bad_requests >= 8);
  // Still serving.
  const auto ok = client.plan(vertical_jump_request());
  REQUIRE(ok.complete);
  CHECK(ok.response.status() == dlc::v1::STATUS_OK);
  CHECK(s.server.metrics().solves == 1);
}

TEST_CASE("loopback: a platform motion gets its own terrain, as dlc_plan gives it",
          "[server][udp]") {
  Server s;
  dlc::client::PlanClient client(client_options(s.server.port(), key_a()));
  dlc::v1::PlanRequest req;
  req.set_motion("desk_jump");
  req.set_deadline_ms(10000);
  const auto ex = client.plan(req);
  REQUIRE(ex.complete);
  const auto& r = ex.response;
  REQUIRE(r.status() == dlc::v1::STATUS_OK);
  const dlc::PlannerContext& ctx = dlc_test::context();
  const dlc::MotionSpec& spec = ctx.catalogue.get("desk_jump");
  REQUIRE(r.has_terrain());
  CHECK(r.terrain().ground_start() == 0);
  CHECK(r.terrain().ground_land() == Approx(*spec.default_ground_land));
  REQUIRE(r.terrain().has_edge());
  CHECK(r.terrain().edge() == Approx(*spec.default_edge));
  CHECK(r.terrain().land_side() == 1);
  CHECK(r.terrain().heading() == 0);
  CHECK(r.terrain().plane() == "sagittal");
  CHECK(r.target().z() == Approx(spec.default_target.z + *spec.default_ground_land));

  // The same plan as the planner's on the motion's default request (same seed, cold).
  dlc::PlannerParameters params;
  params.seed = 1;
  const dlc::Plan direct =
      dlc::plan_jump(ctx, "desk_jump", dlc::default_request(spec), params, &dlc_test::pool());
  CHECK(r.summary().fitness() == Approx(direct.fitness));
  CHECK(r.summary().generations() == direct.stats.generations);

  // The plan file the client writes carries the terrain the simulator builds its scene from,
  // equal to the planner's own plan file.
  const auto mine = dlc::client::response_to_plan_json(r).at("terrain");
  const auto theirs = dlc::plan_to_json(ctx.model, direct, 0.002).at("terrain");
  CHECK(mine.at("plane") == theirs.at("plane"));
  CHECK(mine.at("ground_land").get<double>() == Approx(theirs.at("ground_land").get<double>()));
  CHECK(mine.at("edge").get<double>() == Approx(theirs.at("edge").get<double>()));
  CHECK(mine.at("land_side") == theirs.at("land_side"));
  CHECK(mine.at("heading").get<double>() == Approx(theirs.at("heading").get<double>()));
  for (int i = 0; i < 2; ++i)
    CHECK(mine.at("direction").at(i).get<double>() ==
          Approx(theirs.at("direction").at(i).get<double>()).margin(1e-12));
  CHECK(mine.at("obstacles").size() == 0);

  // A terrain in the request replaces the default (dlc_plan --ground-land 0): flat ground, the
  // default target on it.
  dlc::v1::PlanRequest flat;
  flat.set_motion("desk_jump");
  flat.mutable_terrain()->set_ground_land(0);
  const auto ex2 = client.plan(flat);
  REQUIRE(ex2.complete);
  INFO(ex2.response.error());
  CHECK(ex2.response.status() != dlc::v1::STATUS_BAD_REQUEST);
  CHECK(ex2.response.terrain().ground_land() == 0);
  CHECK_FALSE(ex2.response.terrain().has_edge());
  CHECK(ex2.response.target().z() == Approx(spec.default_target.z));
}

TEST_CASE("loopback: heading and obstacles reach the planner", "[server][udp]") {
  Server s;
  dlc::client::ClientOptions options = client_options(s.server.port(), key_a());
  options.timeout = std::chrono::milliseconds(30000);  // a cold front jump: ~1 s, more when loaded
  dlc::client::PlanClient client(options);
  dlc::v1::PlanRequest req;
  req.set_motion("front_jump");
  req.mutable_target()->set_x(0.5 * std::cos(0.3));
  req.mutable_target()->set_y(0.5 * std::sin(0.3));
  req.mutable_target()->set_z(0.28);
  req.mutable_terrain()->set_heading(0.3);
  auto* o = req.mutable_terrain()->add_obstacles();  // far off, a wall behind the robot
  o->set_u_min(-1.5);
  o->set_u_max(-1.4);
  o->set_z_min(0.0);
  o->set_z_max(1.0);
  const auto ex = client.plan(req);
  REQUIRE(ex.complete);
  INFO(ex.response.error());
  REQUIRE(ex.response.has_terrain());
  CHECK(ex.response.terrain().heading() == Approx(0.3));
  REQUIRE(ex.response.terrain().obstacles_size() == 1);
  CHECK(ex.response.terrain().obstacles(0).u_min() == Approx(-1.5));
  const auto j = dlc::client::response_to_plan_json(ex.response).at("terrain");
  CHECK(j.at("direction").at(0).get<double>() == Approx(std::cos(0.3)));
  CHECK(j.at("direction").at(1).get<double>() == Approx(std::sin(0.3)));
}

TEST_CASE("loopback: use_library warm-starts from the server's library and names the entry",
          "[server][udp]") {
  static const dlc::PremotionLibrary library = dlc::PremotionLibrary::load(
      dlc::PremotionLibrary::default_dir(), dlc_test::context().model.hash());
  const auto config = loopback_config();
  Server s(config,
           dlc::server::make_planner_solver(dlc_test::context(), config.planner_threads, &library));
  dlc::client::PlanClient client(client_options(s.server.port(), key_a()));
  dlc::v1::PlanRequest req;
  req.set_motion("front_jump");
  req.set_use_library(true);
  auto ex = client.plan(req);
  REQUIRE(ex.complete);
  CHECK(ex.response.summary().warm_start());
  CHECK(ex.response.summary().library_entry_id().rfind("front_jump/", 0) == 0);
  CHECK(dlc::client::response_to_plan_json(ex.response).at("stats").at("library_entry") ==
        ex.response.summary().library_entry_id());
  req.set_use_library(false);
  ex = client.plan(req);
  REQUIRE(ex.complete);
  CHECK_FALSE(ex.response.summary().warm_start());
  CHECK(ex.response.summary().library_entry_id().empty());
  CHECK(dlc::client::response_to_plan_json(ex.response).at("stats").at("library_entry").is_null());
}

TEST_CASE("loopback: lost chunks are re-requested and the plan still arrives", "[server][udp]") {
  Server s;
  dlc::fault::ProxyOptions po;
  po.server_port = s.server.port();
  po.to_client.loss = 0.2;  // a fifth of the server's datagrams lost (seeded)
  dlc::fault::FaultProxy proxy(po);
  proxy.start();
  dlc::client::PlanClient client(client_options(proxy.port(), key_a()));
  const auto ex = client.plan(vertical_jump_request());
  REQUIRE(ex.complete);
  CHECK(proxy.counts().to_client.dropped > 0);
  CHECK(ex.ack_requests >= 1);
  CHECK(ex.chunks_requested >= 1);
  CHECK(s.server.metrics().retransmitted_chunks >= ex.chunks_requested);
  CHECK(dlc::client::verify_response(ex.response, nullptr) == "");

  // The compact trajectory's dozen chunks, two fifths of them lost: re-requested the same way.
  po.to_client.loss = 0.4;
  dlc::fault::FaultProxy lossier(po);
  lossier.start();
  dlc::client::PlanClient compact_client(client_options(lossier.port(), key_a()));
  auto request = vertical_jump_request();
  request.set_trajectory_encoding(dlc::v1::TRAJECTORY_ENCODING_COMPACT_V1);
  const auto c = compact_client.plan(request);
  REQUIRE(c.complete);
  CHECK(c.compact);
  CHECK(lossier.counts().to_client.dropped > 0);
  CHECK(c.ack_requests >= 1);
  CHECK(dlc::client::verify_response(c.response, nullptr) == "");
  CHECK(c.response.trajectory().samples_size() == ex.response.trajectory().samples_size());
}

TEST_CASE("dlc_client and dlc_replay binaries against an in-process server", "[server][cli]") {
  Server s;
  dlc_test::TempDir dir("client_cli");
  const std::string key = dir.file("psk.key");
  dlc_test::write_text(key, dlc::protocol::key_to_hex(key_a()) + "\n");
  ::chmod(key.c_str(), 0600);
  const std::string server = "--server 127.0.0.1:" + std::to_string(s.server.port());
  const std::string plan = dir.file("plan.json"), log = dir.file("requests.log");
  auto run = dlc_test::run_tool(dir, "dlc_client",
                                "plan " + server + " --key-file '" + key +
                                    "' --motion vertical_jump --apex 0.6 --out '" + plan +
                                    "' --record '" + log + "' --execute dry-run");
  INFO(run.out << run.err);
  CHECK(run.exit_code == 0);
  CHECK_THAT(run.out, Catch::Contains("verified"));
  CHECK_THAT(run.out, Catch::Contains("no fault"));
  dlc::robot::JointTrajectory traj;
  CHECK(dlc::robot::load_plan_file(plan, &traj) == "");
  const auto records = dlc::client::read_records(log);
  REQUIRE(records.size() == 1);
  CHECK(records[0].request().motion() == "vertical_jump");

  ::chmod(key.c_str(), 0644);
  run = dlc_test::run_tool(dir, "dlc_client",
                           "plan " + server + " --key-file '" + key + "' --motion vertical_jump");
  CHECK(run.exit_code == 1);
  CHECK_THAT(run.err, Catch::Contains("chmod 600"));
  ::chmod(key.c_str(), 0600);

  run = dlc_test::run_tool(dir, "dlc_replay",
                           server + " --key-file '" + key + "' --log '" + log +
                               "' --rate max --no-plot --out '" + dir.file("replay") + "'");
  INFO(run.out << run.err);
  CHECK(run.exit_code == 0);
  CHECK_THAT(run.out, Catch::Contains("1 ok"));
  CHECK(std::filesystem::exists(dir.file("replay/replay.csv")));

  // --repeat: the log's one request three times, each with a fresh id (three solves, no cache hit).
  const auto solves_before = s.server.metrics().solves.load();
  run = dlc_test::run_tool(dir, "dlc_replay",
                           server + " --key-file '" + key + "' --log '" + log +
                               "' --rate max --repeat 3 --no-plot --out '" + dir.file("replay3") +
                               "'");
  INFO(run.out << run.err);
  CHECK(run.exit_code == 0);
  CHECK_THAT(run.out, Catch::Contains("requests        3 (1 in the log x 3"));
  CHECK_THAT(run.out, Catch::Contains("3: 3 ok"));
  CHECK_THAT(run.out, Catch::Contains("transport ms    p50"));
  CHECK(s.server.metrics().solves.load() == solves_before + 3);
  CHECK(dlc_test::read_text(dir.file("replay3/replay.csv")).find("\n2,vertical_jump,") !=
        std::string::npos);
}

TEST_CASE("dlc_client plan with terrain flags, bad requests, and the server still serving",
          "[server][cli]") {
  Server s;
  dlc_test::TempDir dir("client_terrain");
  const std::string key = dir.file("psk.key");
  dlc_test::write_text(key, dlc::protocol::key_to_hex(key_a()) + "\n");
  ::chmod(key.c_str(), 0600);
  const std::string base =
      "plan --server 127.0.0.1:" + std::to_string(s.server.port()) + " --key-file '" + key + "' ";
  // A platform motion without terrain flags: its own desk, in the plan file the client writes.
  const std::string desk = dir.file("desk.json");
  auto run = dlc_test::run_tool(
      dir, "dlc_client",
      base + "--motion desk_jump --deadline-ms 10000 --out '" + desk + "' --execute dry-run");
  INFO(run.out << run.err);
  CHECK(run.exit_code == 0);
  CHECK_THAT(run.out, Catch::Contains("terrain         ground 0.000 -> 0.300 m"));
  auto plan = nlohmann::json::parse(dlc_test::read_text(desk));
  CHECK(plan.at("terrain").at("ground_land").get<double>() == Approx(0.3));
  CHECK(plan.at("terrain").at("edge").get<double>() == Approx(0.35));
  CHECK(plan.at("target").at("z").get<double>() == Approx(0.58));
#ifdef DLC_HAVE_SIM
  // --execute sim without --out: the simulator runs the answer's plan in memory, on its desk.
  run = dlc_test::run_tool(dir, "dlc_client",
                           base + "--motion desk_jump --deadline-ms 10000 --execute sim");
  INFO(run.out << run.err);
  CHECK(run.exit_code == 0);
  CHECK_THAT(run.out, Catch::Contains("simulator       landed (landed upright)"));
#endif

  // --heading and --obstacles, as dlc_plan reads them.
  const std::string obstacles = dir.file("wall.json");
  dlc_test::write_text(obstacles, R"({"obstacles": [{"u": [-1.5, -1.4], "z": [0.0, 1.0]}]})");
  const std::string turned = dir.file("turned.json");
  run = dlc_test::run_tool(dir, "dlc_client",
                           base +
                               "--motion front_jump --x 0.47767 --y 0.14776 --heading 0.3 "
                               // A cold plan, about 1 s (more on a loaded machine): a long deadline
                               // gives the client a long timeout.
                               "--deadline-ms 20000 --obstacles '" +
                               obstacles + "' --no-library --out '" + turned + "'");
  INFO(run.out << run.err);
  CHECK(run.exit_code == 0);
  CHECK_THAT(run.out, Catch::Contains("warm start      none (--no-library)"));
  plan = nlohmann::json::parse(dlc_test::read_text(turned));
  CHECK(plan.at("terrain").at("heading").get<double>() == Approx(0.3));
  REQUIRE(plan.at("terrain").at("obstacles").size() == 1);
  CHECK(plan.at("terrain").at("obstacles")[0].at("u")[0].get<double>() == Approx(-1.5));

  // A bad obstacle file never leaves the client.
  dlc_test::write_text(obstacles, R"([{"u": [0.3, 0.2], "z": [0.0, 1.0]}])");
  run = dlc_test::run_tool(dir, "dlc_client",
                           base + "--motion front_jump --obstacles '" + obstacles + "'");
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, Catch::Contains("obstacles[0]: 'u' must be finite with min < max"));
  // Unknown motion and a landing ground without its edge: bad request from the server, exit 2.
  run = dlc_test::run_tool(dir, "dlc_client", base + "--motion moonwalk");
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.out, Catch::Contains("bad request"));
  CHECK_THAT(run.out, Catch::Contains("moonwalk"));
  run = dlc_test::run_tool(dir, "dlc_client", base + "--motion front_jump --ground-land 0.2");
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.out, Catch::Contains("edge"));
  // NaN is refused by the client itself (and by the server: see the loopback test above).
  run = dlc_test::run_tool(dir, "dlc_client", base + "--motion front_jump --x nan");
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, Catch::Contains("--x: expected a finite number, got 'nan'"));
  const std::uint64_t bad = s.server.metrics().bad_requests;
  CHECK(bad == 2);
  // Still serving.
  run = dlc_test::run_tool(dir, "dlc_client", base + "--motion vertical_jump");
  CHECK(run.exit_code == 0);
}

TEST_CASE("loopback: a request whose deadline passes in the queue is answered deadline exceeded",
          "[server][udp]") {
  Server s(loopback_config(), slow_solve);
  dlc::client::PlanExchange first, late;
  std::thread a([&] {
    dlc::client::PlanClient c(client_options(s.server.port(), key_a()));
    first = c.plan(vertical_jump_request());
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // the first one is solving
  dlc::client::PlanClient c(client_options(s.server.port(), key_a()));
  auto req = vertical_jump_request();
  req.set_deadline_ms(100);
  late = c.plan(req);
  a.join();
  REQUIRE(first.complete);
  REQUIRE(late.complete);
  CHECK(late.response.status() == dlc::v1::STATUS_DEADLINE_EXCEEDED);
  CHECK_THAT(late.response.error(), Catch::Contains("waited"));
  CHECK(s.server.metrics().solves == 1);
  CHECK(s.server.metrics().deadline_exceeded == 1);
}

TEST_CASE(
    "loopback: a request whose deadline the queue ahead would outlast is answered busy at once",
    "[server][udp]") {
  Server s(loopback_config(), slow_solve);  // one solver thread, a queue of 8
  {
    dlc::client::PlanClient c(client_options(s.server.port(), key_a()));
    REQUIRE(c.plan(vertical_jump_request()).complete);  // the server now knows a solve is ~300 ms
  }
  // Three long-deadline requests: one solving, two queued (about 600 ms of work ahead).
  std::vector<dlc::client::PlanExchange> queued(3);
  std::vector<std::thread> threads;
  threads.reserve(3);
  for (int i = 0; i < 3; ++i)
    threads.emplace_back([&, i] {
      dlc::client::PlanClient c(client_options(s.server.port(), key_a()));
      queued[i] = c.plan(vertical_jump_request());
    });
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  dlc::client::PlanClient c(client_options(s.server.port(), key_a()));
  auto req = vertical_jump_request();
  req.set_deadline_ms(400);
  const dlc::client::PlanExchange urgent = c.plan(req);
  for (auto& t : threads) t.join();
  for (const auto& q : queued) {
    CHECK(q.complete);
    CHECK(q.response.status() == dlc::v1::STATUS_INFEASIBLE_BEST_EFFORT);
  }
  // Admitted, it would have waited ~600 ms for a 400 ms deadline; it was told busy instead (and its
  // retries were served or refused once the queue had drained).
  CHECK(urgent.busy_answers >= 1);
  CHECK(s.server.metrics().busy >= 1);
}

TEST_CASE("dlc_server refuses bad start-up input with a clear message", "[server][cli]") {
  dlc_test::TempDir dir("server_cli");
  const std::string key = dir.file("psk.key");
  dlc_test::write_text(key, dlc::protocol::key_to_hex(key_a()) + "\n");
  ::chmod(key.c_str(), 0644);
  auto run = dlc_test::run_tool(dir, "dlc_server", "--port 0 --key-file '" + key + "'");
  CHECK(run.exit_code == 1);
  CHECK_THAT(run.err, Catch::Contains("lets group or others access the key"));
  const std::string empty = dir.file("empty.key");
  dlc_test::write_text(empty, "");
  ::chmod(empty.c_str(), 0600);
  run = dlc_test::run_tool(dir, "dlc_server", "--port 0 --key-file '" + empty + "'");
  CHECK(run.exit_code == 1);
  CHECK_THAT(run.err, Catch::Contains("empty"));
  const std::string config = dir.file("server.yaml");
  dlc_test::write_text(config, "port: 7600\nsolver_thread: 2\n");
  run = dlc_test::run_tool(dir, "dlc_server", "--config '" + config + "'");
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, Catch::Contains("unknown key 'solver_thread'"));
  run = dlc_test::run_tool(dir, "dlc_server", "--data-dir '" + dir.file("nowhere") + "'");
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, Catch::Contains("does not exist"));
  // A library that does not load stops the start-up (before the socket is bound).
  ::chmod(key.c_str(), 0600);
  std::filesystem::create_directories(dir.file("badlib"));
  std::string index =
      dlc_test::read_text(dlc::PremotionLibrary::index_path(dlc::PremotionLibrary::default_dir()));
  const auto at = index.find("front_jump/");
  REQUIRE(at != std::string::npos);
  index[at + index.substr(at).find('_') + 2] ^= 1;  // one digit of an entry id
  dlc_test::write_text(dir.file("badlib/index.yaml"), index);
  run = dlc_test::run_tool(
      dir, "dlc_server",
      "--port 0 --key-file '" + key + "' --library '" + dir.file("badlib") + "'");
  CHECK(run.exit_code == 1);
  CHECK_THAT(run.err, Catch::Contains("cannot use the pre-motion library"));
  CHECK_THAT(run.err, Catch::Contains("badlib/index.yaml"));
  run = dlc_test::run_tool(
      dir, "dlc_server",
      "--port 0 --key-file '" + key + "' --no-library --library '" + dir.file("badlib") + "'");
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, Catch::Contains("exclude each other"));
}

TEST_CASE("loopback: the planner stops at the request's deadline", "[server][udp]") {
  Server s;
  dlc::client::PlanClient client(client_options(s.server.port(), key_a()));
  dlc::v1::PlanRequest req;
  req.set_motion("backflip");
  // A cold back-flip needs ~70 generations (>100 ms); 20 ms stops it early, yet leaves a loaded
  // machine (ctest -j2 beside other builds) the time to start the solve: with 3 ms the deadline
  // sometimes passed in the queue (answered without planning, no stop_reason).
  req.set_deadline_ms(20);
  const auto ex = client.plan(req);
  REQUIRE(ex.complete);
  INFO(ex.response.error());
  // Either the solve started and stopped at the deadline, or (on a slow machine) the request was
  // still queued when its deadline ran out and was answered without planning.
  if (ex.response.summary().stop_reason().empty()) {
    CHECK(ex.response.status() == dlc::v1::STATUS_DEADLINE_EXCEEDED);
  } else {
    CHECK(ex.response.summary().stop_reason() == "deadline");
    CHECK(ex.response.summary().generations() < 30);
    if (!ex.response.summary().feasible())
      CHECK(ex.response.status() == dlc::v1::STATUS_DEADLINE_EXCEEDED);
  }
}
