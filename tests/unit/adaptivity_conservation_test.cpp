// Particle generation and merger (section 2.5, steps 5-6; docs/adaptivity.md):
// every single generation and merger conserves mass,
// momentum and total energy; the mesh stays conforming; fractured material
// gets no new particles; the cap holds; bad parameters name themselves.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "solver/adaptivity/adaptivity_summary.h"
#include "solver/adaptivity/particle_adaptivity.h"
#include "solver/output/run_summary.h"
#include "solver/scenario.h"
#include "support/paper_materials.h"

using namespace whipple::solver;

namespace {

Material aluminium() {
  Material m = whipple::test_support::paper_aluminium();  // Table 1
  m.damage.enabled = false;
  return m;
}

// A 24 × 12 plate of spacing 1 mm in two layers of 6 rows each.
BuiltScenario plate() {
  ScenarioSpec spec;
  spec.name = "plate";
  spec.materials = {aluminium()};
  spec.spacing = 1e-3;
  spec.h_over_dx = 1.2;
  BodySpec b;
  b.name = "plate";
  b.x0 = 0; b.x1 = 24e-3; b.y0 = 0; b.y1 = 12e-3;
  b.layers = {{"top", 0, 6e-3, 0.0}, {"bottom", 0, 6e-3, 0.0}};
  spec.bodies = {b};
  return build_scenario(spec);
}

struct Totals {
  double m = 0, px = 0, py = 0, E = 0, p_scale = 0;
};
Totals totals(const ParticleSet& ps) {
  Totals t;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const double m = ps.mass[i];
    t.m += m;
    t.px += m * ps.vx[i];
    t.py += m * ps.vy[i];
    t.E += 0.5 * m * (ps.vx[i] * ps.vx[i] + ps.vy[i] * ps.vy[i]) + m * ps.e[i];
    t.p_scale += m * std::hypot(ps.vx[i], ps.vy[i]);
  }
  return t;
}

// Stretches the plate by (sx, sy) about its corner, with random jitter and
// random velocities, energies, stresses, densities and damage; then pushes
// `close_pairs` random particles right next to a lattice neighbour.
void randomise(ParticleSet& ps, std::mt19937_64& rng, double sx, double sy, int close_pairs) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  const double dx = 1e-3;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    ps.x[i] = ps.x0[i] * sx + 0.1 * dx * u(rng);
    ps.y[i] = ps.y0[i] * sy + 0.1 * dx * u(rng);
    ps.vx[i] = 2000.0 * u(rng);
    ps.vy[i] = 2000.0 * u(rng);
    ps.e[i] = 1e6 * u01(rng);
    ps.rho[i] = 2785.0 * (0.4 + 0.8 * u01(rng));
    ps.sxx[i] = 2e8 * u(rng); ps.syy[i] = 2e8 * u(rng);
    ps.sxy[i] = 1e8 * u(rng); ps.szz[i] = -(ps.sxx[i] + ps.syy[i]);
    ps.damage[i] = 0.9 * u01(rng);
    ps.eps_p[i] = 0.5 * u01(rng);
    ps.mass[i] *= 0.8 + 0.4 * u01(rng);
  }
  std::uniform_int_distribution<std::size_t> pick(0, ps.size() - 2);
  for (int k = 0; k < close_pairs; ++k) {
    const std::size_t i = pick(rng);
    if (ps.layer[i] != ps.layer[i + 1]) continue;
    ps.x[i + 1] = ps.x[i] + 0.05 * dx * u(rng);  // i + 1 is i's lattice neighbour in x
    ps.y[i + 1] = ps.y[i] + 0.05 * dx * u(rng);
  }
}

}  // namespace

