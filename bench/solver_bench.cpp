// Solver throughput. Run: build/whipple_bench [--benchmark_filter=...]
//   BM_Derivatives/threads:T      one full derivative evaluation (EOS, grid,
//                                 pair loop, stress rates) of a 400 × 400
//                                 aluminium block (160,000 particles)
//   BM_DerivativesAxisymmetric/T  the same block as rings about x = 0 (its
//                                 inner face on the axis: mirror images and
//                                 ring terms, docs/axisymmetry.md)
//   BM_Step/N                     one RK4 step (4 evaluations + strength,
//                                 damage) for N particles: cost per particle
//                                 should stay flat from 10k to 1M
//   BM_ProjectileOnShield         the default impact: wall time per simulated µs
//   BM_GradedPairs/levels:L       the pair loop on a graded model (a fine
//                                 0.125 mm core in a field graded to 2 mm,
//                                 as the paper preset `default`) with the
//                                 level grid (L = 1) or one grid of cells
//                                 2 h_max (L = 0), 1 thread
#include <benchmark/benchmark.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include <cmath>

#include "solver/physics/sph_forces.h"
#include "solver/kernel.h"
#include "solver/scenario.h"
#include "solver/simulation.h"
#include "../tests/support/paper_materials.h"

using namespace whipple::solver;

namespace {

void set_threads(int n) {
#ifdef _OPENMP
  omp_set_num_threads(n);
#endif
}

// A square aluminium block of side n particles under a converging,
// shearing velocity field, so viscosity, strength and the Jaumann terms all
// do real work.
Simulation block(int n, Symmetry symmetry = Symmetry::PlaneStrain) {
  const double dx = 0.1e-3;
  ScenarioSpec spec;
  spec.settings.symmetry = symmetry;
  spec.materials = {whipple::test_support::paper_aluminium()};
  spec.spacing = dx;
  BodySpec b;
  b.name = "block";
  b.x0 = 0; b.x1 = n * dx; b.y0 = 0; b.y1 = n * dx;
  spec.bodies = {b};
  auto built = build_scenario(spec);
  auto& ps = built.particles;
  const double c = 0.5 * n * dx;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    ps.vx[i] = -1e4 * (ps.x[i] - c) + 3e3 * (ps.y[i] - c);
    ps.vy[i] = -1e4 * (ps.y[i] - c);
    ps.rho[i] *= 1.0 + 0.01 * std::sin(ps.x[i] / dx);
  }
  return Simulation(std::move(built.model), std::move(ps), spec.settings);
}

void derivatives(benchmark::State& state, Symmetry symmetry) {
  set_threads(static_cast<int>(state.range(0)));
  auto sim = block(400, symmetry);
  sim.evaluate_rates();
  const std::uint64_t pairs0 = sim.pair_interactions();
  std::uint64_t evaluations = 0;
  for (auto _ : state) {
    sim.evaluate_rates();
    ++evaluations;
  }
  const double pairs_per_eval = double(sim.pair_interactions() - pairs0) / evaluations;
  state.SetItemsProcessed(evaluations * sim.particles().size());
  // Where an evaluation's time goes (ms per evaluation, the warm-up included
  // once): the phases that do not halve with two threads are the serial part.
  const auto& t = sim.timings();
  const double per = 1e3 / double(evaluations + 1);
  state.counters["eos_ms"] = t.eos * per;
  state.counters["grid_ms"] = t.grid * per;
  state.counters["pairs_ms"] = t.pairs * per;
  state.counters["stress_ms"] = t.stress * per;
  state.counters["particles"] = double(sim.particles().size());
  state.counters["pairs/s"] = benchmark::Counter(pairs_per_eval * evaluations, benchmark::Counter::kIsRate);
  state.counters["neighbours"] = pairs_per_eval / sim.particles().size();
  state.counters["threads"] = double(state.range(0));
}

