#include "dlc/jump_formulation.hpp"

#include <stdexcept>
#include <string>
#include <type_traits>

namespace dlc {

const char* to_string(TermSite s) {
  switch (s) {
    case TermSite::stance_leg:
      return "stance_leg";
    case TermSite::swing_leg:
      return "swing_leg";
    case TermSite::swing_leg_near_touchdown:
      return "swing_leg_near_touchdown";
    case TermSite::body:
      return "body";
    case TermSite::reach_failure:
      return "reach_failure";
    case TermSite::touchdown:
      return "touchdown";
  }
  return "?";
}

namespace {
// A named term with its one function, in the slot the function's type takes (add checks that it
// is the one the site takes).
template <class Term, class Function>
Term bound(const char* name, TermSite site, Function f) {
  Term t;
  t.name = name;
  t.site = site;
  if constexpr (std::is_same_v<Function, LegTermFunction>)
    t.leg = f;
  else if constexpr (std::is_same_v<Function, BodyTermFunction>)
    t.body = f;
  else
    t.event = f;
  return t;
}

template <class Function>
ConstraintTerm constraint(const char* name, ConstraintGroup group, TermSite site, Function f) {
  ConstraintTerm t = bound<ConstraintTerm>(name, site, f);
  t.group = group;
  return t;
}

// What both kinds of term need: a name not yet in the formulation, and exactly the one function
// its site takes. kind: "constraint" or "cost", for the messages.
template <class Term>
std::string checked_name(const JumpFormulation& f, const Term& term, const char* kind) {
  std::string name = term.name ? term.name : "";
  if (name.empty()) throw std::invalid_argument(std::string("a ") + kind + " term needs a name");
  if (f.find(name) >= 0 || f.costs().find(name) >= 0)
    throw std::invalid_argument(std::string(kind) + " term '" + name + "' is listed twice");
  const int functions = (term.leg ? 1 : 0) + (term.body ? 1 : 0) + (term.event ? 1 : 0);
  const bool matches = is_leg_site(term.site)     ? term.leg != nullptr
                       : is_event_site(term.site) ? term.event != nullptr
                                                  : term.body != nullptr;
  if (functions != 1 || !matches)
    throw std::invalid_argument(std::string(kind) + " term '" + name +
                                "' needs exactly one function, for " + to_string(term.site));
  return name;
}

[[noreturn]] void throw_full(const char* kind, int most) {
  throw std::length_error("a formulation holds at most " + std::to_string(most) + " " + kind +
                          " terms");
}
}  // namespace

ConstraintTerm leg_term(const char* name, ConstraintGroup group, TermSite site, LegTermFunction f) {
  return constraint(name, group, site, f);
}

ConstraintTerm body_term(const char* name, ConstraintGroup group, BodyTermFunction f) {
  return constraint(name, group, TermSite::body, f);
}

ConstraintTerm event_term(const char* name, ConstraintGroup group, TermSite site,
                          EventTermFunction f) {
  return constraint(name, group, site, f);
}

CostTerm leg_cost(const char* name, TermSite site, LegTermFunction f) {
  return bound<CostTerm>(name, site, f);
}

CostTerm body_cost(const char* name, BodyTermFunction f) {
  return bound<CostTerm>(name, TermSite::body, f);
}

CostTerm event_cost(const char* name, TermSite site, EventTermFunction f) {
  return bound<CostTerm>(name, site, f);
}

JumpFormulation& JumpFormulation::add(const ConstraintTerm& term) {
  const std::string name = checked_name(*this, term, "constraint");
  const int group = static_cast<int>(term.group);
  if (group < 1 || group > kConstraintGroups)
    throw std::invalid_argument("constraint term '" + name + "' has no group 1.." +
                                std::to_string(kConstraintGroups));
  if (constraints_.full()) throw_full("constraint", kMaxConstraintTerms);
  constraints_.push_back(term);
  return *this;
}

JumpFormulation& JumpFormulation::add(const CostTerm& term) {
  checked_name(*this, term, "cost");
  if (costs_.full()) throw_full("cost", kMaxCostTerms);
  costs_.push_back(term);
  return *this;
}

bool JumpFormulation::remove(std::string_view name) {
  if (const int i = constraints_.find(name); i >= 0) {
    constraints_.erase(i);
    return true;
  }
  if (const int i = costs_.find(name); i >= 0) {
    costs_.erase(i);
    return true;
  }
  return false;
}

JumpFormulation default_terms() {
  using G = ConstraintGroup;
  using S = TermSite;
  JumpFormulation f;
  f.add(event_term("stance_reach", G::kinematic_reach, S::reach_failure, stance_reach_violation))
      .add(leg_term("stance_configuration", G::configuration, S::stance_leg,
                    configuration_violation))
      .add(leg_term("contact_force", G::contact_force, S::stance_leg, contact_force_violation))
      .add(leg_term("actuator", G::actuator, S::stance_leg, actuator_violation))
      .add(leg_term("swing_leg", G::flight, S::swing_leg, swing_leg_violation))
      .add(leg_term("leg_obstacle", G::flight, S::swing_leg_near_touchdown, leg_obstacle_violation))
      .add(body_term("body_clearance", G::flight, body_clearance_violation))
      .add(event_term("landing_reach", G::flight, S::touchdown, landing_reach_violation))
      .add(event_term("touchdown_pitch_rate", G::flight, S::touchdown,
                      touchdown_pitch_rate_violation))
      .add(event_term("touchdown_attitude", G::flight, S::touchdown, touchdown_attitude_violation))
      .add(leg_cost(kEnergyCost, S::stance_leg, leg_power));
  return f;
}

const JumpFormulation& default_jump_formulation() {
  static const JumpFormulation f = default_terms();
  return f;
}

}  // namespace dlc
