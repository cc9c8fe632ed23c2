#pragma once
// The jump as an optimisation problem (pagmo2 style): bounds from the C-space and T-space, repair
// into the C-space, and the prioritised fitness. The DE algorithm knows nothing of jumps.
#include <memory>

#include "dlc/cspace.hpp"
#include "dlc/flight_momentum.hpp"
#include "dlc/jump_evaluation.hpp"
#include "dlc/optim/problem.hpp"

namespace dlc {

struct JumpProblemOptions {
  // Search inside the C-space (bounds = its feasible bounding box, candidates repaired into it).
  // Off = the plain box of the C-space grid with clamping only (ablation baseline).
  bool use_cspace = true;
  // Candidates are first screened on a coarse grid with tightened limits; only those that pass
  // are checked on the fine grid with the real limits, so a reported "feasible" always means the
  // fine grid. Coarser screening is faster; a larger margin makes fewer fine checks fail.
  double screen_dt = 0.01;
  double screen_margin = 0.03;
  double final_dt = 0.002;
  // Flight with the legs' momentum (flight_momentum.hpp): the take-off pitch rate accounts for
  // the trunk's counter-rotation while the legs swing. Off = rigid-body flight, which lands
  // flips short of their turn on the multibody robot. Costs ~1.5x per evaluation.
  bool flight_leg_momentum = true;
};

class JumpProblem final : public optim::Problem {
 public:
  JumpProblem(const RobotModel& model, const MotionSpec& motion, const JumpSetup& setup,
              const CSpaceSet* cspace, JumpProblemOptions options);

  std::size_t dimension() const override { return motion_.uses_apex() ? 11 : 12; }
  optim::Bounds bounds() const override { return bounds_; }
  double fitness(const optim::Vector& x) const override;
  void repair(optim::Vector& x) const override;

  JumpWaypoints decode(const optim::Vector& x) const;
  optim::Vector encode(const JumpWaypoints& w) const;
  // Full evaluation on a given grid; fills profile when the transformation exists.
  Evaluation evaluate(const optim::Vector& x, const EvaluationOptions& options,
                      JumpProfile* profile = nullptr) const;

  const JumpSetup& setup() const { return setup_; }
  // The landing pose of a profile: the feet lead the hips according to the touchdown speed.
  LandingPose landing_for(const JumpProfile& profile) const;
  const MotionSpec& motion() const { return motion_; }
  const JumpProblemOptions& options() const { return options_; }

 private:
  const RobotModel& model_;
  const MotionSpec& motion_;
  JumpSetup setup_;
  const CSpaceSet* cspace_;
  JumpProblemOptions options_;
  optim::Bounds bounds_;
};

}  // namespace dlc
