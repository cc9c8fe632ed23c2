#pragma once
// The jump's constraints and costs as lists of named terms (in the style of towr/ifopt, where a
// formulation assembles separately named constraint and cost pieces): each term has its name, the
// place it applies (a stance leg, a swing leg, the whole body at every sample, or once per jump)
// and its function; a constraint term also its priority group. The evaluator
// (jump_evaluation.hpp) applies the terms of a formulation instead of a fixed set;
// default_jump_formulation() lists the planner's terms.
#include <array>
#include <cstdint>
#include <string_view>

#include "dlc/constraints.hpp"

namespace dlc {

// Where a term applies. At every sample the evaluator applies the leg terms leg by leg (each
// evaluated leg: its stance, swing or near-touchdown terms), then the body terms; once per jump
// either the reach-failure terms (the jump ends where a stance foot left its reach) or the
// touchdown terms. Within one place, terms apply in the formulation's order.
enum class TermSite : std::uint8_t {
  stance_leg,                // a leg in contact, at every sample
  swing_leg,                 // a leg in the air, except in flight's last 10 ms
  swing_leg_near_touchdown,  // a leg in the air in flight's last 10 ms (it reaches for the ground)
  body,                      // the whole robot, at every sample
  reach_failure,             // once, when a stance foot left its leg's reach
  touchdown,                 // once, at touchdown (the stance feet stayed in reach)
};
constexpr int kTermSites = 6;
const char* to_string(TermSite s);
constexpr bool is_leg_site(TermSite s) {
  return s == TermSite::stance_leg || s == TermSite::swing_leg ||
         s == TermSite::swing_leg_near_touchdown;
}
constexpr bool is_event_site(TermSite s) {
  return s == TermSite::reach_failure || s == TermSite::touchdown;
}

using LegTermFunction = double (*)(const ConstraintContext&, const LegState&);
using BodyTermFunction = double (*)(const ConstraintContext&, const RobotState&);
using EventTermFunction = double (*)(const JumpEventContext&);

// One named constraint term. Exactly the function that matches its site is set. The sample terms'
// violations are integrated over time (value × the sample's time weight), the event terms' added
// once. name must outlive every evaluation that reports it (a string literal).
struct ConstraintTerm {
  const char* name = "";
  ConstraintGroup group = ConstraintGroup::flight;
  TermSite site = TermSite::body;
  LegTermFunction leg = nullptr;
  BodyTermFunction body = nullptr;
  EventTermFunction event = nullptr;
};
ConstraintTerm leg_term(const char* name, ConstraintGroup group, TermSite site, LegTermFunction f);
ConstraintTerm body_term(const char* name, ConstraintGroup group, BodyTermFunction f);
ConstraintTerm event_term(const char* name, ConstraintGroup group, TermSite site,
                          EventTermFunction f);

// One named cost term: a quantity the search minimises below every violation (the energy ζ of
// paper eq. 7 by default). It applies at its site as a constraint term does; a leg's value counts
// for every leg it stands for (evaluation_mask: one leg of a mirrored pair counts twice), so a
// cost is the whole robot's. The fitness weighs the sum of the costs (jump_evaluation.hpp). name
// must outlive every evaluation that reports it (a string literal).
struct CostTerm {
  const char* name = "";
  TermSite site = TermSite::stance_leg;
  LegTermFunction leg = nullptr;
  BodyTermFunction body = nullptr;
  EventTermFunction event = nullptr;
};
CostTerm leg_cost(const char* name, TermSite site, LegTermFunction f);
CostTerm body_cost(const char* name, BodyTermFunction f);
CostTerm event_cost(const char* name, TermSite site, EventTermFunction f);

constexpr int kMaxConstraintTerms = 16;
constexpr int kMaxCostTerms = 4;
// The default cost's name: the mechanical energy of the stance legs (J), the plan file's energy.
constexpr const char* kEnergyCost = "energy";

// The indices of a list's terms at one site, in the list's order.
struct SiteTerms {
  const std::uint8_t* first;
  const std::uint8_t* last;
  const std::uint8_t* begin() const { return first; }
  const std::uint8_t* end() const { return last; }
  bool empty() const { return first == last; }
};

// A list of at most N terms of one kind, indexed by site (the formulation's two lists).
template <class Term, int N>
class TermList {
 public:
  int size() const { return count_; }
  const Term& operator[](int i) const { return terms_[i]; }
  const Term* begin() const { return terms_.data(); }
  const Term* end() const { return terms_.data() + count_; }
  bool full() const { return count_ == N; }
  int find(std::string_view name) const {
    for (int i = 0; i < count_; ++i)
      if (name == terms_[i].name) return i;
    return -1;
  }
  SiteTerms at(TermSite site) const {
    const int s = static_cast<int>(site);
    return {by_site_[s].data(), by_site_[s].data() + site_count_[s]};
  }
  void push_back(const Term& term) {
    terms_[count_++] = term;
    index();
  }
  // Removes term i, keeping the others' order.
  void erase(int i) {
    for (int k = i; k + 1 < count_; ++k) terms_[k] = terms_[k + 1];
    terms_[--count_] = Term{};
    index();
  }