TEST(AdaptivityConservation, EveryGenerationAndMergerConservesMassMomentumEnergy) {
  std::uint64_t generations = 0, mergers = 0;
  for (int seed = 1; seed <= 8; ++seed) {
    std::mt19937_64 rng(seed);
    BuiltScenario sc = plate();
    ParticleSet& ps = sc.particles;
    std::uniform_real_distribution<double> stretch(1.5, 2.6);
    randomise(ps, rng, stretch(rng), stretch(rng), 12);

    ParticleAdaptivity adapt;
    adapt.initialize(sc.model, ps);
    Totals before = totals(ps);
    const Totals reference = before;
    int events = 0;
    adapt.set_event_hook([&](AdaptEvent, const ParticleSet& now) {
      const Totals after = totals(now);
      // Relative 1e-12 of the totals (momentum: of Σ m|u|, since the random
      // net momentum may be near zero).
      EXPECT_NEAR(after.m, before.m, 1e-12 * reference.m);
      EXPECT_NEAR(after.px, before.px, 1e-12 * reference.p_scale);
      EXPECT_NEAR(after.py, before.py, 1e-12 * reference.p_scale);
      EXPECT_NEAR(after.E, before.E, 1e-12 * reference.E);
      before = after;
      ++events;
    });
    for (int pass = 0; pass < 3; ++pass) {
      adapt.apply(ps, sc.model);
      for (std::size_t i = 0; i < ps.size(); ++i) ASSERT_GT(ps.mass[i], 0.0);
      ASSERT_EQ(adapt.mesh().check(), "");
      // Stretch further so the refined mesh generates again.
      for (std::size_t i = 0; i < ps.size(); ++i) { ps.x[i] *= 1.3; ps.y[i] *= 1.3; }
    }
    const Totals end = totals(ps);
    EXPECT_NEAR(end.m, reference.m, 1e-12 * reference.m);
    EXPECT_NEAR(end.E, reference.E, 1e-12 * reference.E);
    EXPECT_EQ(static_cast<std::uint64_t>(events), adapt.generated_count() + adapt.merged_count());
    generations += adapt.generated_count();
    mergers += adapt.merged_count();
  }
  // The test exercises both operations many times.
  EXPECT_GT(generations, 1000u);
  EXPECT_GT(mergers, 30u);
}

TEST(AdaptivityConservation, UnstretchedLatticeIsMeshedAndLeftAlone) {
  BuiltScenario sc = plate();
  const std::size_t n0 = sc.particles.size();
  ParticleAdaptivity adapt;
  adapt.apply(sc.particles, sc.model);
  // Two triangles per lattice square, within each 24 × 6 layer: 2 · 23 · 5 each.
  EXPECT_EQ(adapt.mesh().alive_count(), 2u * 2u * 23u * 5u);
  EXPECT_EQ(sc.particles.size(), n0);
  EXPECT_EQ(adapt.generated_count(), 0u);
  EXPECT_EQ(adapt.merged_count(), 0u);
  ASSERT_EQ(adapt.layer_spacing().size(), 2u);
  EXPECT_NEAR(adapt.layer_spacing()[0], 1e-3, 1e-12);
  // Elements never span the two layers.
  std::vector<int> layer_of_id(n0);
  for (std::size_t i = 0; i < n0; ++i) layer_of_id[static_cast<std::size_t>(sc.particles.id[i])] = sc.particles.layer[i];
  for (const auto& t : adapt.mesh().elements())
    for (auto v : t.v) EXPECT_EQ(layer_of_id[static_cast<std::size_t>(v)], t.layer);
}

TEST(AdaptivityConservation, NewParticleReproducesALinearVelocityFieldAndTakesItsElementsLayer) {
  BuiltScenario sc = plate();
  ParticleSet& ps = sc.particles;
  const std::size_t n0 = ps.size();
  // Uniform stretch 1.6 with a linear velocity field u = A x + b.
  for (std::size_t i = 0; i < n0; ++i) {
    ps.x[i] = 1.6 * ps.x0[i]; ps.y[i] = 1.6 * ps.y0[i];
    ps.vx[i] = 100.0 + 3e4 * ps.x[i] - 1e4 * ps.y[i];
    ps.vy[i] = -50.0 + 2e4 * ps.x[i] + 5e3 * ps.y[i];
    ps.rho[i] = 2785.0 / (1.6 * 1.6);
  }
  ParticleAdaptivity adapt;
  adapt.apply(ps, sc.model);
  // 1.6 √2 Δx > 2 Δx: every lattice diagonal (23 · 5 per layer) is bisected.
  EXPECT_EQ(adapt.generated_count(), 2u * 23u * 5u);
  ASSERT_EQ(ps.size(), n0 + adapt.generated_count());
  for (std::size_t q = n0; q < ps.size(); ++q) {
    // At the centre of mass of its donations the averaged velocity is the field's.
    EXPECT_NEAR(ps.vx[q], 100.0 + 3e4 * ps.x[q] - 1e4 * ps.y[q], 1e-9);
    EXPECT_NEAR(ps.vy[q], -50.0 + 2e4 * ps.x[q] + 5e3 * ps.y[q], 1e-9);
    // h = 1.2 sqrt(m/ρ) bounded by the parents' h, all 1.2 Δx here.
    EXPECT_EQ(ps.material[q], 0);
    EXPECT_EQ(ps.body[q], 0);
    EXPECT_NEAR(ps.h[q], 1.2e-3, 1e-15);
  }
  // A diagonal far from the plate's edges: each end point lies on two
  // diagonals and loses (A_T + A_U)/6 = Δx²λ²/6 of its dual area Δx²λ² to
  // each, so it gives m0/6 to each midpoint, which has m0/3 (m0 = ρ0 Δx²).
  // Parents give the mean of their two shares, so the edge vertices, whose
  // duals are smaller than their masses say, perturb this along the chain of
  // splits; 1 % bounds that within three cells of the edges.
  const double m0 = 2785.0 * 1e-6;
  std::size_t interior = 0;
  for (std::size_t q = n0; q < ps.size(); ++q) {
    const double xr = ps.x[q] / 1.6, yr = ps.y[q] / 1.6;
    if (xr > 3e-3 && xr < 21e-3 && ((yr > 2e-3 && yr < 4e-3) || (yr > 8e-3 && yr < 10e-3))) {
      EXPECT_NEAR(ps.mass[q], m0 / 3.0, 1e-2 * m0 / 3.0);
      ++interior;
    }
  }
  EXPECT_GT(interior, 10u);
  EXPECT_EQ(adapt.mesh().check(), "");
}

