#include "study/input/paper_io.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <sstream>

#include "solver/adaptivity/adaptivity_summary.h"
#include "solver/adaptivity/particle_adaptivity.h"
#include "solver/sensors/run_end.h"
#include "solver/sensors/time_step_history.h"
#include "solver/sensors/wall_summary.h"

namespace whipple::study {

namespace k = units::kinds;
namespace fs = std::filesystem;

namespace {

constexpr units::QuantityKind kTimePerLength{{-1, 0, 1, 0}, "a time per wall thickness such as `1.5 us/mm`"};

bool is_auto(const YAML::Node& n) { return n.IsDefined() && n.IsScalar() && n.Scalar() == "auto"; }

// `0.25`, `1/4` or `3/16`.
double read_fraction(const YamlDocument& doc, const YAML::Node& node) {
  const char* expected = "expected a share of the wall thickness such as `0.25` or `3/16`";
  if (!node.IsDefined() || !node.IsScalar()) doc.fail(node, std::string(expected) + ", got " + describe_node(node));
  const std::string s = node.Scalar();
  auto number = [&](const std::string& t) {
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (t.empty() || end != t.c_str() + t.size() || !std::isfinite(v))
      doc.fail(node, std::string(expected) + ", got `" + s + "`");
    return v;
  };
  const std::size_t slash = s.find('/');
  double v = slash == std::string::npos ? number(s) : number(s.substr(0, slash)) / number(s.substr(slash + 1));
  if (!(v > 0 && v <= 1)) doc.fail(node, "a layer's `fraction` must lie in (0, 1], got `" + s + "`");
  return v;
}

// A ply angle in degrees: `90` or `90 deg`; only 0 and 90 exist in plane strain.
double read_ply_angle(const YamlDocument& doc, const YAML::Node& node) {
  const char* expected = "expected a ply angle of 0 (fibres along x) or 90 (fibres along z, out of the plane)";
  if (!node.IsScalar()) doc.fail(node, std::string(expected) + ", got " + describe_node(node));
  units::SplitQuantity q;
  try {
    q = units::split_quantity(node.Scalar());
  } catch (const units::UnitError&) {
    doc.fail(node, std::string(expected) + ", got " + describe_node(node));
  }
  if (!(q.unit.empty() || q.unit == "deg" || q.unit == "\xC2\xB0") || !(q.number == 0.0 || q.number == 90.0))
    doc.fail(node, std::string(expected) + ", got " + describe_node(node) +
                       " (a plane-strain ply cannot hold an oblique fibre)");
  return q.number;
}

}  // namespace

int use_material(const YamlDocument& doc, const YAML::Node& node, const MaterialLibrary& library,
                 std::vector<solver::Material>& materials, std::vector<int>& used) {
  const std::string name = read_string(doc, node, "a material name");
  const int i = library.find(name);
  if (i < 0) {
    std::string known;
    for (const auto& n : library.names()) known += (known.empty() ? "`" : ", `") + n + "`";
    doc.fail(node, "unknown material `" + name + "`" + did_you_mean(name, library.names()) + "; " +
                       library.file + " defines " + known);
  }
  if (used[i] < 0) {
    used[i] = static_cast<int>(materials.size());
    materials.push_back(library.materials[i]);
  }
  return used[i];
}

namespace {

solver::PaperResolution read_resolution(const YamlDocument& doc, const YAML::Node& node) {
  const std::vector<std::string> names = solver::paper_resolution_names();
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "`" : ", `") + n + "`";
  if (node.IsScalar()) {
    const std::string name = node.Scalar();
    if (std::find(names.begin(), names.end(), name) == names.end())
      doc.fail(node, "unknown resolution `" + name + "`" + did_you_mean(name, names) + "; expected " + list +
                         " or a mapping of spacings");
    return solver::paper_resolution(name);
  }
  if (!node.IsMap())
    doc.fail(node, "expected `resolution` to be one of " + list + " or a mapping of spacings, got " +
                       describe_node(node));
  // A custom preset: start from `base` and change what is given.
  MapReader r(doc, node, "`resolution`");
  solver::PaperResolution res = solver::paper_resolution("default");
  if (r.has("base")) res = read_resolution(doc, r.get("base"));
  res.name = "custom";
  res.debris_spacing = r.positive("debris_spacing", k::length, res.debris_spacing);
  res.wall_spacing = r.positive("wall_spacing", k::length, res.wall_spacing);
  res.h_over_dx = r.quantity("h_over_dx", k::dimensionless, res.h_over_dx);
  if (!(res.h_over_dx >= 1.0 && res.h_over_dx <= 2.0))
    r.fail(r.get("h_over_dx"), "`h_over_dx` must lie in [1, 2], got " + describe_node(r.get("h_over_dx")));
  res.wall_core_half_width = r.positive("core_half_width", k::length, res.wall_core_half_width);
  res.wall_max_spacing = r.positive("max_wall_spacing", k::length, res.wall_max_spacing);
  if (res.wall_max_spacing < res.wall_spacing)
    r.fail(r.get("max_wall_spacing"), "`max_wall_spacing` must not be finer than `wall_spacing`");
  r.finish();
  return res;
}

// Maps a plain message of the solver's paper setup to the mapping.
constexpr double kMaxVelocity = 20e3;  // m/s
constexpr double kMaxParticles = 20e6;

std::string number_text(double v) {
  std::ostringstream o;
  o << std::setprecision(3) << v;
  return o.str();
}

// Σ area / spacing² over the bodies: the lattice's particle count.
double estimated_particles(const solver::ScenarioSpec& s) {
  double n = 0;
  for (const auto& b : s.bodies) {
    const double dx = b.spacing > 0 ? b.spacing : s.spacing;
    if (dx > 0) n += (b.x1 - b.x0) * (b.y1 - b.y0) / (dx * dx);
  }
  return n;
}

[[noreturn]] void fail_setup(const YamlDocument& doc, const YAML::Node& at, const std::invalid_argument& e) {
  doc.fail(at, e.what());
}

}  // namespace

