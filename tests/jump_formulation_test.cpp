// The constraint and cost terms as lists: the default formulation names the planner's terms, a
// formulation without a term does not check (or count) it, a new term counts in its group (or in
// the fitness's cost), and the evaluation reports each term's share by name.
#include "dlc/jump_formulation.hpp"

#include <catch2/catch.hpp>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "dlc/jump_evaluation.hpp"
#include "dlc/jump_problem.hpp"
#include "test_support.hpp"

namespace {

using dlc::ConstraintGroup;
using dlc::TermSite;

// The default front jump rebuilt on the 2 ms grid, ready for evaluate_jump.
struct FrontJump {
  const dlc::PlannerContext& ctx = dlc_test::context();
  const dlc::MotionSpec& motion = ctx.catalogue.get("front_jump");
  const dlc::Plan& plan = dlc_test::default_plan("front_jump");
  dlc::JumpProblemOptions options = [] {
    dlc::JumpProblemOptions o;
    o.use_cspace = false;
    return o;
  }();
  dlc::JumpProblem problem{ctx.model, motion, plan.setup, nullptr, options};
  dlc::WholeBodyJump jump;
  dlc::Evaluation built;
  explicit FrontJump(const dlc::JumpWaypoints& w) {
    built = problem.evaluate(problem.encode(w), dlc::EvaluationOptions{}, &jump);
  }
  FrontJump() : FrontJump(dlc_test::default_plan("front_jump").d_res) {}
  dlc::Evaluation evaluate(const dlc::JumpFormulation* terms) const {
    return evaluate_in(plan.setup, terms);
  }
  // The same jump against another landing limit than the motion's.
  dlc::Evaluation evaluate(const dlc::JumpFormulation* terms, double max_pitch_rate) const {
    dlc::JumpSetup setup = plan.setup;
    setup.motion.max_touchdown_pitch_rate = max_pitch_rate;
    return evaluate_in(setup, terms);
  }
  dlc::Evaluation evaluate_in(const dlc::JumpSetup& setup,
                              const dlc::JumpFormulation* terms) const {
    dlc::EvaluationOptions opt;
    opt.formulation = terms;
    return dlc::evaluate_jump(ctx.model, setup, jump, opt);
  }
};

double one_per_second(const dlc::ConstraintContext&, const dlc::RobotState&) {
  return 1.0;
}
double leg_one_per_second(const dlc::ConstraintContext&, const dlc::LegState&) {
  return 1.0;
}
double one_per_jump(const dlc::JumpEventContext&) {
  return 1.0;
}

}  // namespace

TEST_CASE("the default formulation lists the planner's terms with their groups and sites",
          "[constraints][formulation]") {
  const dlc::JumpFormulation& f = dlc::default_jump_formulation();
  struct Row {
    std::string name;
    ConstraintGroup group;
    TermSite site;
  };
  const std::vector<Row> expected = {
      {"stance_reach", ConstraintGroup::kinematic_reach, TermSite::reach_failure},
      {"stance_configuration", ConstraintGroup::configuration, TermSite::stance_leg},
      {"contact_force", ConstraintGroup::contact_force, TermSite::stance_leg},
      {"actuator", ConstraintGroup::actuator, TermSite::stance_leg},
      {"swing_leg", ConstraintGroup::flight, TermSite::swing_leg},
      {"leg_obstacle", ConstraintGroup::flight, TermSite::swing_leg_near_touchdown},
      {"body_clearance", ConstraintGroup::flight, TermSite::body},
      {"landing_reach", ConstraintGroup::flight, TermSite::touchdown},
      {"touchdown_pitch_rate", ConstraintGroup::flight, TermSite::touchdown},
      {"touchdown_attitude", ConstraintGroup::flight, TermSite::touchdown},
  };
  REQUIRE(f.size() == static_cast<int>(expected.size()));
  for (int i = 0; i < f.size(); ++i) {
    INFO("term " << i);
    CHECK(f[i].name == expected[i].name);
    CHECK(f[i].group == expected[i].group);
    CHECK(f[i].site == expected[i].site);
    CHECK(f.find(expected[i].name) == i);
  }
  CHECK(f.find("no_such_term") == -1);
  // The site index lists the stance terms in the list's order.
  std::vector<std::string> stance;
  for (const std::uint8_t i : f.at(TermSite::stance_leg)) stance.emplace_back(f[i].name);
  CHECK(stance == std::vector<std::string>{"stance_configuration", "contact_force", "actuator"});
  // One cost: the stance legs' energy.
  REQUIRE(f.costs().size() == 1);
  CHECK(f.costs()[0].name == std::string(dlc::kEnergyCost));
  CHECK(f.costs()[0].site == TermSite::stance_leg);
  CHECK(f.costs().find("energy") == 0);
  CHECK(f.find("energy") == -1);  // not a constraint term
}

