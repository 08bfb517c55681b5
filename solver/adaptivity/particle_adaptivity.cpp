#include "solver/adaptivity/particle_adaptivity.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numeric>
#include <sstream>

#include "solver/checkpoint/archive.h"

namespace whipple::solver {

namespace {

constexpr std::int32_t kBrokenFlags = kFailed | kFibreFailed;
// Material that is intact but must not gain particles now: melted (it may
// resolidify, so the element is kept), prescribed-velocity or not yet active.
constexpr std::int32_t kFrozenFlags = kMelted | kDriven | kInactive;
// Failure states a merged particle inherits from either parent.
constexpr std::int32_t kInheritedFlags = kFailed | kFibreFailed | kMatrixFailed | kMelted;

inline int next(int k) { return k == 2 ? 0 : k + 1; }
inline int prev(int k) { return k == 0 ? 2 : k - 1; }

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

void AdaptivitySettings::validate() const {
  if (interval <= 0)
    throw AdaptivityParameterError("interval", "adaptivity parameter `interval` must be a positive "
                                               "number of steps (got " + std::to_string(interval) + ")");
  if (!(generation_stretch > std::sqrt(2.0)) || !std::isfinite(generation_stretch))
    throw AdaptivityParameterError(
        "generation_stretch",
        "adaptivity parameter `generation_stretch` must exceed sqrt(2) = 1.414 (the diagonal of the "
        "unstretched lattice, in lattice spacings), got " + number(generation_stretch));
  if (!(merge_distance > 0) || !std::isfinite(merge_distance))
    throw AdaptivityParameterError("merge_distance",
                                   "adaptivity parameter `merge_distance` must be positive, got " +
                                       number(merge_distance));
  if (!(merge_distance < 0.5 * generation_stretch))
    throw AdaptivityParameterError(
        "merge_distance",
        "adaptivity parameter `merge_distance` (" + number(merge_distance) +
            ") must be below half of `generation_stretch` (" + number(0.5 * generation_stretch) +
            "): a new particle sits about half an edge from its parents and would be merged back");
  if (max_particles == 0)
    throw AdaptivityParameterError("max_particles",
                                   "adaptivity parameter `max_particles` must be positive");
  if (!(min_mass_fraction >= 0.0 && min_mass_fraction <= 0.1))
    throw AdaptivityParameterError("min_mass_fraction",
                                   "adaptivity parameter `min_mass_fraction` must lie in [0, 0.1] (a "
                                   "fraction of the lattice mass; new particles of the unstretched "
                                   "lattice have about 1/3 of it), got " + number(min_mass_fraction));
  if (h_over_dx != 0.0 && !(h_over_dx >= 1.0 && h_over_dx <= 2.0))
    throw AdaptivityParameterError("h_over_dx",
                                   "adaptivity parameter `h_over_dx` must be 0 (the scenario's) or lie "
                                   "in [1, 2], got " + number(h_over_dx));
}

ParticleAdaptivity::ParticleAdaptivity(AdaptivitySettings settings) : settings_(settings) {
  settings_.validate();
}

void ParticleAdaptivity::initialize(const Model& model, const ParticleSet& ps, Symmetry symmetry) {
  symmetry_ = symmetry;
  int layers = static_cast<int>(model.layers.size());
  for (std::size_t i = 0; i < ps.size(); ++i) layers = std::max(layers, ps.layer[i] + 1);
  spacing_ = mesh_.triangulate(ps, layers);

  // h/Δx of each layer from its initial particles: the lattice has an area
  // of Δx² per particle (m = ρ0 Δx², or ρ0 r Δx² for a ring).
  h_ratio_.assign(static_cast<std::size_t>(layers), 0.0);
  rho0_.assign(static_cast<std::size_t>(layers), 0.0);
  std::vector<double> count(static_cast<std::size_t>(layers), 0.0);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const auto l = static_cast<std::size_t>(ps.layer[i]);
    const int mat = ps.material[i];
    const double rho0 = mat >= 0 && static_cast<std::size_t>(mat) < model.materials.size() &&
                                model.materials[static_cast<std::size_t>(mat)].eos.rho0 > 0
                            ? model.materials[static_cast<std::size_t>(mat)].eos.rho0
                            : ps.rho[i];
    // The lattice radius x0: the ring was made there, with m = ρ0 x0 Δx².
    h_ratio_[l] += ps.h[i] / std::sqrt(particle_area(symmetry_, ps.mass[i], rho0, ps.x0[i], ps.h[i]));
    rho0_[l] += rho0;
    count[l] += 1.0;
  }
  for (std::size_t l = 0; l < h_ratio_.size(); ++l) {
    h_ratio_[l] = count[l] > 0 ? h_ratio_[l] / count[l] : 1.2;
    rho0_[l] = count[l] > 0 ? rho0_[l] / count[l] : 0.0;
    if (settings_.h_over_dx > 0) h_ratio_[l] = settings_.h_over_dx;
  }
  std::int32_t max_id = -1;
  for (std::int32_t id : ps.id) max_id = std::max(max_id, id);
  next_id_ = max_id + 1;
  initialized_ = true;
}

double ParticleAdaptivity::new_h(int layer, double mass, double rho, double x, double h_hint) const {
  return h_ratio_[static_cast<std::size_t>(layer)] * std::sqrt(particle_area(symmetry_, mass, rho, x, h_hint));
}

void ParticleAdaptivity::rebuild_index(const ParticleSet& ps) {
  std::int32_t max_id = next_id_ - 1;
  for (std::int32_t id : ps.id) max_id = std::max(max_id, id);
  next_id_ = max_id + 1;
  index_of_.assign(static_cast<std::size_t>(next_id_), -1);
  for (std::size_t i = 0; i < ps.size(); ++i) index_of_[static_cast<std::size_t>(ps.id[i])] = static_cast<std::int32_t>(i);
}

void ParticleAdaptivity::drop_broken_elements(const ParticleSet& ps, const PeriodicX& px) {
  auto& elems = mesh_.elements();
  for (std::size_t e = 0; e < elems.size(); ++e) {
    const Element& t = elems[e];
    if (!t.alive) continue;
    bool broken = false;
    std::int32_t idx[3];
    for (int k = 0; k < 3 && !broken; ++k) {
      const auto id = static_cast<std::size_t>(t.v[k]);
      idx[k] = id < index_of_.size() ? index_of_[id] : -1;
      if (idx[k] < 0) { broken = true; break; }  // left the domain
      const auto i = static_cast<std::size_t>(idx[k]);
      if ((ps.flags[i] & kBrokenFlags) || ps.damage[i] >= 1.0) broken = true;  // real fracture
    }
    if (!broken) {
      const double ax = px.dx(ps.x[idx[1]], ps.x[idx[0]]), ay = ps.y[idx[1]] - ps.y[idx[0]];
      const double bx = px.dx(ps.x[idx[2]], ps.x[idx[0]]), by = ps.y[idx[2]] - ps.y[idx[0]];
      if (!(ax * by - ay * bx > 0.0)) broken = true;  // folded over: no longer a continuum cell
    }
    if (broken) {
      mesh_.drop(static_cast<std::int32_t>(e));
      ++dropped_;
    }
  }
}

void ParticleAdaptivity::generate(ParticleSet& ps, const Model& model, const PeriodicX& px) {
  auto& elems = mesh_.elements();
  auto area = [&](const Element& t) {
    const auto i0 = static_cast<std::size_t>(index_of_[static_cast<std::size_t>(t.v[0])]);
    const auto i1 = static_cast<std::size_t>(index_of_[static_cast<std::size_t>(t.v[1])]);
    const auto i2 = static_cast<std::size_t>(index_of_[static_cast<std::size_t>(t.v[2])]);
    const double ax = px.dx(ps.x[i1], ps.x[i0]), ay = ps.y[i1] - ps.y[i0];
    const double bx = px.dx(ps.x[i2], ps.x[i0]), by = ps.y[i2] - ps.y[i0];
    return 0.5 * std::abs(ax * by - ay * bx);
  };

  // Barycentric dual area of every vertex: a third of each element around it.
  dual_area_.assign(ps.size(), 0.0);
  for (const auto& t : elems) {
    if (!t.alive) continue;
    const double a3 = area(t) / 3.0;
    for (auto id : t.v) dual_area_[static_cast<std::size_t>(index_of_[static_cast<std::size_t>(id)])] += a3;
  }

  const std::size_t n0 = elems.size();
  touched_.assign(n0, 0);
  for (std::size_t e = 0; e < n0; ++e) {
    if (!elems[e].alive || touched_[e]) continue;
    const Element t = elems[e];
    std::size_t idx[3];
    bool frozen = false;
    for (int k = 0; k < 3; ++k) {
      idx[k] = static_cast<std::size_t>(index_of_[static_cast<std::size_t>(t.v[k])]);
      if (ps.flags[idx[k]] & kFrozenFlags) frozen = true;
    }
    if (frozen) continue;
    // The longest edge against generation_stretch × the layer's lattice
    // spacing: new particles keep their parents' h (below), so this length
    // stays below the kernel support 2h of every pair on the mesh.
    int kmax = 0;
    double lmax2 = -1;
    for (int k = 0; k < 3; ++k) {
      const std::size_t a = idx[next(k)], b = idx[prev(k)];
      const double dx = px.dx(ps.x[b], ps.x[a]), dy = ps.y[b] - ps.y[a];
      const double l2 = dx * dx + dy * dy;
      if (l2 > lmax2) { lmax2 = l2; kmax = k; }
    }
    const double threshold = settings_.generation_stretch * spacing_[static_cast<std::size_t>(t.layer)];
    if (!(lmax2 > threshold * threshold)) continue;

    if (ps.size() >= settings_.max_particles) {
      if (!cap_reached_)
        std::cerr << "whipple: warning: particle generation stopped: the particle count reached "
                     "the cap of " << settings_.max_particles
                  << " (adaptivity max_particles); stretched material may now separate "
                     "numerically\n";
      cap_reached_ = true;
      break;
    }

    const std::int32_t u = t.nb[kmax];
    const double dA = (area(t) + (u >= 0 ? area(elems[static_cast<std::size_t>(u)]) : 0.0)) / 6.0;
    const std::size_t a = idx[next(kmax)], b = idx[prev(kmax)];
    // Each end point would give the share of its mass that is the share of
    // its dual area passing to the new vertex (a and b each lose (A_T + A_U)/6
    // of it). Both give the mean of those two amounts, so that the centre of
    // mass of the donation, where the new particle goes, is the edge midpoint:
    // unequal parents would otherwise put it next to the heavier one, within
    // merge reach. No parent gives more than half its mass.
    const double fa = dA / dual_area_[a], fb = dA / dual_area_[b];
    const double share = std::min(0.5 * (fa * ps.mass[a] + fb * ps.mass[b]),
                                  0.5 * std::min(ps.mass[a], ps.mass[b]));
    const double dma = share, dmb = share;
    const double M = dma + dmb;
    const double wa = dma / M, wb = dmb / M;
    const double xq = px.wrap(ps.x[a] + wb * px.dx(ps.x[b], ps.x[a]));  // centre of mass of the donations
    // The mass floor: the new particle and what each donor keeps, as areas at
    // ρ0 (m/ρ0, or m/(ρ0 r) for a ring), against min_mass_fraction · Δx².
    if (settings_.min_mass_fraction > 0) {
      const auto l = static_cast<std::size_t>(t.layer);
      const double floor_area = settings_.min_mass_fraction * spacing_[l] * spacing_[l];
      const double hq = std::min(ps.h[a], ps.h[b]);
      auto below = [&](double m, double x, double h) {
        return particle_area(symmetry_, m, rho0_[l], x, h) < floor_area;
      };
      if (below(M, xq, hq) || below(ps.mass[a] - dma, ps.x[a], ps.h[a]) ||
          below(ps.mass[b] - dmb, ps.x[b], ps.h[b])) {
        mesh_.drop(static_cast<std::int32_t>(e));
        touched_[e] = 1;
        ++below_floor_;
        continue;
      }
    }

    const std::size_t q = ps.push_back_zero();
    ps.x[q] = xq;
    ps.y[q] = ps.y[a] + wb * (ps.y[b] - ps.y[a]);
    ps.vx[q] = wa * ps.vx[a] + wb * ps.vx[b];                    // momentum conserved
    ps.vy[q] = wa * ps.vy[a] + wb * ps.vy[b];
    // ½Σδm|v|² − ½M|v̄|² = ½ δma δmb / M |va − vb|² ≥ 0, into internal energy.
    const double dvx = ps.vx[a] - ps.vx[b], dvy = ps.vy[a] - ps.vy[b];
    const double dK = 0.5 * dma * dmb / M * (dvx * dvx + dvy * dvy);
    ps.e[q] = wa * ps.e[a] + wb * ps.e[b] + dK / M;
    ps.rho[q] = M / (dma / ps.rho[a] + dmb / ps.rho[b]);          // volumes add
#define WHIPPLE_BLEND(f) ps.f[q] = wa * ps.f[a] + wb * ps.f[b];
    WHIPPLE_BLEND(sxx) WHIPPLE_BLEND(syy) WHIPPLE_BLEND(sxy) WHIPPLE_BLEND(szz)
    WHIPPLE_BLEND(p) WHIPPLE_BLEND(c) WHIPPLE_BLEND(eps_p) WHIPPLE_BLEND(eps_rate)
    WHIPPLE_BLEND(damage) WHIPPLE_BLEND(temperature) WHIPPLE_BLEND(x0) WHIPPLE_BLEND(y0)
#undef WHIPPLE_BLEND
    ps.mass[q] = M;
    ps.mass[a] -= dma;
    ps.mass[b] -= dmb;
    // h = (h/Δx) sqrt(m/ρ), bounded by the parents' h: narrower, the new
    // particle would lose its neighbours at a stretch its parents survive (the
    // barycentric dual of a fresh vertex is smaller than its true cell);
    // wider, it would widen the neighbour search for everyone.
    ps.h[q] = std::clamp(new_h(t.layer, M, ps.rho[q], ps.x[q], std::min(ps.h[a], ps.h[b])), std::min(ps.h[a], ps.h[b]),
                         std::max(ps.h[a], ps.h[b]));
    const Layer& layer = model.layers[static_cast<std::size_t>(t.layer)];
    ps.layer[q] = t.layer;
    ps.material[q] = layer.material;
    ps.body[q] = layer.body;
    ps.flags[q] = ps.flags[a] & ps.flags[b] & kMatrixFailed;
    const std::int32_t id = next_id_++;
    ps.id[q] = id;
    index_of_.push_back(static_cast<std::int32_t>(q));

    dual_area_[a] -= dA;
    dual_area_[b] -= dA;
    dual_area_.push_back(2.0 * dA);
    mesh_.split_edge(static_cast<std::int32_t>(e), kmax, id);
    touched_.resize(elems.size(), 1);
    touched_[e] = 1;
    if (u >= 0) touched_[static_cast<std::size_t>(u)] = 1;
    ++generated_;
    if (hook_) hook_(AdaptEvent::Generation, ps);
  }
}

void ParticleAdaptivity::merge(ParticleSet& ps, const GridGeometry& geometry, const PeriodicX& px) {
  const std::size_t n = ps.size();
  double reach = 0;
  for (double s : spacing_) reach = std::max(reach, settings_.merge_distance * s);
  if (!(reach > 0) || n < 2) return;
  // Cells of at least the merge reach (so the 3×3 block holds every partner),
  // but no more cells than particles: the merge reach is a fraction of the
  // spacing, and cells that fine over spread-out debris would cost more to
  // clear than the search itself.
  double xmin = ps.x[0], xmax = xmin, ymin = ps.y[0], ymax = ymin;
  for (std::size_t i = 1; i < n; ++i) {
    xmin = std::min(xmin, ps.x[i]); xmax = std::max(xmax, ps.x[i]);
    ymin = std::min(ymin, ps.y[i]); ymax = std::max(ymax, ps.y[i]);
  }
  const double width = geometry.periodic_x ? px.length : xmax - xmin;
  const double cell = std::max(reach, std::sqrt(width * (ymax - ymin) / static_cast<double>(n)));
  grid_.build(ps.x.data(), ps.y.data(), n, cell, geometry);
  const auto& order = grid_.order();
  consumed_.assign(n, 0);
  keep_.assign(n, 1);
  bool any = false;

  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = order[k];
    if (consumed_[i] || (ps.flags[i] & (kDriven | kInactive))) continue;
    const int layer = ps.layer[i];
    const double r_merge = settings_.merge_distance * spacing_[static_cast<std::size_t>(layer)];
    double best = r_merge * r_merge;
    std::size_t partner = n;
    const int cx = grid_.cell_x()[i], cy = grid_.cell_y()[i];
    for (int row = cy - 1; row <= cy + 1; ++row)
      grid_.for_each_row_range(cx, row, [&](std::uint32_t begin, std::uint32_t end) {
        for (std::uint32_t kj = begin; kj < end; ++kj) {
          const std::size_t j = order[kj];
          if (j == i || consumed_[j] || ps.layer[j] != layer || (ps.flags[j] & (kDriven | kInactive)))
            continue;
          const double dx = px.dx(ps.x[j], ps.x[i]), dy = ps.y[j] - ps.y[i];
          const double r2 = dx * dx + dy * dy;
          if (r2 < best) { best = r2; partner = j; }
        }
      });
    if (partner == n) continue;

    // The heavier particle survives (keeps its id); the other is removed.
    std::size_t s = i, r = partner;
    if (ps.mass[r] > ps.mass[s] || (ps.mass[r] == ps.mass[s] && r < s)) std::swap(s, r);
    const double ms = ps.mass[s], mr = ps.mass[r], M = ms + mr;
    const double ws = ms / M, wr = mr / M;
    const double dvx = ps.vx[s] - ps.vx[r], dvy = ps.vy[s] - ps.vy[r];
    const double dK = 0.5 * ms * mr / M * (dvx * dvx + dvy * dvy);  // kinetic energy lost
    const double hs = ps.h[s], hr = ps.h[r];
    const double rho = M / (ms / ps.rho[s] + mr / ps.rho[r]);      // volumes add
    ps.x[s] = px.wrap(ps.x[s] + wr * px.dx(ps.x[r], ps.x[s]));    // centre of mass
    ps.y[s] = ps.y[s] + wr * (ps.y[r] - ps.y[s]);
    ps.vx[s] = ws * ps.vx[s] + wr * ps.vx[r];                      // momentum conserved
    ps.vy[s] = ws * ps.vy[s] + wr * ps.vy[r];
    ps.e[s] = ws * ps.e[s] + wr * ps.e[r] + dK / M;
    ps.rho[s] = rho;
#define WHIPPLE_BLEND(f) ps.f[s] = ws * ps.f[s] + wr * ps.f[r];
    WHIPPLE_BLEND(sxx) WHIPPLE_BLEND(syy) WHIPPLE_BLEND(sxy) WHIPPLE_BLEND(szz)
    WHIPPLE_BLEND(p) WHIPPLE_BLEND(c) WHIPPLE_BLEND(eps_p) WHIPPLE_BLEND(eps_rate)
    WHIPPLE_BLEND(damage) WHIPPLE_BLEND(temperature) WHIPPLE_BLEND(x0) WHIPPLE_BLEND(y0)
#undef WHIPPLE_BLEND
    ps.flags[s] |= ps.flags[r] & kInheritedFlags;
    if (ps.flags[s] & kFailed) ps.damage[s] = 1.0;
    ps.mass[s] = M;
    // h = (h/Δx) sqrt(m/ρ), no narrower than the wider parent and no wider
    // than the h of the two parents' areas together.
    ps.h[s] = std::clamp(new_h(layer, M, rho, ps.x[s], std::max(hs, hr)), std::max(hs, hr),
                         std::sqrt(hs * hs + hr * hr));
    ps.mass[r] = 0.0;  // gone; zero until the arrays are compacted
    ps.vx[r] = ps.vy[r] = 0.0;
    ps.e[r] = 0.0;
    keep_[r] = 0;
    consumed_[s] = consumed_[r] = 1;
    if (!any) {
      representative_.resize(static_cast<std::size_t>(next_id_));
      std::iota(representative_.begin(), representative_.end(), 0);
      any = true;
    }
    representative_[static_cast<std::size_t>(ps.id[r])] = ps.id[s];
    ++merged_;
    if (hook_) hook_(AdaptEvent::Merger, ps);
  }
  if (!any) return;
  ps.compact(keep_);
  mesh_.relabel(representative_);
}

void ParticleAdaptivity::apply(ParticleSet& ps, const Model& model, const GridGeometry& geometry,
                               Symmetry symmetry) {
  if (!initialized_) initialize(model, ps, symmetry);
  symmetry_ = symmetry;  // a resumed run's adapter learns it here
  const PeriodicX px(geometry);
  rebuild_index(ps);
  drop_broken_elements(ps, px);
  if (settings_.generation) generate(ps, model, px);
  if (settings_.merger) merge(ps, geometry, px);
  if (mesh_.elements().size() > 64 && 2 * mesh_.alive_count() < mesh_.elements().size()) mesh_.compact();
}

void ParticleAdaptivity::checkpoint(checkpoint::Archive& a) {
  a.io(mesh_.elements());
  a.io(spacing_);
  a.io(h_ratio_);
  a.io(next_id_);
  a.io(initialized_);
  a.io(cap_reached_);
  a.io(generated_);
  a.io(merged_);
  a.io(dropped_);
  a.io(rho0_);
  a.io(below_floor_);
}

void ParticleAdaptivity::apply(Simulation& sim) {
  apply(sim.particles(), sim.model(), sim.settings().geometry, sim.settings().symmetry);
}

}  // namespace whipple::solver
