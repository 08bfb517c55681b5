// When a run may end (solver/sensors/run_end.h): the decision on a sequence
// of measured states, against the rule written there.
#include <gtest/gtest.h>

#include <memory>

#include "solver/sensors/run_end.h"
#include "support/blocks.h"
#include "support/paper_materials.h"

using namespace whipple::solver;

namespace {

FluxSensorSettings line() {
  FluxSensorSettings s;
  s.x0 = -0.01; s.x1 = 0.01; s.bin_width = 1e-3; s.deposit = FluxDeposit::Particle;
  return s;
}

// A sensor that has seen one crossing of 1 kJ/m.
std::shared_ptr<DebrisFluxSensor> crossed_sensor() {
  auto sensor = std::make_shared<DebrisFluxSensor>(line());
  ParticleSet ps;
  ps.resize(1);
  ps.mass[0] = 2.0 * 1000.0 / (1000.0 * 1000.0);  // ½ m (1 km/s)² = 1 kJ/m
  ps.y[0] = -1e-4; ps.vy[0] = -1000.0;
  sensor->record(ps, {0.0}, {1e-4}, {1}, 0.0, 1e-7);
  return sensor;
}

RunEndSettings settings() {
  RunEndSettings s;
  s.settle_fraction = 0.25;
  s.quiet_time = 10e-6;
  s.flux_fraction = 0.01;
  return s;
}

using Sample = RunEndMonitor::Sample;

}  // namespace

TEST(RunEnd, SettlesAQuietTimeAfterTheZoneEnergyFellBelowItsFraction) {
  auto sensor = crossed_sensor();
  ASSERT_DOUBLE_EQ(sensor->energy_crossed(), 1000.0);
  auto outcome = std::make_shared<OutcomeMonitor>(WallGeometry{}, OutcomeSettings{}, 2e-6);
  RunEndMonitor end(settings(), WallGeometry{}, line(), sensor, outcome);
  // Energy rises to 100 J/m at 5 µs and falls; at 10 µs it is 20 (≤ 25):
  // calm from there; settled once 10 µs of calm have passed, at 20 µs.
  const double e[] = {0, 40, 80, 100, 60, 20, 20, 20, 20, 20, 20, 20, 20};
  for (int k = 0; k < 13; ++k) {
    end.observe(Sample{k * 2e-6, e[k], 0.0, 5});
    if (k * 2e-6 < 20e-6 - 1e-12) {
      EXPECT_EQ(end.stop_reason(), "") << "t = " << k * 2 << " µs";
    }
  }
  EXPECT_EQ(end.stop_reason(), "settled");
  EXPECT_DOUBLE_EQ(end.peak_zone_energy(), 100.0);
  EXPECT_EQ(end.history().size(), 11u);  // nothing is recorded after the decision (t = 20 µs)
}

TEST(RunEnd, ANewFailureOrPendingDebrisRestartsTheCalm) {
  auto sensor = crossed_sensor();
  auto outcome = std::make_shared<OutcomeMonitor>(WallGeometry{}, OutcomeSettings{}, 2e-6);
  RunEndMonitor end(settings(), WallGeometry{}, line(), sensor, outcome);
  end.observe(Sample{0.0, 100.0, 0.0, 5});
  end.observe(Sample{2e-6, 10.0, 0.0, 5});    // calm from 2 µs
  end.observe(Sample{8e-6, 10.0, 0.0, 6});    // a particle failed: not calm
  end.observe(Sample{10e-6, 10.0, 0.0, 6});   // calm again from 10 µs
  end.observe(Sample{14e-6, 10.0, 20.0, 6});  // 20 J/m still coming (> 1 % of 1 kJ/m)
  end.observe(Sample{16e-6, 10.0, 5.0, 6});   // below: calm from 16 µs
  end.observe(Sample{25e-6, 10.0, 5.0, 6});
  EXPECT_EQ(end.stop_reason(), "");
  end.observe(Sample{26e-6, 10.0, 5.0, 6});
  EXPECT_EQ(end.stop_reason(), "settled");
}

TEST(RunEnd, DeeperDamageRestartsTheCalmAndSlowGrowthWithinItsShareDoesNot) {
  auto sensor = crossed_sensor();
  auto outcome = std::make_shared<OutcomeMonitor>(WallGeometry{}, OutcomeSettings{}, 2e-6);
  RunEndMonitor end(settings(), WallGeometry{}, line(), sensor, outcome);
  end.observe(Sample{0.0, 100.0, 0.0, 100, 0.25});
  end.observe(Sample{2e-6, 10.0, 0.0, 100, 0.25});   // calm from 2 µs: 100 loose, depth 1/4
  end.observe(Sample{6e-6, 10.0, 0.0, 105, 0.25});   // +5 %: within failure_growth
  end.observe(Sample{8e-6, 10.0, 0.0, 105, 0.30});   // deeper: restart
  end.observe(Sample{10e-6, 10.0, 0.0, 105, 0.30});  // calm from 10 µs
  end.observe(Sample{19e-6, 10.0, 0.0, 110, 0.30});  // 110 ≤ 105 · 1.05 = 110.25
  EXPECT_EQ(end.stop_reason(), "");
  end.observe(Sample{20e-6, 10.0, 0.0, 110, 0.30});
  EXPECT_EQ(end.stop_reason(), "settled");
}