TEST_CASE("a formulation refuses duplicate names, a function for another site and a 17th term",
          "[constraints][formulation]") {
  dlc::JumpFormulation f = dlc::default_terms();
  CHECK_THROWS_AS(f.add(dlc::body_term("body_clearance", ConstraintGroup::flight, one_per_second)),
                  std::invalid_argument);
  dlc::ConstraintTerm wrong = dlc::body_term("wrong_site", ConstraintGroup::flight, one_per_second);
  wrong.site = TermSite::stance_leg;  // a leg site with a body function
  CHECK_THROWS_AS(f.add(wrong), std::invalid_argument);
  CHECK_THROWS_AS(f.add(dlc::body_term("", ConstraintGroup::flight, one_per_second)),
                  std::invalid_argument);
  static const char* const names[] = {"t0", "t1", "t2", "t3", "t4", "t5", "t6", "t7"};
  int added = 0;
  while (f.size() < dlc::kMaxConstraintTerms)
    f.add(dlc::body_term(names[added++], ConstraintGroup::flight, one_per_second));
  CHECK_THROWS_AS(f.add(dlc::body_term("one_more", ConstraintGroup::flight, one_per_second)),
                  std::length_error);
  CHECK(f.remove("t0"));
  CHECK_FALSE(f.remove("t0"));
  CHECK(f.size() == dlc::kMaxConstraintTerms - 1);
  CHECK(f[f.size() - 1].name == std::string(names[added - 1]));
}

TEST_CASE("a formulation refuses a cost named like a term, for another site, and a 5th cost",
          "[constraints][formulation]") {
  dlc::JumpFormulation f = dlc::default_terms();
  CHECK_THROWS_AS(f.add(dlc::body_cost("actuator", one_per_second)), std::invalid_argument);
  CHECK_THROWS_AS(f.add(dlc::body_term("energy", ConstraintGroup::flight, one_per_second)),
                  std::invalid_argument);
  dlc::CostTerm wrong = dlc::body_cost("wrong_site", one_per_second);
  wrong.site = TermSite::touchdown;  // an event site with a body function
  CHECK_THROWS_AS(f.add(wrong), std::invalid_argument);
  CHECK_THROWS_AS(f.add(dlc::leg_cost("", TermSite::stance_leg, leg_one_per_second)),
                  std::invalid_argument);
  static const char* const names[] = {"c0", "c1", "c2"};
  for (const char* name : names) f.add(dlc::body_cost(name, one_per_second));
  CHECK(f.costs().size() == dlc::kMaxCostTerms);
  CHECK_THROWS_AS(f.add(dlc::body_cost("one_more", one_per_second)), std::length_error);
  CHECK(f.remove("energy"));
  CHECK(f.costs().size() == dlc::kMaxCostTerms - 1);
  CHECK(f.costs()[0].name == std::string("c0"));
  CHECK(f.size() == dlc::default_jump_formulation().size());  // the constraint terms untouched
}

TEST_CASE("the default formulation, given or not, evaluates the same",
          "[constraints][formulation]") {
  const FrontJump j;
  REQUIRE(j.built.feasible());
  const dlc::Evaluation implicit = j.evaluate(nullptr);
  const dlc::Evaluation given = j.evaluate(&dlc::default_jump_formulation());
  CHECK(implicit.violation == j.built.violation);
  CHECK(given.violation == implicit.violation);
  CHECK(given.energy() == implicit.energy());
  CHECK(implicit.energy() == j.built.energy());
  CHECK(implicit.energy() > 0);
  CHECK(implicit.cost_count == 1);
  CHECK(implicit.cost("energy") == implicit.energy());
  CHECK(implicit.total_cost() == implicit.energy());
  CHECK(given.fitness(j.motion.energy_ref) == implicit.fitness(j.motion.energy_ref));
  CHECK(implicit.term_count == dlc::default_jump_formulation().size());
  CHECK(implicit.violated_terms().empty());
}

TEST_CASE("without the touchdown_pitch_rate term a landing that turns too fast is feasible",
          "[constraints][formulation]") {
  const FrontJump j;
  REQUIRE(j.built.feasible());
  // A limit every landing breaks: only that term of group 5 is violated.
  constexpr double kTight = 1e-6;
  const dlc::Evaluation all = j.evaluate(nullptr, kTight);
  CHECK(all.violated_group() == static_cast<int>(ConstraintGroup::flight));
  CHECK(all.term_violation("touchdown_pitch_rate") > 0);
  CHECK(all.term_violation("touchdown_pitch_rate") == Approx(all.violation[4]).margin(1e-9));
  const std::string report = all.violated_terms();
  CHECK(report.rfind("flight_clearance: touchdown_pitch_rate ", 0) == 0);
  CHECK(report.find(',') == std::string::npos);  // no other term shares the blame

  dlc::JumpFormulation without = dlc::default_terms();
  REQUIRE(without.remove("touchdown_pitch_rate"));
  const dlc::Evaluation ev = j.evaluate(&without, kTight);
  CHECK(ev.violation[4] == 0.0);
  CHECK(ev.feasible());
  CHECK(ev.term_violation("touchdown_pitch_rate") == 0.0);
  CHECK(ev.term_count == without.size());
  // The other groups are untouched.
  for (int g = 0; g < 4; ++g) CHECK(ev.violation[g] == all.violation[g]);
  CHECK(ev.energy() == all.energy());
}

