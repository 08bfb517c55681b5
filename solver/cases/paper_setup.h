#pragma once
// The paper's configuration (Figure 1, section 3.1) as a ScenarioSpec, from
// plain parameters (docs/walls.md):
//   - an aluminium projectile, a square of side a = sqrt(m′/ρ0), flying in −y
//     at the impact velocity, its lower face on the shield's upper face;
//   - an aluminium debris shield W_d wide and H_d thick, centred on the shot
//     line x = 0, its rear face at y = standoff;
//   - the rear wall W_r wide and H_r thick, top face at y = 0, built from a
//     layup (layers given as fractions of H_r, from the top face down);
//   - free edges everywhere; the debris flux sensor line just above the
//     wall's top face.
// Far from the shot line the wall lattice is graded (the spacing doubles in
// bands), and the wall sleeps (kInactive) until debris comes near it; both
// shortcuts are measured in tests/slow and docs/walls.md.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "solver/output/run_summary.h"
#include "solver/scenario.h"
#include "solver/sensors/flux_sensor.h"
#include "solver/sensors/outcome.h"
#include "solver/sensors/run_end.h"
#include "solver/simulation.h"

namespace whipple::solver {

// One layer of a wall layup: a share of the wall thickness of one material.
struct WallLayer {
  std::string name;          // unique within the layup
  int material = 0;          // index into PaperParams::materials
  double fraction = 0;       // of H_r; the layup's fractions sum to 1
  double ply_angle_deg = 0;  // composite plies: 0 (fibres along x) or 90 (along z)
};

struct WallLayup {
  std::string type;  // "1", "2-A", ...
  std::vector<WallLayer> layers;                            // top face first
  std::vector<std::pair<std::string, std::string>> bonded;  // layer names, bonded by default
};

// Particle spacings of one preset. The wall spacing holds within
// |x| ≤ wall_core_half_width; beyond it the spacing doubles in bands whose
// widths double, up to wall_max_spacing (never more than the thinnest layer).
struct PaperResolution {
  std::string name;
  double debris_spacing = 0;        // projectile and shield, m
  double wall_spacing = 0;          // wall near the shot line, m
  double h_over_dx = 1.2;           // h/Δx for every body
  double wall_core_half_width = 0;  // m
  double wall_max_spacing = 0;      // m
};

// "coarse", "default" or "fine"; throws std::invalid_argument naming the
// known presets otherwise.
PaperResolution paper_resolution(const std::string& name);
std::vector<std::string> paper_resolution_names();

struct PaperParams {
  std::vector<Material> materials;
  int aluminium = 0;                  // material of the projectile
  int shield_material = -1;           // material of the shield; < 0: the projectile's
  double velocity = 4000;             // m/s
  double projectile_mass = 0.011;     // m′, kg per metre of depth (0.11 g/cm)
  double shield_thickness = 1.4e-3;   // H_d, m
  double shield_width = 30e-3;        // W_d, m
  double standoff = 0.1;              // shield rear face to wall top face, m
  bool has_wall = true;               // false: debris only, the sensor line alone
  WallLayup wall;
  double wall_thickness = 16e-3;      // H_r, m
  double wall_width = 0.4;            // W_r, m
  bool bonded = true;                 // false: the layup's bonded pairs become contacts
  PaperResolution resolution = paper_resolution("default");
  bool sleep_wall = true;             // kInactive wall until debris approaches
  bool remove_departed = false;       // debris flying up past the sensor line in free flight leaves

  // End time: end_time if positive (a fixed end); else the run ends when
  // its verdict is settled (run_end, solver/sensors/run_end.h), at the latest
  // at the hard limit: end_limit if positive, else limit_factor × the
  // reference time
  //   t_ref = arrival_factor × (standoff + H_d) / V + wall_time_per_thickness × H_r
  // (62 µs at 4 km/s and 16 mm: the debris' arrival plus a wall response).
  double end_time = 0;
  double end_limit = 0;
  double limit_factor = 6.0;
  double arrival_factor = 1.5;
  double wall_time_per_thickness = 1.5e-3;  // s per metre of H_r: 24 µs for 16 mm
  RunEndSettings run_end;

  double sensor_bin = 1e-3;           // m
  FluxDeposit sensor_deposit = FluxDeposit::Kernel;
  double sensor_averaging = 40e-3;    // m; the window of Ê_max and Î_max (docs/walls.md)
  double history_bin = 0.25e-6;       // s
  double sensor_offset = -1;          // m above the top face; < 0: h_debris + h_wall
  double courant = 0.3;               // ω of eq. (23)
  OutcomeSettings outcome;
};

struct PaperSetup {
  ScenarioSpec scenario;
  FluxSensorSettings sensor;
  bool has_wall = true;
  WallGeometry wall;
  OutcomeSettings outcome;
  double projectile_side = 0;  // a, m
  double end_time = 0;         // s: the fixed end, or the hard limit of an auto end
  double reference_time = 0;   // s: t_ref above
  bool auto_end = true;        // the verdict decides the end (run_end)
  RunEndSettings run_end;
  bool sleep_wall = true;
  std::vector<std::string> wall_bodies;  // names of the graded bands, centre first
};

// Throws std::invalid_argument with a plain message on impossible input
// (fractions that do not sum to 1, a ply angle other than 0 or 90, a
// non-positive size, an unknown material index).
PaperSetup build_paper_setup(const PaperParams& params);

// Checks a layup on its own (same rules as build_paper_setup).
void validate_layup(const WallLayup& layup, const std::vector<Material>& materials);

// Flags every rear-wall particle kInactive (a wall at rest and unstressed
// feels and exerts no force until something comes within a kernel support).
void put_wall_to_sleep(ParticleSet& ps, const Model& model);

// Wakes the sleeping wall before anything reaches it: after each step, if any
// particle of another body is within wake_distance of the wall's bounding box,
// every kInactive particle becomes active. The default distance, three times
// the largest smoothing length, is the kernel support (2h) plus more than the
// furthest a particle moves in one step (ω h < h), so no particle ever
// interacts with a sleeping one. The solver core skips kInactive particles in
// the pair loop (their rates stay zero), docs/walls.md.
class WallWaker : public StepObserver {
 public:
  explicit WallWaker(Simulation& sim, double wake_distance = 0);
  void on_start(const Simulation& sim) override { check(); }
  void on_step(const Simulation& sim) override { check(); }
  std::string checkpoint_name() const override { return "wall_waker"; }
  void checkpoint(checkpoint::Archive& a) override;
  bool awake() const { return awake_; }
  double wake_time() const { return wake_time_; }  // s; < 0 while asleep

 private:
  void check();
  Simulation& sim_;
  double distance_ = 0;
  double bx0_ = 0, bx1_ = 0, by0_ = 0, by1_ = 0;
  bool awake_ = false;
  double wake_time_ = -1;
};

// result.json "paper": the configuration as built (projectile side, spacings,
// end time, sensor line) and when the sleeping wall woke.
class PaperSummary final : public output::SummaryContributor {
 public:
  PaperSummary(PaperSetup setup, PaperParams params, std::shared_ptr<const WallWaker> waker)
      : setup_(std::move(setup)), params_(std::move(params)), waker_(std::move(waker)) {}
  void write_json(output::JsonWriter& w) const override;

 private:
  PaperSetup setup_;
  PaperParams params_;
  std::shared_ptr<const WallWaker> waker_;
};

}  // namespace whipple::solver
