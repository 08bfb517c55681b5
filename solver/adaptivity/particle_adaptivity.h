#pragma once
// The "improved SPH" of section 2.5, steps 5-6: new particle generation and
// particle merger against numerical fracture (docs/adaptivity.md gives the
// method and its choices).
//
// Every `interval` steps:
//  1. elements whose material has fractured (a vertex with kFailed or
//     kFibreFailed, or D ≥ 1), that lost a vertex, or that folded over
//     (non-positive area) are dropped from the mesh for good: real fracture
//     still separates material;
//  2. generation: an intact element whose longest edge exceeds
//     generation_stretch × lattice spacing has that edge bisected (with the
//     neighbour across it) by a new particle, unless the new particle or a
//     donor would fall below min_mass_fraction × the lattice mass (then the
//     element is dropped as fractured). The new particle takes its mass
//     from the two edge end points, the share of each donor's mass being the
//     share of its barycentric dual area that passes to the new vertex; it
//     sits at the centre of mass of what it received, with the
//     momentum-conserving velocity, and the kinetic energy that averaging
//     removes goes into its internal energy, so mass, momentum and total
//     energy are unchanged to rounding;
//  3. merger: two particles of one layer closer than merge_distance ×
//     lattice spacing become one at their centre of mass, with their summed
//     momentum; the kinetic energy lost goes into internal energy.
//
// In the axisymmetric mode (docs/axisymmetry.md) particles are rings with
// mass per radian, m = ρ r A: masses, momenta and energies per radian add
// as in plane strain, so the same rules conserve mass, axial momentum and
// energy; only a particle's area, from which h = (h/Δx)·sqrt(A) is sized,
// is m/(ρ r) instead of m/ρ.
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "solver/adaptivity/element_mesh.h"
#include "solver/model.h"
#include "solver/neighbor_grid.h"
#include "solver/particles.h"
#include "solver/simulation.h"

namespace whipple::solver {

struct AdaptivitySettings {
  int interval = 10;                  // steps between checks (section 2.5, step 5)
  bool generation = true;             // new particle generation on/off
  bool merger = true;                 // particle merger on/off
  // An element edge longer than this × the layer's lattice spacing is split.
  // The unstretched lattice's diagonals are √2 Δx, so it must exceed √2.
  double generation_stretch = 2.0;
  // Same-layer particles closer than this × the lattice spacing are merged.
  // A new particle sits about half the generation length from its parents,
  // so this must stay below generation_stretch / 2 or the two would undo
  // each other.
  double merge_distance = 0.3;
  // Generation stops when the particle count reaches this.
  std::size_t max_particles = 4'000'000;
  // h/Δx of new and merged particles, h = ratio · sqrt(m/ρ); 0 = take each
  // layer's ratio from its initial particles (the scenario's h/Δx).
  double h_over_dx = 0.0;
  // Generation makes no particle lighter than this × the layer's lattice
  // mass ρ0Δx² (ρ0 r Δx² for a ring), and leaves no donor lighter: an edge
  // that would need one is below the resolution, and its element leaves the
  // mesh as fractured material does. Without it, material that keeps
  // opening without fracturing (a ply whose matrix has failed but whose
  // fibres hold) is refilled by particles made from made particles, each at
  // most half the lighter donor, down to 1e-26 of the lattice mass, and the
  // time step collapses (docs/adaptivity.md "The mass floor"). 0 = no floor.
  double min_mass_fraction = 1e-3;

  // Throws AdaptivityParameterError naming the offending parameter.
  void validate() const;
};

// An invalid adaptivity parameter: `parameter()` is the field name
// (interval, generation_stretch, merge_distance, max_particles, h_over_dx,
// min_mass_fraction) so
// the input layer can point at the key in the file.
class AdaptivityParameterError : public std::invalid_argument {
 public:
  AdaptivityParameterError(std::string parameter, const std::string& message)
      : std::invalid_argument(message), parameter_(std::move(parameter)) {}
  const std::string& parameter() const { return parameter_; }

 private:
  std::string parameter_;
};

enum class AdaptEvent { Generation, Merger };

class ParticleAdaptivity final : public ParticleAdapter {
 public:
  explicit ParticleAdaptivity(AdaptivitySettings settings = {});

  int interval() const override { return settings_.interval; }
  // One check (steps 5-6) on the simulation's particles; triangulates the
  // initial lattice on the first call if initialize() was not called.
  void apply(Simulation& sim) override;
  // The element mesh, the layers' spacings and h/Δx, the id counter and the counts.
  std::string checkpoint_name() const override { return "adaptivity"; }
  void checkpoint(checkpoint::Archive& a) override;

  // Builds the element mesh from the particles' initial lattice (x0, y0).
  void initialize(const Model& model, const ParticleSet& ps, Symmetry symmetry = Symmetry::PlaneStrain);
  bool initialized() const { return initialized_; }
  // The check on a bare particle set (what apply() runs).
  void apply(ParticleSet& ps, const Model& model, const GridGeometry& geometry = {},
             Symmetry symmetry = Symmetry::PlaneStrain);

  const AdaptivitySettings& settings() const { return settings_; }
  const ElementMesh& mesh() const { return mesh_; }
  // Lattice spacing of each layer, m.
  const std::vector<double>& layer_spacing() const { return spacing_; }

  std::uint64_t generated_count() const { return generated_; }
  std::uint64_t merged_count() const { return merged_; }      // particles removed by mergers
  std::uint64_t elements_dropped() const { return dropped_; } // by fracture, folding or loss
  // Elements dropped because splitting them would have made a particle
  // lighter than the mass floor (min_mass_fraction); not in elements_dropped().
  std::uint64_t elements_below_mass_floor() const { return below_floor_; }
  bool cap_reached() const { return cap_reached_; }

  // Called after every single generation or merger with the particle set in a
  // consistent state (a merged-away particle has zero mass until the pass
  // compacts the arrays). For verification; empty by default.
  void set_event_hook(std::function<void(AdaptEvent, const ParticleSet&)> hook) {
    hook_ = std::move(hook);
  }

 private:
  void rebuild_index(const ParticleSet& ps);
  void drop_broken_elements(const ParticleSet& ps, const PeriodicX& px);
  void generate(ParticleSet& ps, const Model& model, const PeriodicX& px);
  void merge(ParticleSet& ps, const GridGeometry& geometry, const PeriodicX& px);
  // h = (h/Δx of the layer)·sqrt(area), the area m/ρ or m/(ρ r) at x.
  double new_h(int layer, double mass, double rho, double x, double h_hint) const;

  AdaptivitySettings settings_;
  ElementMesh mesh_;
  std::vector<double> spacing_;      // per layer
  std::vector<double> h_ratio_;      // per layer
  std::vector<double> rho0_;         // per layer, of its initial particles' material
  std::vector<std::int32_t> index_of_;  // id → particle index, -1 if absent
  std::vector<double> dual_area_;       // per particle index, during generation
  std::vector<std::int32_t> representative_;
  std::vector<char> keep_, consumed_, touched_;
  NeighborGrid grid_;
  std::int32_t next_id_ = 0;
  bool initialized_ = false;
  bool cap_reached_ = false;
  Symmetry symmetry_ = Symmetry::PlaneStrain;  // of the run, set by every apply
  std::uint64_t generated_ = 0, merged_ = 0, dropped_ = 0, below_floor_ = 0;
  std::function<void(AdaptEvent, const ParticleSet&)> hook_;
};

}  // namespace whipple::solver