TEST_CASE("without the stance_reach term a take-off out of the legs' reach leaves group 1 empty",
          "[constraints][formulation]") {
  dlc::JumpWaypoints w = dlc_test::default_plan("front_jump").d_res;
  w.s2.z = 0.6;  // the stance feet leave their reach in the push
  const FrontJump j(w);
  REQUIRE(j.built.transformed);
  REQUIRE(j.built.violated_group() == 1);
  const dlc::Evaluation all = j.evaluate(nullptr);
  CHECK(all.violation[0] == j.built.violation[0]);
  CHECK(all.term_violation("stance_reach") == all.violation[0]);
  CHECK(all.violated_terms().rfind("kinematic_reach: stance_reach ", 0) == 0);
  dlc::JumpFormulation without = dlc::default_terms();
  REQUIRE(without.remove("stance_reach"));
  const dlc::Evaluation ev = j.evaluate(&without);
  CHECK(ev.violation[0] == 0.0);
  CHECK(ev.violated_group() != 1);
  // Each group is the sum of its terms' shares (to rounding: the group adds them sample by sample).
  for (int g = 1; g <= dlc::kConstraintGroups; ++g) {
    double sum = 0;
    for (int i = 0; i < all.term_count; ++i)
      if (static_cast<int>(all.terms[i].group) == g) sum += all.terms[i].value;
    INFO("group " << g);
    CHECK(sum == Approx(all.violation[g - 1]).epsilon(1e-12).margin(1e-15));
  }
}

TEST_CASE("an added term counts in its group and is reported by name",
          "[constraints][formulation]") {
  const FrontJump j;
  dlc::JumpFormulation f = dlc::default_terms();
  f.add(dlc::body_term("one_per_second", ConstraintGroup::actuator, one_per_second));
  const dlc::Evaluation ev = j.evaluate(&f);
  // 1 at every sample, integrated over the jump's sampled time: its duration.
  const dlc::JumpWaypoints& d = j.plan.d_res;
  CHECK(ev.term_violation("one_per_second") == Approx(d.T1 + d.T2 + d.T3).epsilon(1e-6));
  CHECK(ev.violation[3] == Approx(ev.term_violation("one_per_second")).margin(1e-9));
  CHECK(ev.violated_group() == static_cast<int>(ConstraintGroup::actuator));
  CHECK(ev.violated_terms().rfind("actuator_limits: one_per_second ", 0) == 0);
}

TEST_CASE(
    "costs are named terms: without the energy a feasible jump costs nothing, an added cost "
    "counts in the fitness by name",
    "[constraints][formulation]") {
  const FrontJump j;
  REQUIRE(j.built.feasible());
  const double ref = j.motion.energy_ref;
  const dlc::Evaluation all = j.evaluate(nullptr);
  const double energy = all.energy();
  CHECK(all.fitness(ref) == energy / (energy + ref));

  dlc::JumpFormulation without = dlc::default_terms();
  REQUIRE(without.remove("energy"));
  const dlc::Evaluation free = j.evaluate(&without);
  CHECK(free.cost_count == 0);
  CHECK(free.energy() == 0.0);
  CHECK(free.fitness(ref) == 0.0);
  CHECK(free.violation == all.violation);

  // A body cost of 1 per second and one of 1 per jump at touchdown: the sampled time and 1. A leg
  // cost of 1 per second on the swing legs: the legs' time in the air.
  dlc::JumpFormulation more = dlc::default_terms();
  more.add(dlc::body_cost("time", one_per_second))
      .add(dlc::event_cost("landings", TermSite::touchdown, one_per_jump))
      .add(dlc::leg_cost("air_time", TermSite::swing_leg, leg_one_per_second));
  const dlc::Evaluation ev = j.evaluate(&more);
  const dlc::JumpWaypoints& d = j.plan.d_res;
  CHECK(ev.cost_count == 4);
  CHECK(ev.energy() == energy);
  CHECK(ev.cost("time") == Approx(d.T1 + d.T2 + d.T3).epsilon(1e-6));
  CHECK(ev.cost("landings") == 1.0);
  // The front legs swing from t1 (the rear pair pushes alone), the rear legs from t2, both until
  // the last 10 ms; the front and rear right legs stand for the left ones too.
  CHECK(ev.cost("air_time") == Approx(2 * d.T2 + dlc::kLegs * (d.T3 - 0.01)).margin(0.01));
  const double total = energy + ev.cost("time") + 1.0 + ev.cost("air_time");
  CHECK(ev.total_cost() == Approx(total).epsilon(1e-12));
  CHECK(ev.fitness(ref) == Approx(total / (total + ref)).epsilon(1e-12));
  CHECK(ev.violation == all.violation);
}