std::string default_walls_dir() { return std::string(WHIPPLE_SOURCE_DIR) + "/templates/walls"; }

std::vector<std::string> wall_type_names(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string f = e.path().filename().string();
    if (e.is_regular_file() && f.size() > 9 && f.rfind("type", 0) == 0 && f.substr(f.size() - 5) == ".yaml")
      names.push_back(f.substr(4, f.size() - 9));
  }
  std::sort(names.begin(), names.end());
  return names;
}

solver::WallLayup load_layup(const std::string& path, const MaterialLibrary& library,
                             std::vector<solver::Material>& materials, std::vector<int>& used,
                             const LayupRoles& roles) {
  const YamlDocument doc = YamlDocument::load_file(path);
  MapReader top(doc, doc.root(), "the layup file");
  const YAML::Node main = top.require("layup");
  top.finish();
  MapReader r(doc, main, "`layup`");
  solver::WallLayup layup;
  layup.type = r.string("type");
  r.string("description", "");
  const YAML::Node layers = r.require("layers");
  if (!layers.IsSequence() || layers.size() == 0)
    doc.fail(layers, "expected `layers` to be a list of {name, material, fraction, ply_angle}, got " +
                         describe_node(layers));
  double sum = 0;
  std::vector<std::string> names;
  for (std::size_t i = 0; i < layers.size(); ++i) {
    MapReader l(doc, layers[i], "layer " + std::to_string(i) + " of the layup");
    solver::WallLayer layer;
    layer.name = l.string("name");
    if (std::find(names.begin(), names.end(), layer.name) != names.end())
      l.fail(l.get("name"), "the layer name `" + layer.name + "` is used twice in this layup");
    names.push_back(layer.name);
    const YAML::Node material = l.require("material");
    const YAML::Node* filled = material.IsScalar() ? roles.filled(material.Scalar()) : nullptr;
    layer.material = filled ? use_material(doc, *filled, library, materials, used)
                            : use_material(doc, material, library, materials, used);
    layer.fraction = read_fraction(doc, l.require("fraction"));
    if (l.has("ply_angle")) layer.ply_angle_deg = read_ply_angle(doc, l.get("ply_angle"));
    l.finish();
    sum += layer.fraction;
    layup.layers.push_back(layer);
  }
  if (std::abs(sum - 1.0) > 1e-9) {
    std::ostringstream m;
    m << "the layer fractions add up to " << sum << ", not 1 (the layers must fill the wall thickness)";
    doc.fail(layers, m.str());
  }
  if (r.has("bonded")) {
    const YAML::Node bonded = r.get("bonded");
    if (!bonded.IsSequence())
      doc.fail(bonded, "expected `bonded` to be a list of layer-name pairs `[[a, b], ...]`, got " +
                           describe_node(bonded));
    for (const auto& pair : bonded) {
      if (!pair.IsSequence() || pair.size() != 2)
        doc.fail(pair, "expected a pair of layer names `[a, b]`, got " + describe_node(pair));
      std::string ab[2];
      for (int s = 0; s < 2; ++s) {
        ab[s] = read_string(doc, pair[s], "a layer name");
        if (std::find(names.begin(), names.end(), ab[s]) == names.end())
          doc.fail(pair[s], "`bonded` names no layer `" + ab[s] + "`" + did_you_mean(ab[s], names));
      }
      layup.bonded.emplace_back(ab[0], ab[1]);
    }
  }
  r.finish();
  try {
    solver::validate_layup(layup, materials);
  } catch (const std::invalid_argument& e) {
    fail_setup(doc, main, e);
  }
  return layup;
}

