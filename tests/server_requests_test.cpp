// Request fields over real UDP on loopback (an in-process server on an ephemeral port and the
// client library): start states (the planner plans from a standing start only) and beyond_range.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <set>

#include "dlc/jump_profile.hpp"
#include "dlc_client/plan_client.hpp"
#include "dlc_client/plan_conversion.hpp"
#include "dlc_server/plan_server.hpp"
#include "dlc_server/request_mapping.hpp"
#include "test_support.hpp"

namespace {

dlc::protocol::Key test_key() {
  dlc::protocol::Key k;
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(7 * i + 5);
  return k;
}

struct LoopbackServer {
  static dlc::server::ServerConfig config() {
    dlc::server::ServerConfig c;
    c.bind = "127.0.0.1";
    c.port = 0;
    c.solver_threads = 1;
    c.planner_threads = 2;
    return c;
  }
  LoopbackServer()
      : server(config(), test_key(),
               dlc::server::make_planner_solver(dlc_test::context(), config().planner_threads),
               dlc::server::make_request_preparer(dlc_test::context())) {
    server.start();
  }
  dlc::client::PlanClient client() const {
    dlc::client::ClientOptions o;
    o.host = "127.0.0.1";
    o.port = server.port();
    o.key = test_key();
    o.timeout = std::chrono::milliseconds(15000);
    return dlc::client::PlanClient(o);
  }
  dlc::server::PlanServer server;
};

// The standing start of a flat-ground motion: the stand height above the start ground.
dlc::v1::StartState standing_start(double ground_start = 0) {
  const dlc::PlannerContext& ctx = dlc_test::context();
  dlc::Terrain terrain;
  terrain.ground_start = ground_start;
  terrain.ground_land = ground_start;
  const dlc::JumpSetup stand = dlc::stand_setup(ctx.model, dlc::JumpPlane{0.0}, terrain);
  dlc::v1::StartState s;
  s.set_z(stand.start.z);
  for (int leg = 0; leg < dlc::kLegs; ++leg)
    for (int k = 0; k < 3; ++k) s.add_q(ctx.model.stand_joints[k]);
  return s;
}

dlc::v1::PlanRequest vertical_jump() {
  dlc::v1::PlanRequest r;
  r.set_motion("vertical_jump");
  r.mutable_target()->set_apex(0.6);
  r.set_seed(1);
  return r;
}

}  // namespace

TEST_CASE("loopback: a standing start state is planned, as without one", "[server][udp][start]") {
  LoopbackServer s;
  auto client = s.client();
  const auto without = client.plan(vertical_jump());
  REQUIRE(without.complete);
  REQUIRE(without.response.status() == dlc::v1::STATUS_OK);

  auto req = vertical_jump();
  *req.mutable_start() = standing_start();
  // What a robot standing still measures: a little off the nominal pose, within the tolerances.
  req.mutable_start()->set_x(0.004);
  req.mutable_start()->set_z(req.start().z() - 0.01);
  req.mutable_start()->set_pitch(0.02);
  req.mutable_start()->set_q(4, req.start().q(4) + 0.03);
  const auto with = client.plan(req);
  REQUIRE(with.complete);
  INFO(with.response.error());
  CHECK(with.response.status() == dlc::v1::STATUS_OK);
  // The same standing start: the same plan.
  CHECK(with.response.summary().fitness() == without.response.summary().fitness());
  CHECK(with.response.trajectory().SerializeAsString() ==
        without.response.trajectory().SerializeAsString());
  CHECK(dlc::client::verify_response(with.response, nullptr) == "");

  // Joint angles may be left out (the stand pose), and a raised start ground moves the height.
  dlc::v1::PlanRequest raised = vertical_jump();
  raised.mutable_terrain()->set_ground_start(0.1);
  raised.mutable_target()->set_apex(0.7);
  *raised.mutable_start() = standing_start(0.1);
  raised.mutable_start()->clear_q();
  const auto up = client.plan(raised);
  REQUIRE(up.complete);
  INFO(up.response.error());
  CHECK(up.response.status() == dlc::v1::STATUS_OK);
  CHECK(s.server.metrics().solves == 3);
}