TEST(RunEnd, AWallCrackedThroughDoesNotSettleUnlessAskedTo) {
  // Calm in every other respect from 2 µs on; cracked through from 4 µs: the
  // calm restarts there and never lasts, so the run goes on to its limit.
  auto sensor = crossed_sensor();
  auto outcome = std::make_shared<OutcomeMonitor>(WallGeometry{}, OutcomeSettings{}, 2e-6);
  RunEndMonitor end(settings(), WallGeometry{}, line(), sensor, outcome);
  end.observe(Sample{0.0, 100.0, 0.0, 100, 0.9, false});
  end.observe(Sample{2e-6, 10.0, 0.0, 100, 0.9, false});
  for (int k = 2; k <= 40; ++k) end.observe(Sample{k * 2e-6, 10.0, 0.0, 100, 0.99, true});
  EXPECT_EQ(end.stop_reason(), "");
  // With settle_cracked_through the same states settle: the deeper damage at
  // 4 µs restarts the calm, which begins again at 6 µs and lasts from there.
  RunEndSettings lifted = settings();
  lifted.settle_cracked_through = true;
  RunEndMonitor old(lifted, WallGeometry{}, line(), sensor, outcome);
  old.observe(Sample{0.0, 100.0, 0.0, 100, 0.9, false});
  old.observe(Sample{2e-6, 10.0, 0.0, 100, 0.9, false});
  for (int k = 2; k <= 40 && old.stop_reason().empty(); ++k) {
    old.observe(Sample{k * 2e-6, 10.0, 0.0, 100, 0.99, true});
    if (old.stop_reason() == "settled") {
      EXPECT_DOUBLE_EQ(old.history().back().t, 16e-6);
    }
  }
  EXPECT_EQ(old.stop_reason(), "settled");
}

TEST(RunEnd, CrackedThroughMeansALooseZoneParticleFromTheRearRow) {
  // An aluminium wall of four rows of dx = 1 mm, top face at y = 0: row
  // centres at 0.5, 1.5, 2.5 and 3.5 mm depth. A failed particle of the third
  // row gives the damage depth 2.5/4 and no crack through; one of the rear
  // row 3.5/4 and the crack through. Outside the zone neither counts.
  const double dx = 1e-3;
  ScenarioSpec spec;
  spec.materials = {whipple::test_support::paper_aluminium()};
  spec.spacing = dx;
  spec.bodies = {whipple::test_support::block("wall", -20e-3, 20e-3, -4 * dx, 0.0)};
  spec.bodies[0].role = BodyRole::Wall;
  spec.settings.end_time = 1e-6;
  Simulation sim = whipple::test_support::make_simulation(spec);
  WallGeometry wall;
  wall.x0 = -20e-3; wall.x1 = 20e-3; wall.y_top = 0; wall.y_rear = -4 * dx;
  RunEndSettings zone = settings();
  zone.zone_half_width = 10e-3;
  RunEndMonitor end(zone, wall, line(), crossed_sensor(), nullptr);
  auto& ps = sim.particles();
  auto find = [&](double x, double y) {
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (std::abs(ps.x0[i] - x) < 0.1 * dx && std::abs(ps.y0[i] - y) < 0.1 * dx) return i;
    ADD_FAILURE() << "no particle at " << x << ", " << y;
    return std::size_t{0};
  };
  EXPECT_FALSE(end.measure(sim).through);
  ps.flags[find(15.5e-3, -3.5e-3)] |= kFailed;  // rear row, outside the 10 mm zone
  EXPECT_FALSE(end.measure(sim).through);
  ps.flags[find(0.5e-3, -2.5e-3)] |= kFailed;
  RunEndMonitor::Sample s = end.measure(sim);
  EXPECT_FALSE(s.through);
  EXPECT_NEAR(s.depth, 2.5 / 4.0, 1e-12);
  EXPECT_EQ(s.loose, 2);
  ps.flags[find(-0.5e-3, -3.5e-3)] |= kFailed;
  s = end.measure(sim);
  EXPECT_TRUE(s.through);
  EXPECT_NEAR(s.depth, 3.5 / 4.0, 1e-12);
}

TEST(RunEnd, WithoutAWallTheRunEndsOnceTheDebrisHasPassed) {
  auto sensor = crossed_sensor();
  RunEndMonitor end(settings(), WallGeometry{}, line(), sensor, nullptr);
  end.observe(Sample{1e-6, 0.0, 500.0, 0});
  EXPECT_EQ(end.stop_reason(), "");
  end.observe(Sample{2e-6, 0.0, 10.0, 0});  // exactly 1 % of what crossed
  EXPECT_EQ(end.stop_reason(), "flux_passed");
}

TEST(RunEnd, NothingEndsBeforeTheFirstDebrisCrossing) {
  auto sensor = std::make_shared<DebrisFluxSensor>(line());
  RunEndMonitor end(settings(), WallGeometry{}, line(), sensor, nullptr);
  end.observe(Sample{1e-6, 0.0, 0.0, 0});  // nothing pending, nothing crossed yet
  EXPECT_EQ(end.stop_reason(), "");
}

TEST(RunEnd, RejectsFractionsOutsideZeroOne) {
  RunEndSettings s = settings();
  s.settle_fraction = 1.0;
  EXPECT_THROW(RunEndMonitor(s, WallGeometry{}, line(), crossed_sensor(), nullptr), std::invalid_argument);
}