bool names_a_wall_role(const std::string& key) {
  for (const auto& [role, node] : LayupRoles{}.materials)
    if (key == "wall." + role) return true;
  return false;
}

namespace {

// The blocks of a paper case, each read by its own function: the wall (type,
// thickness, the materials of its roles, the layups directory), the end of
// the run, the sensor, the classifier and adaptivity.
void read_wall(const YamlDocument& doc, MapReader& r, MaterialLibrary& library, std::vector<int>& used,
               solver::PaperParams& p) {
  const YAML::Node wall_node = r.require("wall");
  MapReader w(doc, wall_node, "`wall`");
  const YAML::Node type_node = w.require("type");
  const std::string type = read_string(doc, type_node, "a wall type such as `1`, `2-A` or `none`");
  p.wall_thickness = w.positive("thickness", k::length);
  p.wall_width = w.positive("width", k::length, p.wall_width);
  p.bonded = w.choice("bond", {"bonded", "contact"}, 0) == 0;
  // The materials that fill the layups' roles (a layup names `laminate` or
  // `plate`, not a data set): Table 2's Gr/Ep and Table 1's aluminium by
  // default, or any material of the materials file, e.g. `gr_ep_calibrated`.
  LayupRoles roles;
  for (auto& [role, node] : roles.materials) {
    if (!w.has(role)) continue;
    node = w.get(role);
    const std::string name = read_string(doc, node, "a material name");
    if (library.find(name) < 0)
      doc.fail(node, "`wall." + role + "` names no material `" + name + "`" + did_you_mean(name, library.names()) +
                         " of " + library.file);
  }
  std::string dir = default_walls_dir();
  if (w.has("layups")) {
    fs::path d(read_string(doc, w.get("layups"), "a directory of layup files"));
    if (d.is_relative()) d = fs::path(doc.file()).parent_path() / d;
    dir = d.string();
  }
  w.finish();
  if (type == "none") {
    p.has_wall = false;
  } else {
    const fs::path file = fs::path(dir) / ("type" + type + ".yaml");
    if (!fs::is_regular_file(file)) {
      std::vector<std::string> known = wall_type_names(dir);
      std::string list;
      for (const auto& n : known) list += (list.empty() ? "`" : ", `") + n + "`";
      known.push_back("none");
      doc.fail(type_node, "unknown wall type `" + type + "`" + did_you_mean(type, known) + "; " + dir +
                              " offers " + (list.empty() ? "none" : list) +
                              ", and `none` runs the debris cloud alone");
    }
    p.wall = load_layup(file.string(), library, p.materials, used, roles);
  }
}

}  // namespace

