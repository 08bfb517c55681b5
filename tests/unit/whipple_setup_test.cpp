// The `whipple:` kind (docs/whipple.md): the template builds the shield it
// describes, in the axisymmetric mode, with the sensor's rings and the wall
// as a disc; bad input is reported at its position.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "solver/cases/whipple_setup.h"
#include "solver/sensors/run_end.h"
#include "solver/simulation.h"
#include "study/input/scenario_io.h"

namespace ws = whipple::study;
namespace solver = whipple::solver;

namespace {
const std::string kSource = WHIPPLE_TEST_SOURCE_DIR;
}

TEST(WhippleSetup, TemplateBuildsTheShieldItDescribes) {
  const ws::LoadedScenario s = ws::load_scenario(kSource + "/templates/whipple/shot.yaml", {"resolution=coarse"});
  EXPECT_EQ(s.kind, "whipple");
  EXPECT_EQ(s.spec.settings.symmetry, solver::Symmetry::Axisymmetric);
  // Coarse: 4 rows through the thinner of t_b = 1.27 and t_w = 2.54 mm.
  EXPECT_DOUBLE_EQ(s.spec.spacing, 1.27e-3 / 4);
  const solver::BuiltScenario b = ws::build_loaded_scenario(s);
  const auto& ps = b.particles;
  double ring_mass[3] = {0, 0, 0}, ymin[3] = {1, 1, 1}, ymax[3] = {-1, -1, -1};
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const int k = ps.body[i];
    ring_mass[k] += 2 * M_PI * ps.mass[i];
    ymin[k] = std::min(ymin[k], ps.y[i]);
    ymax[k] = std::max(ymax[k], ps.y[i]);
  }
  const double rho = 2703.0, dx = 1.27e-3 / 4;
  // The sphere, d = 3.5 mm: 4/3 π (d/2)³ ρ = 60.7 mg, within the staircase
  // of a lattice of 5.5 cells across its radius (a few per cent).
  const double sphere = 4.0 / 3.0 * M_PI * std::pow(1.75e-3, 3) * rho;
  EXPECT_NEAR(ring_mass[0], sphere, 0.05 * sphere);
  // Bumper: a disc of radius 10 d = 35 mm and 1.27 mm, rear face at S = 101.6 mm.
  EXPECT_NEAR(ring_mass[1], M_PI * 35e-3 * 35e-3 * 1.27e-3 * rho, 1e-9);
  EXPECT_NEAR(ymin[1], 101.6e-3 + 0.5 * dx, 1e-12);
  // Wall: radius S, 2.54 mm below y = 0.
  EXPECT_NEAR(ring_mass[2], M_PI * 101.6e-3 * 101.6e-3 * 2.54e-3 * rho, 1e-9);
  EXPECT_NEAR(ymax[2], -0.5 * dx, 1e-12);
  // The sphere's lowest row half a spacing above the bumper's front face.
  EXPECT_GT(ymin[0], 101.6e-3 + 1.27e-3);
  EXPECT_LT(ymin[0], 101.6e-3 + 1.27e-3 + 1.5 * dx);
}

TEST(WhippleSetup, SensorAndWallAreRingsAboutTheAxis) {
  solver::WhippleParams p;
  p.materials.resize(1);
  p.materials[0].eos.rho0 = 2700;
  const solver::WhippleSetup s = solver::build_whipple_setup(p);
  EXPECT_TRUE(s.impact.sensor.rings);
  EXPECT_DOUBLE_EQ(s.impact.sensor.x0, 0.0);
  EXPECT_DOUBLE_EQ(s.impact.sensor.x1, p.standoff);
  EXPECT_TRUE(s.impact.wall.rings);
  EXPECT_DOUBLE_EQ(s.impact.wall.half_width(), p.standoff);
  // t_ref = 1.5 (S + t_b)/V + 4 µs/mm × t_w at 7 km/s: 22.05 + 10.16 µs.
  EXPECT_NEAR(s.impact.reference_time, 1.5 * (101.6e-3 + 1.27e-3) / 7000 + 4e-3 * 2.54e-3, 1e-15);
  p.standoff = 2e-3;  // shorter than the 3 mm sphere
  EXPECT_THROW(solver::build_whipple_setup(p), std::invalid_argument);
}

