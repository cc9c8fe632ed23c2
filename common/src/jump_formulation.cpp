#include "dlc/jump_formulation.hpp"

#include <stdexcept>
#include <string>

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
// A term without its function: the factories below set the one its site takes.
ConstraintTerm unbound_term(const char* name, ConstraintGroup group, TermSite site) {
  ConstraintTerm t;
  t.name = name;
  t.group = group;
  t.site = site;
  return t;
}
}  // namespace

ConstraintTerm leg_term(const char* name, ConstraintGroup group, TermSite site, LegTermFunction f) {
  ConstraintTerm t = unbound_term(name, group, site);
  t.leg = f;
  return t;
}

ConstraintTerm body_term(const char* name, ConstraintGroup group, BodyTermFunction f) {
  ConstraintTerm t = unbound_term(name, group, TermSite::body);
  t.body = f;
  return t;
}

ConstraintTerm event_term(const char* name, ConstraintGroup group, TermSite site,
                          EventTermFunction f) {
  ConstraintTerm t = unbound_term(name, group, site);
  t.event = f;
  return t;
}

JumpFormulation& JumpFormulation::add(const ConstraintTerm& term) {
  const std::string name = term.name ? term.name : "";
  if (name.empty()) throw std::invalid_argument("a constraint term needs a name");
  if (find(name) >= 0)
    throw std::invalid_argument("constraint term '" + name + "' is listed twice");
  const int group = static_cast<int>(term.group);
  if (group < 1 || group > kConstraintGroups)
    throw std::invalid_argument("constraint term '" + name + "' has no group 1.." +
                                std::to_string(kConstraintGroups));
  const int functions = (term.leg ? 1 : 0) + (term.body ? 1 : 0) + (term.event ? 1 : 0);
  const bool matches = is_leg_site(term.site)     ? term.leg != nullptr
                       : is_event_site(term.site) ? term.event != nullptr
                                                  : term.body != nullptr;
  if (functions != 1 || !matches)
    throw std::invalid_argument("constraint term '" + name + "' needs exactly one function, for " +
                                to_string(term.site));
  if (count_ == kMaxConstraintTerms)
    throw std::length_error("a formulation holds at most " + std::to_string(kMaxConstraintTerms) +
                            " constraint terms");
  terms_[count_++] = term;
  index();
  return *this;
}

bool JumpFormulation::remove(std::string_view name) {
  const int i = find(name);
  if (i < 0) return false;
  for (int k = i; k + 1 < count_; ++k) terms_[k] = terms_[k + 1];
  terms_[--count_] = ConstraintTerm{};
  index();
  return true;
}

int JumpFormulation::find(std::string_view name) const {
  for (int i = 0; i < count_; ++i)
    if (name == terms_[i].name) return i;
  return -1;
}

void JumpFormulation::index() {
  site_count_.fill(0);
  for (int i = 0; i < count_; ++i) {
    const int s = static_cast<int>(terms_[i].site);
    by_site_[s][site_count_[s]++] = static_cast<std::uint8_t>(i);
  }
}

JumpFormulation default_constraint_terms() {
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
      .add(event_term("touchdown_attitude", G::flight, S::touchdown, touchdown_attitude_violation));
  return f;
}

const JumpFormulation& default_jump_formulation() {
  static const JumpFormulation f = default_constraint_terms();
  return f;
}

}  // namespace dlc
