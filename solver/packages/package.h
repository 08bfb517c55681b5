#pragma once
// The physics packages of a time step (docs/design.md "The step"). A step
// of section 2.5 is, in order:
//   1. before_step: each package prepares the particle set (adaptivity,
//      the domain box and the cell order, the EOS state);
//   2. Δt: the smallest of the packages' votes (eq. 23 for the forces);
//   3. RK4 (solver/integrator.cpp): at each stage every package adds its
//      rates to the stage rates, the integrator combines them over the state
//      container, and each package sees the stage's weight;
//   4. after_step: each package updates what is not integrated (the periodic
//      wrap, yield, plastic strain, damage and ply failure).
// The sensors and the outcome classifier are observers (StepObserver): they
// read the state after the step and change nothing in it.
#include <limits>
#include <vector>

namespace whipple::solver {

class Simulation;

class Package {
 public:
  virtual ~Package() = default;
  virtual const char* name() const = 0;
  virtual void before_step(Simulation&) {}
  // The largest Δt this package allows for the current state.
  virtual double time_step_vote(const Simulation&) const { return std::numeric_limits<double>::infinity(); }
  // Its rates at the current stage state; switch_state (x, y, vx, vy at the
  // step's start) decides the contact switches, or null for the current state.
  virtual void stage_rates(Simulation&, const std::vector<double>* switch_state) {}
  // The integrator has combined a stage whose RK4 weight is w_k.
  virtual void stage_combined(Simulation&, double weight) {}
  virtual void after_step(Simulation&) {}
};

}  // namespace whipple::solver