TEST(WhippleSetup, BadInputIsPositioned) {
  try {
    ws::load_scenario(kSource + "/templates/whipple/shot.yaml", {"resolution=medium"});
    FAIL() << "no error";
  } catch (const ws::InputError& e) {
    EXPECT_EQ(e.line(), 21);
    EXPECT_NE(e.message().find("unknown resolution `medium`"), std::string::npos) << e.what();
  }
  try {
    ws::load_scenario(kSource + "/templates/whipple/shot.yaml", {"standoff=2mm"});
    FAIL() << "no error";
  } catch (const ws::InputError& e) {
    EXPECT_EQ(e.line(), 16);
    EXPECT_NE(e.message().find("shorter than the projectile"), std::string::npos) << e.what();
  }
}

TEST(WhippleSetup, ArtificialStressReachesTheSolverWithTheKindsHOverDx) {
  std::ifstream in(kSource + "/templates/whipple/shot.yaml");
  std::stringstream text;
  text << in.rdbuf() << "  artificial_stress: {epsilon: 0.3}\n";
  ws::YamlDocument doc = ws::YamlDocument::load_string(text.str(), kSource + "/templates/whipple/test.yaml");
  const ws::LoadedScenario s = ws::read_scenario_document(doc, {"resolution=coarse"});
  EXPECT_DOUBLE_EQ(s.spec.settings.artificial_stress.epsilon, 0.3);
  EXPECT_DOUBLE_EQ(s.spec.settings.artificial_stress.h_over_dx, 1.2);  // the kind's h = 1.2 Δx
  // Off in the template itself.
  EXPECT_EQ(ws::load_scenario(kSource + "/templates/whipple/shot.yaml", {}).spec.settings.artificial_stress.epsilon,
            0.0);
}

// The kind keeps the run end its JSC results were measured with
// (docs/whipple.md): a wall cracked through may settle, after a 10 µs calm;
// the paper kind's 30 µs and no settling once cut through (docs/walls.md
// "End time") were measured on laminate and hybrid walls. `time:` still
// overrides both.
TEST(WhippleSetup, RunEndKeepsTheRuleTheKindWasMeasuredWith) {
  auto run_end_of = [](const std::string& time) {
    std::ifstream in(kSource + "/templates/whipple/shot.yaml");
    std::stringstream text;
    text << in.rdbuf() << time;
    ws::YamlDocument doc = ws::YamlDocument::load_string(text.str(), kSource + "/templates/whipple/test.yaml");
    const ws::LoadedScenario s = ws::read_scenario_document(doc, {"resolution=coarse"});
    solver::BuiltScenario b = ws::build_loaded_scenario(s);
    solver::Simulation sim(std::move(b.model), std::move(b.particles), s.spec.settings);
    ws::RunExtras ex;
    for (const auto& make : s.extras) make(sim, ex);
    std::shared_ptr<const solver::RunEndMonitor> end;
    for (const auto& o : ex.observers)
      if (auto m = std::dynamic_pointer_cast<const solver::RunEndMonitor>(o)) end = m;
    if (!end) throw std::runtime_error("no run-end monitor attached");
    return end->settings();
  };
  const solver::RunEndSettings kept = run_end_of("");
  EXPECT_TRUE(kept.settle_cracked_through);
  EXPECT_DOUBLE_EQ(kept.quiet_time, 10e-6);
  const solver::RunEndSettings asked = run_end_of("  time: {settle_cracked_through: false, quiet_time: 30 us}\n");
  EXPECT_FALSE(asked.settle_cracked_through);
  EXPECT_DOUBLE_EQ(asked.quiet_time, 30e-6);
}
