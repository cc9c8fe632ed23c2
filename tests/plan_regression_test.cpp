// Same seed, same plan: a few plans' decision vectors D_res against values stored when they were
// first computed (tests/data/plan_regression.json), so that a refactor that changes what the
// planner computes is seen. A deliberate change of the planner's numbers regenerates the file:
//   DLC_REGENERATE_PLAN_REGRESSION=1 build/bin/dlc_tests "[regression]"
// The cases are chosen to be robust across machines: the search's arithmetic is IEEE-exact, and
// a one-ulp difference of a math library function changes a D_res only when it flips a DE
// comparison, which in these short searches it does not.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dlc/premotion_library.hpp"
#include "dlc/target_sampling.hpp"
#include "dlc_cli/atomic_file.hpp"
#include "test_support.hpp"

namespace {

struct RegressionCase {
  std::string name, motion;
  bool warm = false;
  std::uint64_t seed = 1, target_seed = 0;  // target_seed 0: the default target
};

const std::vector<RegressionCase>& regression_cases() {
  static const std::vector<RegressionCase> cases = {
      {"vertical_jump cold, default target", "vertical_jump", false, 1, 0},
      {"front_jump cold, default target", "front_jump", false, 3, 0},
      {"rear_jump cold, drawn target", "rear_jump", false, 2, 5},
      {"backflip warm, default target", "backflip", true, 1, 0},
      {"side_jump warm, drawn target", "side_jump", true, 4, 7},
      {"yaw_spin warm, drawn target", "yaw_spin", true, 1, 3},
  };
  return cases;
}

dlc::Plan plan_case(const RegressionCase& c) {
  const dlc::PlannerContext& ctx = dlc_test::context();
  static const dlc::PremotionLibrary library =
      dlc::PremotionLibrary::load(dlc::PremotionLibrary::default_dir(), ctx.model.hash());
  const dlc::MotionSpec& spec = ctx.catalogue.get(c.motion);
  dlc::JumpRequest request = dlc::default_request(spec);
  if (c.target_seed != 0) {
    dlc::optim::Rng rng(c.target_seed);
    request = dlc::draw_request(spec, rng);
  }
  dlc::PlannerParameters params;
  params.seed = c.seed;
  if (c.warm) params.warm_start.library = &library;
  return dlc::plan_jump(ctx, c.motion, request, params, &dlc_test::pool());
}

const std::string kStore = std::string(DLC_SOURCE_DIR) + "/tests/data/plan_regression.json";

}  // namespace

TEST_CASE("Fixed seeds give the stored plans (D_res and generations)", "[planner][regression]") {
  if (const char* regen = std::getenv("DLC_REGENERATE_PLAN_REGRESSION"); regen && *regen == '1') {
    nlohmann::ordered_json out;
    out["note"] =
        "D_res of tests/plan_regression_test.cpp's cases; regenerate only for a deliberate "
        "change of the planner's numbers";
    for (const RegressionCase& c : regression_cases()) {
      const dlc::Plan p = plan_case(c);
      const auto d = p.d_res.to_array();
      out["cases"][c.name] = {{"feasible", p.feasible},
                              {"generations", p.stats.generations},
                              {"d_res", std::vector<double>(d.begin(), d.end())}};
    }
    dlc::cli::write_file_atomically(kStore, out.dump(2) + "\n");
    WARN("regenerated " << kStore);
    return;
  }
  std::ifstream f(kStore);
  REQUIRE(f);
  const nlohmann::json stored = nlohmann::json::parse(f);
  for (const RegressionCase& c : regression_cases()) {
    INFO(c.name);
    REQUIRE(stored.at("cases").contains(c.name));
    const nlohmann::json& s = stored.at("cases").at(c.name);
    const dlc::Plan p = plan_case(c);
    CHECK(p.feasible == s.at("feasible").get<bool>());
    CHECK(p.stats.generations == s.at("generations").get<std::size_t>());
    const auto d = p.d_res.to_array();
    const std::vector<double> expected = s.at("d_res").get<std::vector<double>>();
    REQUIRE(expected.size() == d.size());
    for (std::size_t k = 0; k < d.size(); ++k) {
      INFO("D_res[" << k << "]");
      CHECK(d[k] == Approx(expected[k]).margin(1e-9));
    }
  }
}