TEST_CASE("loopback: a start state that is not standing is refused, naming the field",
          "[server][udp][start]") {
  LoopbackServer s;
  auto client = s.client();
  auto expect_refused = [&](const dlc::v1::StartState& start, const std::string& field,
                            const std::string& detail) {
    auto req = vertical_jump();
    *req.mutable_start() = start;
    const auto ex = client.plan(req);
    REQUIRE(ex.complete);
    INFO(ex.response.error());
    CHECK(ex.response.status() == dlc::v1::STATUS_BAD_REQUEST);
    CHECK_THAT(ex.response.error(), Catch::Contains(field));
    CHECK_THAT(ex.response.error(), Catch::Contains(detail));
    CHECK_THAT(ex.response.error(), Catch::Contains("standing start only"));
    CHECK(ex.response.trajectory().samples_size() == 0);
  };
  const dlc::v1::StartState stand = standing_start();
  auto moved = stand;
  moved.set_x(0.3);
  expect_refused(moved, "start.x = 0.300 m", "tolerance 0.020 m");
  auto sideways = stand;
  sideways.set_y(-0.05);
  expect_refused(sideways, "start.y = -0.050 m", "is not 0");
  auto crouched = stand;
  crouched.set_z(stand.z() - 0.08);
  expect_refused(crouched, "start.z = ", "is not the standing CoM height");
  // proto3: a start with only joint angles has z = 0, which is not standing.
  dlc::v1::StartState joints_only;
  for (const double q : stand.q()) joints_only.add_q(q);
  expect_refused(joints_only, "start.z = 0.000 m", "standing CoM height");
  auto pitched = stand;
  pitched.set_pitch(0.3);
  expect_refused(pitched, "start.pitch = 0.300 rad", "is not 0");
  auto turned = stand;
  turned.set_yaw(1.0);
  expect_refused(turned, "start.yaw", "tolerance 0.050 rad");
  auto knee = stand;
  knee.set_q(8, 0.9);
  expect_refused(knee, "start.q[8] (HR knee) = 0.900 rad", "stand pose's 1.600 rad");
  auto short_q = stand;
  short_q.mutable_q()->Resize(5, 0.0);
  {
    auto req = vertical_jump();
    *req.mutable_start() = short_q;
    const auto ex = client.plan(req);
    REQUIRE(ex.complete);
    CHECK(ex.response.status() == dlc::v1::STATUS_BAD_REQUEST);
    CHECK_THAT(ex.response.error(), Catch::Contains("start.q has 5 values, expected 12"));
  }
  auto not_finite = stand;
  not_finite.set_roll(std::numeric_limits<double>::quiet_NaN());
  {
    auto req = vertical_jump();
    *req.mutable_start() = not_finite;
    const auto ex = client.plan(req);
    REQUIRE(ex.complete);
    CHECK(ex.response.status() == dlc::v1::STATUS_BAD_REQUEST);
    CHECK_THAT(ex.response.error(), Catch::Contains("start.roll is not a finite number"));
  }
  CHECK(s.server.metrics().solves == 0);  // refused before taking a queue slot
  CHECK(s.server.metrics().bad_requests == 9);
}

TEST_CASE(
    "loopback: beyond_range plans a too-far target and answers it infeasible, naming the "
    "violated group",
    "[server][udp]") {
  LoopbackServer s;
  auto client = s.client();
  dlc::v1::PlanRequest req;
  req.set_motion("front_jump");
  req.mutable_target()->set_x(3.0);
  req.set_deadline_ms(10000);
  // Without the flag: refused, naming the range.
  auto ex = client.plan(req);
  REQUIRE(ex.complete);
  CHECK(ex.response.status() == dlc::v1::STATUS_BAD_REQUEST);
  CHECK_THAT(ex.response.error(), Catch::Contains("x = 3 is outside the range"));
  CHECK(s.server.metrics().solves == 0);

  req.set_beyond_range(true);
  ex = client.plan(req);
  REQUIRE(ex.complete);
  const auto& r = ex.response;
  INFO(r.error());
  // Planned to the end of its budget (or, on a very slow machine, to the deadline): best effort.
  CHECK((r.status() == dlc::v1::STATUS_INFEASIBLE_BEST_EFFORT ||
         r.status() == dlc::v1::STATUS_DEADLINE_EXCEEDED));
  CHECK_FALSE(r.summary().feasible());
  const std::set<std::string> groups = {"kinematic_reach", "configuration_space", "contact_force",
                                        "actuator_limits", "flight_clearance"};
  CHECK(groups.count(r.summary().violated_group()) == 1);
  CHECK_THAT(r.error(), Catch::Contains(r.summary().violated_group() + " violated"));
  CHECK(r.target().x() == 3.0);
  CHECK(r.trajectory().samples_size() > 0);  // the best effort is attached
  CHECK(s.server.metrics().solves == 1);
}