// Axisymmetric (docs/axisymmetry.md): the plate's particles as rings,
// m = ρ0 r Δx² per radian. Masses, momenta and energies per radian add as
// in plane strain; a particle's area is m/(ρ r), so a new ring's h is
// (h/Δx)·sqrt(m/(ρ r)) where the plane-strain rule, sqrt(m/ρ), would give a
// length of the order of sqrt(r) metres' worth and be clamped to a parent.
TEST(AdaptivityConservation, AxisymmetricRingsAreSizedByTheirAreaAndConserveAxialMomentum) {
  BuiltScenario sc = plate();
  ParticleSet& ps = sc.particles;
  const std::size_t n0 = ps.size();
  const double dx = 1e-3, rho0 = 2785.0, lambda = 1.6;
  for (std::size_t i = 0; i < n0; ++i) {
    ASSERT_GT(ps.x0[i], 0.0);
    ps.mass[i] = rho0 * ps.x0[i] * dx * dx;  // per radian
    // Unequal parents (1.0 and 1.5 mm in alternate columns), so that the
    // clamp to the parents' h does not decide a new particle's h.
    ps.h[i] = (static_cast<int>(std::floor(ps.x0[i] / dx)) % 2 ? 1.0 : 1.5) * dx;
    ps.x[i] = lambda * ps.x0[i]; ps.y[i] = lambda * ps.y0[i];
    ps.vx[i] = 300.0 * ps.x[i] / 24e-3;
    ps.vy[i] = -2000.0 + 500.0 * ps.y[i] / 12e-3;
    ps.e[i] = 1e5;
    ps.rho[i] = rho0 / (lambda * lambda * lambda);  // a spherical dilatation
  }
  const Totals before = totals(ps);
  ParticleAdaptivity adapt;
  adapt.apply(ps, sc.model, {}, Symmetry::Axisymmetric);
  ASSERT_GT(adapt.generated_count(), 100u);
  const Totals after = totals(ps);
  EXPECT_NEAR(after.m, before.m, 1e-12 * before.m);
  EXPECT_NEAR(after.py, before.py, 1e-12 * before.p_scale);  // the axial momentum
  EXPECT_NEAR(after.E, before.E, 1e-12 * before.E);
  // The layer's h/Δx from the initial rings' areas Δx²: the mean of 1.0 and 1.5.
  const double ratio = 1.25;
  std::size_t inside_clamp = 0;
  for (std::size_t q = n0; q < ps.size(); ++q) {
    const double area = ps.mass[q] / (ps.rho[q] * ps.x[q]);
    const double h = ratio * std::sqrt(area);
    if (h > 1.0 * dx + 1e-12 && h < 1.5 * dx - 1e-12) {
      EXPECT_NEAR(ps.h[q], h, 1e-12 * h);
      ++inside_clamp;
    }
  }
  // Interior new rings have a third of a cell's mass: h ≈ 1.25 Δx λ / √3 ≈ 1.15 mm.
  EXPECT_GT(inside_clamp, adapt.generated_count() / 2);
  EXPECT_EQ(adapt.mesh().check(), "");
}

