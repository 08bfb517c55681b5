// Debris that has departed (docs/walls.md "Departed debris"): above the
// line, moving up or level, with no particle within its kernel support, it
// is removed at the next reorder step and what it carries is booked, so
// mass and momentum still balance. A particle with a neighbour in reach,
// or one moving down, or one below the line, stays.
#include <gtest/gtest.h>

#include "support/blocks.h"
#include "support/paper_materials.h"

using namespace whipple::solver;
using whipple::test_support::block;
using whipple::test_support::make_simulation;

namespace {

// Bodies 1.2 dx wide hold one lattice particle, 2.2 dx wide two.
ScenarioSpec scene(bool departure) {
  const double dx = 0.2e-3;
  ScenarioSpec spec;
  spec.materials = {whipple::test_support::paper_aluminium()};
  spec.spacing = dx;
  spec.bodies = {
      block("alone_up", 0.0, 1.2 * dx, 10e-3, 10e-3 + 1.2 * dx, 300.0, 500.0),      // departs
      block("alone_down", 20e-3, 20e-3 + 1.2 * dx, 10e-3, 10e-3 + 1.2 * dx, 0.0, -500.0),  // coming down
      block("pair_up", 40e-3, 40e-3 + 2.2 * dx, 10e-3, 10e-3 + 1.2 * dx, 0.0, 400.0),  // two in reach
      block("below", 60e-3, 60e-3 + 1.2 * dx, -5e-3, -5e-3 + 1.2 * dx, 0.0, 500.0),  // under the line
  };
  spec.settings.end_time = 1e-6;
  spec.settings.reorder_interval = 1;
  spec.settings.has_departure_line = departure;
  spec.settings.departure_y = 1e-3;
  return spec;
}

int count_body(const Simulation& sim, const std::string& name) {
  int n = 0;
  const auto& ps = sim.particles();
  for (std::size_t i = 0; i < ps.size(); ++i) n += sim.model().bodies[ps.body[i]].name == name;
  return n;
}

}  // namespace

TEST(DepartedDebris, OnlyTheLoneRisingParticleAboveTheLineLeavesAndIsBooked) {
  Simulation sim = make_simulation(scene(true));
  ASSERT_EQ(sim.particles().size(), 5u);
  const double m_alone = sim.particles().mass[0];
  const ConservationTotals before = sim.totals();
  sim.step();  // step 0 is a reorder step: the check runs before the RK4 step
  EXPECT_EQ(count_body(sim, "alone_up"), 0);
  EXPECT_EQ(count_body(sim, "alone_down"), 1);
  EXPECT_EQ(count_body(sim, "pair_up"), 2);
  EXPECT_EQ(count_body(sim, "below"), 1);
  // What left is exactly the lone particle's mass and momentum.
  EXPECT_DOUBLE_EQ(sim.removed().mass, m_alone);
  EXPECT_DOUBLE_EQ(sim.removed().momentum_y, m_alone * 500.0);
  EXPECT_DOUBLE_EQ(sim.removed().momentum_x, m_alone * 300.0);
  const ConservationTotals after = sim.totals();
  EXPECT_NEAR(after.mass + sim.removed().mass, before.mass, 1e-15 * before.mass);
  // The next reorder step removes nothing (the pair keeps each other in
  // reach) and reorders with the grid the check built: the same particles,
  // sorted by cell, and nothing more booked.
  sim.step();
  EXPECT_EQ(sim.particles().size(), 4u);
  EXPECT_EQ(count_body(sim, "pair_up"), 2);
  EXPECT_DOUBLE_EQ(sim.removed().mass, m_alone);
  EXPECT_NEAR(sim.totals().mass + sim.removed().mass, before.mass, 1e-15 * before.mass);
}

TEST(DepartedDebris, OffByDefaultNothingLeaves) {
  Simulation sim = make_simulation(scene(false));
  sim.step();
  EXPECT_EQ(sim.particles().size(), 5u);
  EXPECT_EQ(sim.removed().mass, 0.0);
}
