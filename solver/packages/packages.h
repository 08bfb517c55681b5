#pragma once
// The solver's packages (solver/packages/package.h), in the order a step
// runs them.
#include <memory>
#include <vector>

#include "solver/packages/package.h"

namespace whipple::solver {

// Generation and merger (docs/adaptivity.md), every adapter interval steps.
class AdaptivityPackage : public Package {
 public:
  const char* name() const override { return "adaptivity"; }
  void before_step(Simulation& sim) override;
};

// The domain box (material leaving it is removed and booked), the periodic
// wrap in x and the cell order of the particle arrays.
class BoundariesPackage : public Package {
 public:
  const char* name() const override { return "boundaries"; }
  void before_step(Simulation& sim) override;
  void after_step(Simulation& sim) override;
};

// The SPH forces: the EOS state (20)-(22), the neighbour grid, the pair loop
// of eqs. (1)-(6) with the velocity gradient, and the Courant step (23).
class ForcesPackage : public Package {
 public:
  const char* name() const override { return "forces"; }
  void before_step(Simulation& sim) override;
  double time_step_vote(const Simulation& sim) const override;
  void stage_rates(Simulation& sim, const std::vector<double>* switch_state) override;
};

// Strength and damage: the stress rates of each material model (8), (12) at
// every stage, the RK-weighted velocity gradient of the step, and after the
// step the yield, plastic strain, damage and ply failure (11), (13)-(16).
class StrengthPackage : public Package {
 public:
  const char* name() const override { return "strength and damage"; }
  void before_step(Simulation& sim) override;
  void stage_rates(Simulation& sim, const std::vector<double>* switch_state) override;
  void stage_combined(Simulation& sim, double weight) override;
  void after_step(Simulation& sim) override;
};

// The packages of every simulation, in step order.
std::vector<std::unique_ptr<Package>> standard_packages();

}  // namespace whipple::solver