TEST(AdaptivityConservation, FracturedMaterialGetsNoNewParticles) {
  BuiltScenario sc = plate();
  ParticleSet& ps = sc.particles;
  const std::size_t n0 = ps.size();
  for (std::size_t i = 0; i < n0; ++i) {
    ps.x[i] = 1.8 * ps.x0[i]; ps.y[i] = 1.8 * ps.y0[i];
    if (ps.x0[i] < 12e-3) {  // left half fractured: JC damage reached 1
      ps.damage[i] = 1.0;
      ps.flags[i] |= kFailed;
    }
  }
  ParticleAdaptivity adapt;
  adapt.apply(ps, sc.model);
  EXPECT_GT(adapt.generated_count(), 0u);  // the intact right half refines
  for (std::size_t q = n0; q < ps.size(); ++q) EXPECT_GT(ps.x[q], 1.8 * 12e-3);
  // Every element touching a failed particle has left the mesh.
  std::vector<int> failed_id(ps.size() + 1, 0);
  for (std::size_t i = 0; i < ps.size(); ++i) failed_id[static_cast<std::size_t>(ps.id[i])] = ps.has(i, kFailed);
  for (const auto& t : adapt.mesh().elements()) {
    if (!t.alive) continue;
    for (auto v : t.v) EXPECT_EQ(failed_id[static_cast<std::size_t>(v)], 0);
  }
  EXPECT_EQ(adapt.mesh().check(), "");
}

// The cascade seen in a fine wall run (docs/adaptivity.md "The mass floor"):
// a layer that keeps opening without fracturing is refilled by particles
// made from made particles, each at most half the lighter donor. Here the
// plate is drawn out along y by 1.5 per check, twelve times, merger off.
// Without a floor the lightest particle falls far below 1e-3 of the lattice
// mass m0 = ρ0Δx²; with the default floor of 1e-3 none does, the refused
// elements are counted, and mass, momentum and energy are still conserved.
TEST(AdaptivityConservation, TheMassFloorStopsTheCascadeOfEverLighterParticles) {
  const double m0 = 2785.0 * 1e-6;  // the lattice mass ρ0 Δx², kg/m
  struct Outcome {
    double lightest = 0;
    std::uint64_t generated = 0, below_floor = 0;
  };
  auto draw_out = [&](double floor) {
    BuiltScenario sc = plate();
    ParticleSet& ps = sc.particles;
    for (std::size_t i = 0; i < ps.size(); ++i) ps.vy[i] = 1000.0 * ps.y0[i] / 12e-3;
    AdaptivitySettings s;
    s.merger = false;
    s.min_mass_fraction = floor;
    ParticleAdaptivity adapt(s);
    const Totals before = totals(ps);
    double stretch = 1.0;
    for (int pass = 0; pass < 12; ++pass) {
      stretch *= 1.5;
      for (std::size_t i = 0; i < ps.size(); ++i) ps.y[i] = ps.y0[i] * stretch;
      adapt.apply(ps, sc.model);
      EXPECT_EQ(adapt.mesh().check(), "");
    }
    const Totals after = totals(ps);
    EXPECT_NEAR(after.m, before.m, 1e-12 * before.m);
    EXPECT_NEAR(after.py, before.py, 1e-12 * before.p_scale);
    EXPECT_NEAR(after.E, before.E, 1e-12 * before.E);
    Outcome o;
    o.lightest = *std::min_element(ps.mass.begin(), ps.mass.end());
    o.generated = adapt.generated_count();
    o.below_floor = adapt.elements_below_mass_floor();
    return o;
  };
  const Outcome without = draw_out(0.0);
  const Outcome with = draw_out(1e-3);
  auto g = [](double v) { std::ostringstream o; o << v; return o.str(); };
  RecordProperty("lightest_without_floor_over_m0", g(without.lightest / m0));
  RecordProperty("lightest_with_floor_over_m0", g(with.lightest / m0));
  RecordProperty("elements_below_floor", std::to_string(with.below_floor));
  RecordProperty("generated_without_with", std::to_string(without.generated) + " " + std::to_string(with.generated));
  EXPECT_LT(without.lightest, 1e-4 * m0);  // the cascade, unchecked
  EXPECT_EQ(without.below_floor, 0u);
  EXPECT_GE(with.lightest, 1e-3 * m0 * (1 - 1e-12));
  EXPECT_GT(with.below_floor, 0u);
  EXPECT_GT(with.generated, 1000u);  // generation still works above the floor
}