void read_time(const YamlDocument& doc, const YAML::Node& node, solver::PaperParams& p, PaperInput& in) {
  MapReader t(doc, node, "`time`");
  if (t.has("end") && !is_auto(t.get("end"))) p.end_time = t.positive("end", k::time);
  if (t.has("limit") && !is_auto(t.get("limit"))) p.end_limit = t.positive("limit", k::time);
  p.limit_factor = t.positive("limit_factor", k::dimensionless, p.limit_factor);
  p.arrival_factor = t.positive("arrival_factor", k::dimensionless, p.arrival_factor);
  p.wall_time_per_thickness = t.quantity("wall_time", kTimePerLength, p.wall_time_per_thickness);
  if (p.wall_time_per_thickness < 0) t.fail(t.get("wall_time"), "`wall_time` must not be negative");
  solver::RunEndSettings& e = p.run_end;
  e.check_interval = t.positive("settle_check_every", k::time, e.check_interval);
  e.zone_half_width = t.positive("zone_half_width", k::length, e.zone_half_width);
  e.settle_fraction = t.positive("settle_fraction", k::dimensionless, e.settle_fraction);
  e.flux_fraction = t.positive("flux_fraction", k::dimensionless, e.flux_fraction);
  for (const char* key : {"settle_fraction", "flux_fraction"})
    if (t.has(key) && t.quantity(key, k::dimensionless) >= 1.0)
      t.fail(t.get(key), std::string("`") + key + "` must be less than 1");
  e.failure_growth = t.quantity("failure_growth", k::dimensionless, e.failure_growth);
  if (e.failure_growth < 0) t.fail(t.get("failure_growth"), "`failure_growth` must not be negative");
  e.quiet_time = t.quantity("quiet_time", k::time, e.quiet_time);
  if (e.quiet_time < 0) t.fail(t.get("quiet_time"), "`quiet_time` must not be negative");
  e.stop_on_perforation = t.boolean("stop_on_perforation", e.stop_on_perforation);
  e.settle_cracked_through = t.boolean("settle_cracked_through", e.settle_cracked_through);
  e.perforation_hold = t.quantity("perforation_hold", k::time, e.perforation_hold);
  if (e.perforation_hold < 0) t.fail(t.get("perforation_hold"), "`perforation_hold` must not be negative");
  p.courant = t.positive("courant", k::dimensionless, p.courant);
  if (p.courant > 1.0) t.fail(t.get("courant"), "`courant` (ω of eq. 23) must not exceed 1");
  in.output_every = t.positive("output_every", k::time, 0.0);
  in.step_history_every = t.positive("step_history_every", k::time, in.step_history_every);
  t.finish();
}

namespace {

void read_sensor(const YamlDocument& doc, const YAML::Node& node, solver::PaperParams& p) {
  MapReader s(doc, node, "`sensor`");
  p.sensor_bin = s.positive("bin_width", k::length, p.sensor_bin);
  p.history_bin = s.positive("history_bin", k::time, p.history_bin);
  p.sensor_deposit = s.choice("deposit", {"kernel", "particle"}, 0) == 0 ? solver::FluxDeposit::Kernel
                                                                         : solver::FluxDeposit::Particle;
  if (s.has("averaging_width")) {
    p.sensor_averaging = s.quantity("averaging_width", k::length);
    if (p.sensor_averaging < 0) s.fail(s.get("averaging_width"), "`averaging_width` must not be negative");
  }
  if (s.has("offset") && !is_auto(s.get("offset"))) {
    p.sensor_offset = s.quantity("offset", k::length);
    if (p.sensor_offset < 0) s.fail(s.get("offset"), "`offset` must not be negative");
  }
  s.finish();
}

}  // namespace

void read_outcome(const YamlDocument& doc, const YAML::Node& node, solver::PaperParams& p, PaperInput& in) {
  MapReader o(doc, node, "`outcome`");
  solver::OutcomeSettings& os = p.outcome;
  os.bond_factor = o.positive("bond_factor", k::dimensionless, os.bond_factor);
  os.occupancy_factor = o.positive("occupancy_factor", k::dimensionless, os.occupancy_factor);
  os.anchor_fraction = o.positive("anchor_fraction", k::dimensionless, os.anchor_fraction);
  os.window_fraction = o.positive("window_fraction", k::dimensionless, os.window_fraction);
  for (const char* key : {"anchor_fraction", "window_fraction"})
    if (o.has(key) && o.quantity(key, k::dimensionless) > 1.0)
      o.fail(o.get(key), std::string("`") + key + "` must not exceed 1");
  if (o.has("exit_distance") && !is_auto(o.get("exit_distance")))
    os.exit_distance = o.positive("exit_distance", k::length);
  os.ejecta_speed = o.quantity("ejecta_speed", k::speed, os.ejecta_speed);
  const long n = o.integer("ejecta_min_particles", os.ejecta_min_particles);
  if (n < 1) o.fail(o.get("ejecta_min_particles"), "`ejecta_min_particles` must be at least 1");
  os.ejecta_min_particles = static_cast<int>(n);
  in.check_every = o.positive("check_every", k::time, in.check_every);
  o.finish();
}

