#pragma once
// The jump as an optimisation problem (pagmo2 style): bounds from the C-space and T-space, repair
// into the C-space, and the prioritised fitness. The DE algorithm knows nothing of jumps.
#include <memory>
#include <mutex>

#include "dlc/cspace.hpp"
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
  double screen_dt = 0.02;
  double screen_margin = 0.03;
  double final_dt = 0.002;
  // The trunk's angle about the plane axis at touchdown is iterated to the target within these
  // (rad): loosely while screening, tightly for the fine check.
  double screen_attitude_tolerance = 1e-2;
  double final_attitude_tolerance = 1e-4;
};

class JumpProblem final : public optim::Problem {
 public:
  JumpProblem(const RobotModel& model, const MotionSpec& motion, const JumpSetup& setup,
              const CSpaceSet* cspace, JumpProblemOptions options);

  std::size_t dimension() const override { return motion_.uses_apex() ? 11 : 12; }
  optim::Bounds bounds() const override { return bounds_; }
  double fitness(const optim::Vector& x) const override;
  // The same, and when x passed the screen, its fine evaluation and jump (so that a caller that
  // keeps x need not evaluate it again).
  double screened_fitness(const optim::Vector& x, Evaluation* fine_evaluation,
                          WholeBodyJump* fine_jump) const;
  void repair(optim::Vector& x) const override;

  JumpWaypoints decode(const optim::Vector& x) const;
  optim::Vector encode(const JumpWaypoints& w) const;
  // Full evaluation on a given grid; fills jump (profile, landing pose, whole-body trajectory)
  // when given and the transformation exists.
  Evaluation evaluate(const optim::Vector& x, const EvaluationOptions& options,
                      WholeBodyJump* jump = nullptr) const;

  // The fine evaluation of the best candidate that passed the screen so far, if it was x: the
  // search has paid for it already (evaluation, and the jump moved out). False otherwise.
  bool take_fine_result(const optim::Vector& x, Evaluation* evaluation,
                        std::unique_ptr<WholeBodyJump>* jump) const;

  const JumpSetup& setup() const { return setup_; }
  const MotionSpec& motion() const { return motion_; }
  const JumpProblemOptions& options() const { return options_; }

 private:
  // The standing robot's CoM offset from the trunk (u, z) with the trunk turned by theta.
  Eigen::Vector2d com_offset_in_plane(double theta) const;
  const RobotModel& model_;
  const MotionSpec& motion_;
  JumpSetup setup_;
  const CSpaceSet* cspace_;
  JumpProblemOptions options_;
  optim::Bounds bounds_;
  // take_fine_result's store, written from the search's threads.
  struct FineResult {
    optim::Vector x;
    Evaluation evaluation;
    double fitness = 0;
    std::unique_ptr<WholeBodyJump> jump;  // on the heap: its kinematics refer to its profile
  };
  void keep_fine_result(const optim::Vector& x, const Evaluation& evaluation, double fitness,
                        std::unique_ptr<WholeBodyJump> jump) const;
  mutable std::mutex fine_mutex_;
  mutable FineResult best_fine_;
};

}  // namespace dlc
