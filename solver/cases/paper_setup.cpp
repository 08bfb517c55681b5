#include "solver/cases/paper_setup.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include "solver/checkpoint/archive.h"

namespace whipple::solver {

// Presets (docs/walls.md "Resolution"). The debris spacing sets the time step
// (eq. 23) and resolves the projectile (a ≈ 2 mm: 16 particles across at
// `default`) and shield; the wall is resolved twice as coarsely (64 rows
// through a 16 mm wall at `default`) within ±20 mm of the shot line, where
// the debris cloud's core lands, and beyond that its spacing doubles band by
// band up to 8× the core's (bands [20, 40], [40, 80], [80, 160], [160, 200]
// mm). The neighbour grid has cells per smoothing-length level, so the
// coarse far field does not slow the search in the fine core.
PaperResolution paper_resolution(const std::string& name) {
  PaperResolution r;
  r.name = name;
  r.h_over_dx = 1.2;
  if (name == "coarse") {
    r.debris_spacing = 0.25e-3;
    r.wall_spacing = 0.5e-3;
    r.wall_core_half_width = 20e-3;
    r.wall_max_spacing = 4e-3;
  } else if (name == "default") {
    r.debris_spacing = 0.125e-3;
    r.wall_spacing = 0.25e-3;
    r.wall_core_half_width = 20e-3;
    r.wall_max_spacing = 2e-3;
  } else if (name == "fine") {
    r.debris_spacing = 0.0625e-3;
    r.wall_spacing = 0.125e-3;
    r.wall_core_half_width = 20e-3;
    r.wall_max_spacing = 1e-3;
  } else {
    std::string known;
    for (const auto& n : paper_resolution_names()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown resolution '" + name + "' (known: " + known + ")");
  }
  return r;
}

std::vector<std::string> paper_resolution_names() { return {"coarse", "default", "fine"}; }

void validate_layup(const WallLayup& layup, const std::vector<Material>& materials) {
  if (layup.layers.empty())
    throw std::invalid_argument("wall type '" + layup.type + "' has no layers");
  double sum = 0;
  std::set<std::string> names;
  for (const auto& l : layup.layers) {
    if (l.name.empty()) throw std::invalid_argument("a layer of wall type '" + layup.type + "' has no name");
    if (!names.insert(l.name).second)
      throw std::invalid_argument("layer name '" + l.name + "' appears twice in wall type '" + layup.type + "'");
    if (l.material < 0 || l.material >= static_cast<int>(materials.size()))
      throw std::invalid_argument("layer '" + l.name + "' names no known material");
    if (!(l.fraction > 0 && l.fraction <= 1))
      throw std::invalid_argument("layer '" + l.name + "': fraction must lie in (0, 1]");
    if (l.ply_angle_deg != 0.0 && l.ply_angle_deg != 90.0) {
      std::ostringstream m;
      m << "layer '" << l.name << "': ply angle " << l.ply_angle_deg
        << " is not supported (0 = fibres along x, 90 = fibres along z)";
      throw std::invalid_argument(m.str());
    }
    sum += l.fraction;
  }
  if (std::abs(sum - 1.0) > 1e-9) {
    std::ostringstream m;
    m << "the layers of wall type '" << layup.type << "' add up to " << sum
      << " of the wall thickness, not 1";
    throw std::invalid_argument(m.str());
  }
  for (const auto& [a, b] : layup.bonded)
    for (const auto* n : {&a, &b})
      if (!names.count(*n))
        throw std::invalid_argument("bonded pair of wall type '" + layup.type + "' names no layer '" + *n + "'");
}

namespace {

void check_params(const PaperParams& p) {
  auto positive = [](double v, const char* what) {
    if (!(v > 0) || !std::isfinite(v)) throw std::invalid_argument(std::string(what) + " must be positive");
  };
  positive(p.velocity, "velocity");
  positive(p.projectile_mass, "projectile mass");
  positive(p.shield_thickness, "shield thickness");
  positive(p.shield_width, "shield width");
  positive(p.standoff, "standoff");
  positive(p.wall_width, "wall width");
  positive(p.resolution.debris_spacing, "debris spacing");
  positive(p.resolution.wall_spacing, "wall spacing");
  if (p.aluminium < 0 || p.aluminium >= static_cast<int>(p.materials.size()))
    throw std::invalid_argument("projectile material index is out of range");
  if ((p.shield_material < 0 ? p.aluminium : p.shield_material) >= static_cast<int>(p.materials.size()))
    throw std::invalid_argument("shield material index is out of range");
  if (p.has_wall) {
    positive(p.wall_thickness, "wall thickness");
    validate_layup(p.wall, p.materials);
  }
}

// The wall: a core of the finest spacing around the shot line and bands of
// doubling spacing outside it, each band a body of the layup's layers.
// Returns the smoothing length of the core.
double add_wall(const PaperParams& p, ScenarioSpec& s, PaperSetup& out) {
  const PaperResolution& r = p.resolution;
  const double half = 0.5 * p.wall_width;
  double t_min = std::numeric_limits<double>::max();
  std::vector<LayerSpec> layers;
  for (const auto& l : p.wall.layers) {
    layers.push_back({l.name, l.material, l.fraction * p.wall_thickness, l.ply_angle_deg});
    t_min = std::min(t_min, l.fraction * p.wall_thickness);
  }
  // Bands of doubling spacing outside the core, each twice as wide as the
  // one inside it: [0, c], [c, 2c], [2c, 4c], ... (mirrored about x = 0).
  auto band_spacing = [&](int level) {
    double sp = r.wall_spacing * std::pow(2.0, level);
    if (level > 0 && r.wall_max_spacing > 0) sp = std::min(sp, std::max(r.wall_max_spacing, r.wall_spacing));
    return std::min(sp, t_min);  // at least one row per layer
  };
  const double wall_h = r.h_over_dx * band_spacing(0);
  std::vector<double> edges = {0.0};
  double c = std::min(r.wall_core_half_width > 0 ? r.wall_core_half_width : half, half);
  edges.push_back(c);
  while (edges.back() < half * (1 - 1e-12)) edges.push_back(std::min(half, 2 * edges.back()));
  const int nb = static_cast<int>(edges.size()) - 1;
  for (int b = 0; b < nb; ++b) {
    const double sp = band_spacing(b);
    auto add = [&](double x0, double x1, const std::string& name) {
      BodySpec w;
      w.name = name;
      w.role = BodyRole::Wall;
      w.x0 = x0; w.x1 = x1;
      w.y0 = -p.wall_thickness; w.y1 = 0.0;
      w.spacing = sp;
      w.layers = layers;
      s.bodies.push_back(w);
      out.wall_bodies.push_back(name);
    };
    if (b == 0) {
      add(-edges[1], edges[1], "wall");
    } else {
      add(-edges[b + 1], -edges[b], "wall_L" + std::to_string(b));
      add(edges[b], edges[b + 1], "wall_R" + std::to_string(b));
    }
  }
  // Same-named layers of the bands form one continuum; the plies of the
  // laminate meet through the contact rule (docs/assumptions.md "Contact and failed material") except
  // where the layup bonds them (the hybrid's plate, unless wall.bond=contact).
  for (const auto& l : p.wall.layers) s.bonded.emplace_back(l.name, l.name);
  if (p.bonded)
    for (const auto& pr : p.wall.bonded) s.bonded.push_back(pr);
  return wall_h;
}

}  // namespace

PaperSetup build_paper_setup(const PaperParams& p) {
  check_params(p);
  const int shield_material = p.shield_material < 0 ? p.aluminium : p.shield_material;

  PaperSetup out;
  out.has_wall = p.has_wall;
  out.sleep_wall = p.sleep_wall && p.has_wall;
  ScenarioSpec& s = out.scenario;
  s.name = p.has_wall ? "paper: wall type " + p.wall.type : "paper: debris only";
  s.materials = p.materials;
  s.spacing = p.resolution.debris_spacing;
  s.h_over_dx = p.resolution.h_over_dx;

  const PaperResolution& r = p.resolution;
  const double rho_al = p.materials[p.aluminium].eos.rho0;
  const double a = std::sqrt(p.projectile_mass / rho_al);  // square of mass m′ per metre
  out.projectile_side = a;
  const double y_shield = p.standoff;  // shield rear face; the wall's top face is y = 0
  const double Hd = p.shield_thickness;

  BodySpec proj;
  proj.name = "projectile";
  proj.role = BodyRole::Projectile;
  proj.x0 = -0.5 * a; proj.x1 = 0.5 * a;
  proj.y0 = y_shield + Hd; proj.y1 = proj.y0 + a;  // lower face on the shield's upper face
  proj.vy = -p.velocity;
  proj.material = p.aluminium;
  s.bodies.push_back(proj);

  BodySpec shield;
  shield.name = "shield";
  shield.role = BodyRole::Shield;
  shield.x0 = -0.5 * p.shield_width; shield.x1 = 0.5 * p.shield_width;
  shield.y0 = y_shield; shield.y1 = y_shield + Hd;
  shield.material = shield_material;
  s.bodies.push_back(shield);

  const double half = 0.5 * p.wall_width;
  out.wall = {-half, half, 0.0, -p.wall_thickness, 0.0};
  double wall_h = r.h_over_dx * r.wall_spacing;
  if (p.has_wall) wall_h = add_wall(p, s, out);

  // Sensor line above the top face, out of reach of the wall's kernel: a
  // debris particle is still in free flight when it crosses it.
  const double debris_h = r.h_over_dx * r.debris_spacing;
  const double offset = p.sensor_offset >= 0 ? p.sensor_offset : debris_h + wall_h;
  out.sensor.y_line = offset;
  out.sensor.x0 = -half;
  out.sensor.x1 = half;
  out.sensor.bin_width = p.sensor_bin;
  out.sensor.deposit = p.sensor_deposit;
  out.sensor.averaging_width = p.sensor_averaging;
  out.sensor.history_bin = p.history_bin;

  const double arrival = p.arrival_factor * (p.standoff + Hd) / p.velocity;
  // The debris-only run keeps the with-wall reference time, so both get the
  // same hard limit.
  out.reference_time = arrival + p.wall_time_per_thickness * p.wall_thickness;
  out.auto_end = !(p.end_time > 0);
  out.run_end = p.run_end;
  out.end_time = p.end_time > 0 ? p.end_time
                 : p.end_limit > 0 ? p.end_limit
                                   : p.limit_factor * out.reference_time;
  out.outcome = p.outcome;

  SimulationSettings& st = s.settings;
  st.end_time = out.end_time;
  st.courant = p.courant;
  // A domain box keeps the neighbour grid bounded: material that flies far
  // from the wall and the shield is removed (and booked as removed).
  st.has_domain = true;
  st.domain_x0 = -half - 0.05 * p.wall_width;
  st.domain_x1 = half + 0.05 * p.wall_width;
  st.domain_y0 = -p.wall_thickness - 2.0 * p.standoff;
  st.domain_y1 = y_shield + Hd + a + 0.5 * p.standoff;
  // Debris above the sensor line flying up in free flight can reach neither
  // the line nor the wall: with remove_departed it leaves the run
  // (docs/walls.md "Departed debris"). A lone compressed fragment flying off
  // sideways otherwise sets the time step for the rest of the run.
  st.has_departure_line = p.remove_departed;
  st.departure_y = out.sensor.y_line;
  return out;
}

void put_wall_to_sleep(ParticleSet& ps, const Model& model) {
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (model.bodies[ps.body[i]].role == BodyRole::Wall) ps.flags[i] |= kInactive;
}

WallWaker::WallWaker(Simulation& sim, double wake_distance) : sim_(sim) {
  const ParticleSet& ps = sim.particles();
  bx0_ = by0_ = std::numeric_limits<double>::max();
  bx1_ = by1_ = -bx0_;
  bool any = false;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (!(ps.flags[i] & kInactive)) continue;
    any = true;
    bx0_ = std::min(bx0_, ps.x[i]); bx1_ = std::max(bx1_, ps.x[i]);
    by0_ = std::min(by0_, ps.y[i]); by1_ = std::max(by1_, ps.y[i]);
  }
  awake_ = !any;
  if (awake_) wake_time_ = 0;
  distance_ = wake_distance > 0 ? wake_distance : 3.0 * sim.smoothing_length_max();
}

void WallWaker::checkpoint(checkpoint::Archive& a) {
  a.io(awake_);
  a.io(wake_time_);
}

void WallWaker::check() {
  if (awake_) return;
  ParticleSet& ps = sim_.particles();
  const double d2 = distance_ * distance_;
  bool near = false;
  for (std::size_t i = 0; i < ps.size() && !near; ++i) {
    if (ps.flags[i] & kInactive) continue;
    const double dx = std::max({bx0_ - ps.x[i], 0.0, ps.x[i] - bx1_});
    const double dy = std::max({by0_ - ps.y[i], 0.0, ps.y[i] - by1_});
    near = dx * dx + dy * dy < d2;
  }
  if (!near) return;
  for (auto& f : ps.flags) f &= ~kInactive;
  awake_ = true;
  wake_time_ = sim_.time();
}

void PaperSummary::write_json(output::JsonWriter& w) const {
  const PaperParams& p = params_;
  w.key("paper");
  w.begin_object();
  w.field("velocity_m_per_s", p.velocity);
  w.field("projectile_mass_kg_per_m", p.projectile_mass);
  w.field("projectile_side_m", setup_.projectile_side);
  w.field("shield_thickness_m", p.shield_thickness);
  w.field("shield_width_m", p.shield_width);
  w.field("standoff_m", p.standoff);
  w.field("wall_type", p.has_wall ? p.wall.type : std::string("none"));
  if (p.has_wall) {
    w.field("wall_thickness_m", p.wall_thickness);
    w.field("wall_width_m", p.wall_width);
    w.field("wall_bond", p.bonded ? "bonded" : "contact");
    w.key("layers");
    w.begin_array();
    for (const auto& l : p.wall.layers) {
      w.begin_object();
      w.field("name", l.name);
      w.field("material", p.materials[l.material].name);
      w.field("thickness_m", l.fraction * p.wall_thickness);
      w.field("ply_angle_deg", l.ply_angle_deg);
      w.end_object();
    }
    w.end_array();
  }
  w.key("resolution");
  w.begin_object();
  w.field("name", p.resolution.name);
  w.field("debris_spacing_m", p.resolution.debris_spacing);
  w.field("wall_spacing_m", p.resolution.wall_spacing);
  w.field("h_over_dx", p.resolution.h_over_dx);
  w.field("wall_core_half_width_m", p.resolution.wall_core_half_width);
  w.field("wall_max_spacing_m", p.resolution.wall_max_spacing);
  w.end_object();
  w.field("end_time_s", setup_.end_time);
  w.field("end", setup_.auto_end ? "auto" : "fixed");
  w.field("reference_time_s", setup_.reference_time);
  w.field("sensor_line_y_m", setup_.sensor.y_line);
  w.field("sleep_wall", setup_.sleep_wall);
  w.field("remove_departed", setup_.scenario.settings.has_departure_line);
  if (setup_.sleep_wall && waker_ && waker_->awake()) w.field("wall_woke_s", waker_->wake_time());
  w.end_object();
}

}  // namespace whipple::solver