void read_artificial_stress(const YamlDocument& doc, const YAML::Node& node, solver::ArtificialStressSettings& s) {
  MapReader r(doc, node, "`artificial_stress`");
  s.epsilon = r.quantity("epsilon", k::dimensionless, s.epsilon);
  if (!(s.epsilon >= 0.0 && s.epsilon <= 1.0))
    r.fail(r.get("epsilon"), "`epsilon` (the artificial stress's ε) must lie in [0, 1], got " +
                                 describe_node(r.get("epsilon")));
  r.finish();
}

void read_adaptivity(const YamlDocument& doc, const YAML::Node& a, PaperInput& in) {
  if (a.IsScalar()) {
    in.adaptivity = read_bool(doc, a);
  } else {
    MapReader ar(doc, a, "`adaptivity`");
    in.adaptivity = ar.boolean("enabled", true);
    solver::AdaptivitySettings& as = in.adaptivity_settings;
    // Integers are range-checked here (a negative count must not wrap round
    // to a huge unsigned one); the physics limits are validate()'s.
    const long interval = ar.integer("interval", as.interval);
    if (interval < 1 || interval > 1'000'000)
      ar.fail(ar.get("interval"), "`interval` must be a positive number of steps (got " +
                                      std::to_string(interval) + ")");
    as.interval = static_cast<int>(interval);
    as.generation = ar.boolean("generation", as.generation);
    as.merger = ar.boolean("merger", as.merger);
    as.generation_stretch = ar.positive("generation_stretch", k::dimensionless, as.generation_stretch);
    as.merge_distance = ar.positive("merge_distance", k::dimensionless, as.merge_distance);
    const long cap = ar.integer("max_particles", static_cast<long>(as.max_particles));
    if (cap < 1)
      ar.fail(ar.get("max_particles"), "`max_particles` must be a positive particle count (got " +
                                           std::to_string(cap) + ")");
    as.max_particles = static_cast<std::size_t>(cap);
    as.h_over_dx = ar.quantity("h_over_dx", k::dimensionless, as.h_over_dx);
    as.min_mass_fraction = ar.quantity("min_mass_fraction", k::dimensionless, as.min_mass_fraction);
    try {
      as.validate();
    } catch (const solver::AdaptivityParameterError& e) {
      ar.fail(ar.has(e.parameter()) ? ar.get(e.parameter()) : a, e.what());
    }
    ar.finish();
  }
}

PaperInput read_paper_input(const YamlDocument& doc, const YAML::Node& main) {
  PaperInput in;
  solver::PaperParams& p = in.params;
  MapReader r(doc, main, "`paper`");
  r.allow("name");

  MaterialLibrary library = read_scenario_materials(doc, r);
  std::vector<int> used(library.materials.size(), -1);

  p.velocity = r.positive("velocity", k::speed);
  if (p.velocity > kMaxVelocity)
    r.fail(r.get("velocity"), "an impact velocity of " + number_text(p.velocity / 1e3) +
                                  " km/s is outside the model: the Mie-Grüneisen fits and the "
                                  "material data hold up to 20 km/s (docs/input.md \"Ranges\")");
  {
    MapReader pr(doc, r.require("projectile"), "`projectile`");
    p.projectile_mass = pr.positive("mass", k::mass_per_length);
    p.aluminium = pr.has("material") ? use_material(doc, pr.get("material"), library, p.materials, used)
                                     : use_material(doc, YAML::Node("aluminium"), library, p.materials, used);
    pr.finish();
  }
  {
    MapReader sh(doc, r.require("shield"), "`shield`");
    p.shield_thickness = sh.positive("thickness", k::length);
    p.shield_width = sh.positive("width", k::length, p.shield_width);
    if (sh.has("material")) p.shield_material = use_material(doc, sh.get("material"), library, p.materials, used);
    sh.finish();
  }
  p.standoff = r.positive("standoff", k::length, p.standoff);
  {
    // The projectile must fit between the shield and the wall.
    const double side = std::sqrt(p.projectile_mass / p.materials[p.aluminium].eos.rho0);
    if (p.standoff < side)
      r.fail(r.has("standoff") ? r.get("standoff") : main, "a standoff of " + number_text(p.standoff * 1e3) +
                                     " mm is shorter than the projectile (" + number_text(side * 1e3) +
                                     " mm): the debris cloud could not form (docs/input.md \"Ranges\")");
  }
  read_wall(doc, r, library, used, p);
  p.resolution = read_resolution(doc, r.require("resolution"));

  if (r.has("time")) read_time(doc, r.get("time"), p, in);
  if (r.has("sensor")) read_sensor(doc, r.get("sensor"), p);
  in.check_every = 2e-6;
  if (r.has("outcome")) read_outcome(doc, r.get("outcome"), p, in);
  p.sleep_wall = r.boolean("sleep_wall", true);
  p.remove_departed = r.boolean("remove_departed", false);
  if (r.has("adaptivity")) read_adaptivity(doc, r.get("adaptivity"), in);
  r.finish();
  return in;
}