TEST(AdaptivityConservation, ParticleCapStopsGeneration) {
  BuiltScenario sc = plate();
  ParticleSet& ps = sc.particles;
  const std::size_t n0 = ps.size();
  for (std::size_t i = 0; i < n0; ++i) { ps.x[i] = 2.0 * ps.x0[i]; ps.y[i] = 2.0 * ps.y0[i]; }
  AdaptivitySettings s;
  s.max_particles = n0 + 7;
  ParticleAdaptivity adapt(s);
  adapt.apply(ps, sc.model);
  EXPECT_EQ(ps.size(), n0 + 7);
  EXPECT_EQ(adapt.generated_count(), 7u);
  EXPECT_TRUE(adapt.cap_reached());
  adapt.apply(ps, sc.model);
  EXPECT_EQ(ps.size(), n0 + 7);
}

TEST(AdaptivityConservation, InvalidParametersNameThemselves) {
  auto parameter_of = [](AdaptivitySettings s) -> std::string {
    try {
      s.validate();
    } catch (const AdaptivityParameterError& e) {
      EXPECT_NE(std::string(e.what()).find(e.parameter()), std::string::npos);
      return e.parameter();
    }
    return "";
  };
  AdaptivitySettings s;
  EXPECT_EQ(parameter_of(s), "");
  s.interval = 0;
  EXPECT_EQ(parameter_of(s), "interval");
  s = {}; s.generation_stretch = 1.4;
  EXPECT_EQ(parameter_of(s), "generation_stretch");
  s = {}; s.merge_distance = 1.2;  // not below half of 2.0
  EXPECT_EQ(parameter_of(s), "merge_distance");
  s = {}; s.merge_distance = 0.0;
  EXPECT_EQ(parameter_of(s), "merge_distance");
  s = {}; s.max_particles = 0;
  EXPECT_EQ(parameter_of(s), "max_particles");
  s = {}; s.h_over_dx = 3.0;
  EXPECT_EQ(parameter_of(s), "h_over_dx");
  s = {}; s.min_mass_fraction = 0.2;
  EXPECT_EQ(parameter_of(s), "min_mass_fraction");
  s = {}; s.min_mass_fraction = -1e-3;
  EXPECT_EQ(parameter_of(s), "min_mass_fraction");
  s = {}; s.interval = -3;
  EXPECT_THROW(ParticleAdaptivity{s}, std::invalid_argument);
}

TEST(AdaptivityConservation, RunSummaryCountsGeneratedAndMergedParticles) {
  BuiltScenario sc = plate();
  SimulationSettings settings;
  settings.end_time = 1e-6;
  Simulation sim(sc.model, sc.particles, settings);
  output::RunRecorder recorder;
  recorder.on_start(sim);
  const std::size_t n0 = sim.particles().size();
  ParticleSet& ps = sim.particles();
  for (std::size_t i = 0; i < ps.size(); ++i) { ps.x[i] = 1.6 * ps.x0[i]; ps.y[i] = 1.6 * ps.y0[i]; }
  ps.x[1] = ps.x[0] + 1e-5;  // one close pair: one merger
  ps.y[1] = ps.y[0];
  ParticleAdaptivity adapt;
  adapt.apply(sim);
  ASSERT_EQ(adapt.merged_count(), 1u);
  ASSERT_EQ(sim.particles().size(), n0 + adapt.generated_count() - 1);
  AdaptivitySummary summary(adapt);
  std::ostringstream out;
  output::write_run_summary(out, sim, recorder, {}, {&summary});
  const std::string json = out.str();
  auto number_after = [&](const std::string& key, std::size_t from) {
    const std::size_t k = json.find("\"" + key + "\"", from);
    EXPECT_NE(k, std::string::npos) << key;
    return std::stoull(json.substr(json.find(':', k) + 1));
  };
  const std::size_t particles = json.find("\"particles\"");
  ASSERT_NE(particles, std::string::npos);
  EXPECT_EQ(number_after("generated", particles), adapt.generated_count());
  EXPECT_EQ(number_after("merged", particles), 1u);
  EXPECT_EQ(number_after("removed", particles), 0u);  // the count balance closes
  const std::size_t section = json.find("\"adaptivity\"");
  ASSERT_NE(section, std::string::npos);
  EXPECT_EQ(number_after("generated", section), adapt.generated_count());
}
