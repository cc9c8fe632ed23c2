// Fuzz target: the server's decode path of a reassembled plan request. The bytes are parsed as a
// dlc.v1.PlanRequest and mapped to the planner's request exactly as the server's I/O thread does
// (dlc::server::map_request, behind make_planner_checker). Invariants: mapping never throws (an
// exception there would end the I/O thread), a refused request says why, and an accepted one is a
// known motion whose every number is finite and whose planner setup succeeds.
#include <cmath>
#include <exception>

#include "dlc.pb.h"
#include "dlc/planner.hpp"
#include "dlc_server/request_mapping.hpp"
#include "fuzz_input.hpp"

namespace {

const dlc::PlannerContext& context() {
  static const dlc::PlannerContext ctx = dlc::PlannerContext::load(dlc::default_data_dir());
  return ctx;
}

bool finite_request(const dlc::JumpRequest& r) {
  const dlc::Target& t = r.target;
  for (const double v : {t.x, t.y, t.z, t.roll, t.pitch, t.yaw})
    if (!std::isfinite(v)) return false;
  if (t.apex && !std::isfinite(*t.apex)) return false;
  if (r.heading && !std::isfinite(*r.heading)) return false;
  if (!std::isfinite(r.terrain.ground_start) || !std::isfinite(r.terrain.ground_land)) return false;
  if (r.terrain.edge && !std::isfinite(*r.terrain.edge)) return false;
  return r.terrain.validate().empty();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  context();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dlc::v1::PlanRequest request;
  if (!request.ParseFromArray(data, static_cast<int>(size))) return 0;  // malformed: dropped
  const dlc::PlannerContext& ctx = context();
  dlc::server::MappedRequest mapped;
  try {
    mapped = dlc::server::map_request(request, ctx);
  } catch (const std::exception& e) {
    DLC_FUZZ_CHECK(false, std::string("map_request threw: ") + e.what());
  }
  if (!mapped.error.empty()) return 0;  // answered STATUS_BAD_REQUEST with the reason
  DLC_FUZZ_CHECK(ctx.catalogue.contains(mapped.motion), "an unknown motion was accepted");
  DLC_FUZZ_CHECK(finite_request(mapped.request),
                 "an accepted request has a non-finite number or an inconsistent terrain");
  dlc::JumpSetup setup;
  const std::string err =
      dlc::make_jump_setup(ctx.model, ctx.catalogue.get(mapped.motion), mapped.request, &setup);
  DLC_FUZZ_CHECK(err.empty(), "an accepted request has no planner setup: " + err);
  return 0;
}