 private:
  void index() {
    site_count_.fill(0);
    for (int i = 0; i < count_; ++i) {
      const int s = static_cast<int>(terms_[i].site);
      by_site_[s][site_count_[s]++] = static_cast<std::uint8_t>(i);
    }
  }
  std::array<Term, N> terms_{};
  int count_ = 0;
  std::array<std::array<std::uint8_t, N>, kTermSites> by_site_{};
  std::array<int, kTermSites> site_count_{};
};

// An ordered list of at most kMaxConstraintTerms constraint terms and one of at most
// kMaxCostTerms cost terms, every name unique across both, indexed by site for the evaluator's
// loop (no allocation: the evaluation runs thousands of times per plan). Indexing and iterating
// the formulation itself goes through its constraint terms.
class JumpFormulation {
 public:
  // Appends a term; throws std::invalid_argument for a duplicate or empty name, a function that
  // does not match the site (or none), and std::length_error when its list is full.
  JumpFormulation& add(const ConstraintTerm& term);
  JumpFormulation& add(const CostTerm& term);
  // Removes the named constraint or cost term, keeping the others' order; false when there is
  // none.
  bool remove(std::string_view name);
  // The named constraint term's index, -1 when there is none.
  int find(std::string_view name) const { return constraints_.find(name); }

  int size() const { return constraints_.size(); }
  const ConstraintTerm& operator[](int i) const { return constraints_[i]; }
  const ConstraintTerm* begin() const { return constraints_.begin(); }
  const ConstraintTerm* end() const { return constraints_.end(); }
  // The constraint terms at one site, in the list's order.
  SiteTerms at(TermSite site) const { return constraints_.at(site); }

  using CostTerms = TermList<CostTerm, kMaxCostTerms>;
  const CostTerms& costs() const { return costs_; }

 private:
  TermList<ConstraintTerm, kMaxConstraintTerms> constraints_;
  CostTerms costs_;
};

// The planner's constraint terms, in the order they accumulate into their groups:
//   stance_reach          group 1  reach_failure             stance_reach_violation
//   stance_configuration  group 2  stance_leg                configuration_violation
//   contact_force         group 3  stance_leg                contact_force_violation
//   actuator              group 4  stance_leg                actuator_violation
//   swing_leg             group 5  swing_leg                 swing_leg_violation
//   leg_obstacle          group 5  swing_leg_near_touchdown  leg_obstacle_violation
//   body_clearance        group 5  body                      body_clearance_violation
//   landing_reach         group 5  touchdown                 landing_reach_violation
//   touchdown_pitch_rate  group 5  touchdown                 touchdown_pitch_rate_violation
//   touchdown_attitude    group 5  touchdown                 touchdown_attitude_violation
// and one cost term:
//   energy                         stance_leg                leg_power
// A new formulation each call (to change); default_jump_formulation() is the shared one.
JumpFormulation default_terms();
// One shared instance of default_terms(): what the evaluator uses unless told otherwise.
const JumpFormulation& default_jump_formulation();

}  // namespace dlc