std::shared_ptr<solver::WallWaker> attach_impact_observers(const solver::PaperSetup& setup, double check_every,
                                                           double step_every, solver::Simulation& sim,
                                                           RunExtras& ex) {
  if (setup.sleep_wall) solver::put_wall_to_sleep(sim.particles(), sim.model());
  auto waker = std::make_shared<solver::WallWaker>(sim);
  ex.observers.push_back(waker);
  auto sensor = std::make_shared<solver::DebrisFluxSensor>(setup.sensor);
  ex.observers.push_back(sensor);
  ex.contributors.push_back(std::make_shared<solver::FluxSummary>(sensor));
  std::shared_ptr<solver::OutcomeMonitor> monitor;
  if (setup.has_wall) {
    monitor = std::make_shared<solver::OutcomeMonitor>(setup.wall, setup.outcome, check_every);
    ex.observers.push_back(monitor);
    ex.contributors.push_back(monitor);
  }
  if (setup.auto_end) {  // after the sensor and the monitor: it reads both
    auto end = std::make_shared<solver::RunEndMonitor>(setup.run_end, setup.wall, setup.sensor, sensor, monitor);
    ex.observers.push_back(end);
    ex.contributors.push_back(end);
  }
  auto steps = std::make_shared<solver::TimeStepHistory>(step_every);
  ex.observers.push_back(steps);
  ex.contributors.push_back(steps);
  return waker;
}

LoadedScenario read_paper_scenario(const YamlDocument& doc, const YAML::Node& main) {
  PaperInput in = read_paper_input(doc, main);
  solver::PaperSetup setup;
  try {
    setup = solver::build_paper_setup(in.params);
  } catch (const std::invalid_argument& e) {
    fail_setup(doc, main, e);
  }
  LoadedScenario out;
  out.file = doc.file();
  out.kind = "paper";
  out.position = doc.position(main);
  out.spec = setup.scenario;
  // A preset or geometry that would need more particles than a machine holds
  // is refused before any is made.
  const double count = estimated_particles(setup.scenario);
  if (count > kMaxParticles)
    doc.fail(main["resolution"].IsDefined() ? main["resolution"] : main,
             "this configuration would need about " + number_text(count / 1e6) + " million particles, more than the " +
                 number_text(kMaxParticles / 1e6) + " million the solver accepts (about 0.9 kB each in memory); "
                 "coarsen the resolution or narrow the wall (docs/input.md \"Ranges\")");
  MapReader names(doc, main, "`paper`");
  if (names.has("name")) out.spec.name = names.string("name");
  out.output_every = in.output_every > 0 ? in.output_every : setup.reference_time / 10;
  // Solver geometry errors name bodies: point them at the keys that size them.
  out.named.emplace_back("projectile", doc.position(main["projectile"]["mass"]));
  out.named.emplace_back("shield", doc.position(main["shield"]["thickness"]));
  for (const auto& b : setup.wall_bodies) out.named.emplace_back(b, doc.position(main["wall"]["thickness"]));
  for (const auto& l : in.params.wall.layers) out.named.emplace_back(l.name, doc.position(main["wall"]["type"]));

  const solver::PaperParams params = in.params;
  const bool adapt = in.adaptivity;
  const solver::AdaptivitySettings adapt_settings = in.adaptivity_settings;
  const double check_every = in.check_every;
  const double step_every = in.step_history_every;
  out.extras.push_back([setup, params, adapt, adapt_settings, check_every, step_every](solver::Simulation& sim,
                                                                                       RunExtras& ex) {
    auto waker = attach_impact_observers(setup, check_every, step_every, sim, ex);
    if (adapt) {
      auto a = std::make_shared<solver::ParticleAdaptivity>(adapt_settings);
      ex.adapter = a;
      ex.contributors.push_back(std::make_shared<solver::AdaptivitySummary>(*a));
    }
    ex.contributors.push_back(std::make_shared<solver::PaperSummary>(setup, params, waker));
  });
  return out;
}

void register_paper_kind() { register_scenario_kind("paper", read_paper_scenario); }

}  // namespace whipple::study