void BM_Derivatives(benchmark::State& state) { derivatives(state, Symmetry::PlaneStrain); }
BENCHMARK(BM_Derivatives)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_DerivativesAxisymmetric(benchmark::State& state) { derivatives(state, Symmetry::Axisymmetric); }
BENCHMARK(BM_DerivativesAxisymmetric)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Step(benchmark::State& state) {
  set_threads(2);
  const int side = static_cast<int>(std::lround(std::sqrt(double(state.range(0)))));
  auto sim = block(side);
  sim.step();
  for (auto _ : state) sim.step();
  // One item = one particle advanced by one full RK4 step.
  state.SetItemsProcessed(state.iterations() * sim.particles().size());
  state.counters["particles"] = double(sim.particles().size());
  // Seconds per particle per step (inverted rate): flat when the cost is linear in N.
  state.counters["s/particle/step"] = benchmark::Counter(
      double(state.iterations() * sim.particles().size()),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Step)->Arg(10000)->Arg(40000)->Arg(160000)->Arg(640000)->Arg(1000000)
    ->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

void BM_ProjectileOnShield(benchmark::State& state) {
  set_threads(2);
  for (auto _ : state) {
    ScenarioSpec spec;
    spec.materials = {whipple::test_support::paper_aluminium()};
    spec.spacing = 0.1e-3;
    BodySpec p; p.name = "projectile"; p.role = BodyRole::Projectile;
    p.x0 = -1e-3; p.x1 = 1e-3; p.y0 = 0.05e-3; p.y1 = 2.05e-3; p.vy = -4000;
    BodySpec s; s.name = "shield"; s.role = BodyRole::Shield;
    s.x0 = -15e-3; s.x1 = 15e-3; s.y0 = -1.4e-3; s.y1 = 0;
    spec.bodies = {p, s};
    spec.settings.end_time = 2e-6;
    auto built = build_scenario(spec);
    Simulation sim(std::move(built.model), std::move(built.particles), spec.settings);
    sim.run();
    state.counters["wall_s_per_sim_us"] = sim.wall_seconds() / (sim.time() * 1e6);
    state.counters["particles"] = double(sim.particles().size());
    state.counters["steps"] = double(sim.step_count());
  }
}
BENCHMARK(BM_ProjectileOnShield)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

// A 20 × 16 mm core at 0.125 mm flanked on both sides by bands of 0.25, 0.5,
// 1 and 2 mm spacing, each twice as wide as the one inside it; every band is
// bonded to its neighbours, so the whole is one continuum.
Simulation graded() {
  ScenarioSpec spec;
  spec.materials = {whipple::test_support::paper_aluminium()};
  spec.spacing = 0.125e-3;
  double edge = 10e-3, sp = 0.125e-3;
  BodySpec core;
  core.name = "core";
  core.x0 = -edge; core.x1 = edge; core.y0 = -16e-3; core.y1 = 0;
  spec.bodies = {core};
  for (int b = 1; b <= 4; ++b) {
    sp *= 2;
    for (int side : {-1, 1}) {
      BodySpec band = core;
      band.name = "band" + std::to_string(b) + (side < 0 ? "L" : "R");
      band.spacing = sp;
      band.x0 = side < 0 ? -2 * edge : edge;
      band.x1 = side < 0 ? -edge : 2 * edge;
      spec.bodies.push_back(band);
    }
    edge *= 2;
  }
  for (const auto& a : spec.bodies)
    for (const auto& b : spec.bodies) spec.bonded.emplace_back(a.name, b.name);
  auto built = build_scenario(spec);
  auto& ps = built.particles;
  for (std::size_t i = 0; i < ps.size(); ++i) ps.vy[i] = -50.0 * std::exp(-std::abs(ps.x[i]) / 10e-3);
  return Simulation(std::move(built.model), std::move(ps), {});
}

void BM_GradedPairs(benchmark::State& state) {
  set_threads(1);
  auto sim = graded();
  sim.evaluate_rates();  // EOS state for the pair loop
  const ParticleSet& ps = sim.particles();
  NeighborGrid grid;
  double hmax = 0;
  for (double h : ps.h) hmax = std::max(hmax, h);
  auto build = [&] {
    if (state.range(0))
      grid.build_levels(ps.x.data(), ps.y.data(), ps.h.data(), ps.size(), kernel::kSupport, {});
    else
      grid.build(ps.x.data(), ps.y.data(), ps.size(), kernel::kSupport * hmax, {});
  };
  PairForces forces;
  Derivatives out;
  std::uint64_t pairs = 0;
  for (auto _ : state) {
    build();
    forces.evaluate(ps, grid, sim.model().interactions, {}, {}, out);
    pairs += forces.last_pair_count();
  }
  state.SetItemsProcessed(state.iterations() * ps.size());
  state.counters["particles"] = double(ps.size());
  state.counters["neighbours"] = double(pairs) / (state.iterations() * ps.size());
}
BENCHMARK(BM_GradedPairs)->ArgName("levels")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
