// The paper's configuration (Figure 1, section 3.1; docs/walls.md "The
// configuration", "Rear-wall types"): projectile side from its mass, standoff,
// layer thicknesses of the five wall types, masses ρ·area per body, bonded
// pairs, bad layups, and the sleeping wall being an exact shortcut; the
// `paper:` document, the layup templates, bad input and the CLI.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <map>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "solver/cases/paper_setup.h"
#include "solver/scenario.h"
#include "study/input/paper_io.h"
#include "study/input/scenario_io.h"
#include "study/input/study_spec.h"
#include "support/paper_materials.h"
#include "support/files.h"

using namespace whipple::solver;
using whipple::test_support::paper_aluminium;

namespace {

constexpr int kAl = 0, kGrEp = 1;

Material gr_ep() {  // Table 2 data the geometry needs (ρ0); strength is not exercised
  Material m;
  m.name = "gr_ep";
  m.specific_heat = 1000.0;
  m.eos = {1600.0, 4690.0, 1.57, 0.87};
  m.strength = StrengthModel::Hydrodynamic;
  return m;
}

// The layups of docs/walls.md "Rear-wall types", written out by hand.
WallLayup spec_layup(const std::string& type) {
  WallLayup l;
  l.type = type;
  auto laminate = [&](double share) {
    const double f = share / 4;
    for (auto [name, angle] : {std::pair{"ply1", 0.0}, {"ply2", 90.0}, {"ply3", 90.0}, {"ply4", 0.0}})
      l.layers.push_back({name, kGrEp, f, angle});
  };
  if (type == "1") laminate(1.0);
  const double plate = (type[0] == '2') ? 0.25 : 0.5;
  if (type == "2-A" || type == "3-A") {
    laminate(1 - plate);
    l.layers.push_back({"plate", kAl, plate, 0.0});
    l.bonded = {{"ply4", "plate"}};
  } else if (type == "2-B" || type == "3-B") {
    l.layers.push_back({"plate", kAl, plate, 0.0});
    laminate(1 - plate);
    l.bonded = {{"plate", "ply1"}};
  }
  return l;
}

PaperParams coarse_params(const std::string& type) {
  PaperParams p;
  p.materials = {paper_aluminium(), gr_ep()};
  p.aluminium = kAl;
  p.wall = spec_layup(type);
  p.resolution = paper_resolution("coarse");
  return p;
}

// Extent in y and total mass of the particles of each layer name in the wall.
struct LayerStats { double y_top = -1e9, y_bottom = 1e9, mass = 0; int material = -1; };
std::map<std::string, LayerStats> layer_stats(const BuiltScenario& b) {
  std::map<std::string, LayerStats> out;
  const auto& ps = b.particles;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (b.model.bodies[ps.body[i]].role != BodyRole::Wall) continue;
    const Layer& layer = b.model.layers[ps.layer[i]];
    auto& s = out[layer.name];
    s.y_top = std::max(s.y_top, ps.y[i]);
    s.y_bottom = std::min(s.y_bottom, ps.y[i]);
    s.mass += ps.mass[i];
    s.material = layer.material;
  }
  return out;
}

double body_mass(const BuiltScenario& b, BodyRole role) {
  double m = 0;
  for (std::size_t i = 0; i < b.particles.size(); ++i)
    if (b.model.bodies[b.particles.body[i]].role == role) m += b.particles.mass[i];
  return m;
}

}  // namespace

TEST(PaperSetup, ProjectileSideFromMassPerLength) {
  // a = sqrt(m′/ρ0) = sqrt(0.011 kg/m / 2785 kg/m³) = 1.98739 mm ≈ 2.0 mm,
  // the paper's "side length 2 mm, i.e. 0.11 g/cm".
  PaperSetup s = build_paper_setup(coarse_params("1"));
  EXPECT_NEAR(s.projectile_side, 1.98739e-3, 1e-8);
  EXPECT_NEAR(s.projectile_side, 2.0e-3, 0.02e-3);
  // Case B's lightest projectile, 0.028 g/cm: a = sqrt(0.0028/2785) = 1.002689 mm.
  PaperParams p = coarse_params("1");
  p.projectile_mass = 0.0028;
  EXPECT_NEAR(build_paper_setup(p).projectile_side, 1.002689e-3, 1e-9);
}

TEST(PaperSetup, GeometryOfFigure1) {
  PaperParams p = coarse_params("1");
  PaperSetup s = build_paper_setup(p);
  const BodySpec* proj = nullptr;
  const BodySpec* shield = nullptr;
  double wall_x0 = 1, wall_x1 = -1, wall_top = -1, wall_bottom = 1;
  for (const auto& b : s.scenario.bodies) {
    if (b.role == BodyRole::Projectile) proj = &b;
    if (b.role == BodyRole::Shield) shield = &b;
    if (b.role == BodyRole::Wall) {
      wall_x0 = std::min(wall_x0, b.x0); wall_x1 = std::max(wall_x1, b.x1);
      wall_top = std::max(wall_top, b.y1); wall_bottom = std::min(wall_bottom, b.y0);
    }
  }
  ASSERT_TRUE(proj && shield);
  constexpr double tol = 1e-15;  // metres: rounding of the sums
  EXPECT_NEAR(shield->y0 - wall_top, 0.100, tol);          // standoff: shield rear face to wall top
  EXPECT_NEAR(shield->y1 - shield->y0, 1.4e-3, tol);       // H_d
  EXPECT_NEAR(shield->x1 - shield->x0, 30e-3, tol);        // W_d
  EXPECT_NEAR(wall_x1 - wall_x0, 0.400, tol);              // W_r
  EXPECT_NEAR(wall_top - wall_bottom, 16e-3, tol);         // H_r
  EXPECT_EQ(proj->y0, shield->y1);                         // projectile on the shield's face
  EXPECT_DOUBLE_EQ(proj->vy, -4000.0);                     // −y at 4 km/s, impact angle 0°
  EXPECT_DOUBLE_EQ(proj->vx, 0.0);
  EXPECT_NEAR(0.5 * (proj->x0 + proj->x1), 0.0, 1e-15);    // on the shot line
  // Sensor line just above the top face, out of reach of the wall's kernel.
  const auto& r = p.resolution;
  EXPECT_NEAR(s.sensor.y_line, r.h_over_dx * (r.debris_spacing + r.wall_spacing), tol);
  EXPECT_NEAR(s.sensor.x1 - s.sensor.x0, 0.400, tol);
  EXPECT_DOUBLE_EQ(s.sensor.bin_width, 1e-3);
  // Reference time: 1.5 × (100 + 1.4) mm / 4 km/s + 1.5 µs/mm × 16 mm =
  // 38.025 + 24 µs; the auto end's hard limit is six times it.
  EXPECT_NEAR(s.reference_time, 62.025e-6, 1e-12);
  EXPECT_TRUE(s.auto_end);
  EXPECT_NEAR(s.end_time, 6 * 62.025e-6, 1e-12);
  EXPECT_NEAR(s.scenario.settings.end_time, s.end_time, 1e-15);
  // A fixed end replaces both.
  p.end_time = 50e-6;
  const PaperSetup fixed = build_paper_setup(p);
  EXPECT_FALSE(fixed.auto_end);
  EXPECT_DOUBLE_EQ(fixed.end_time, 50e-6);
}

TEST(PaperSetup, LayerThicknessesAndMassesOfEachType) {
  // docs/walls.md: Type 1 = plies of H_r/4; 2-A/2-B = laminate 3/4 H_r + plate
  // 1/4 H_r (plate behind / on top); 3-A/3-B the same with a plate of H_r/2.
  const double Hr = 16e-3, Wr = 0.4;
  const std::map<std::string, std::vector<std::pair<std::string, double>>> expected = {
      {"1", {{"ply1", 4e-3}, {"ply2", 4e-3}, {"ply3", 4e-3}, {"ply4", 4e-3}}},
      {"2-A", {{"ply1", 3e-3}, {"ply2", 3e-3}, {"ply3", 3e-3}, {"ply4", 3e-3}, {"plate", 4e-3}}},
      {"2-B", {{"plate", 4e-3}, {"ply1", 3e-3}, {"ply2", 3e-3}, {"ply3", 3e-3}, {"ply4", 3e-3}}},
      {"3-A", {{"ply1", 2e-3}, {"ply2", 2e-3}, {"ply3", 2e-3}, {"ply4", 2e-3}, {"plate", 8e-3}}},
      {"3-B", {{"plate", 8e-3}, {"ply1", 2e-3}, {"ply2", 2e-3}, {"ply3", 2e-3}, {"ply4", 2e-3}}}};
  for (const auto& [type, layers] : expected) {
    SCOPED_TRACE("type " + type);
    PaperParams p = coarse_params(type);
    BuiltScenario b = build_scenario(build_paper_setup(p).scenario);
    auto stats = layer_stats(b);
    ASSERT_EQ(stats.size(), layers.size());
    double top = 0;  // the layers stack from the top face down
    for (const auto& [name, t] : layers) {
      const LayerStats& s = stats.at(name);
      const double rho = b.model.materials[s.material].eos.rho0;
      // Mass = ρ · W_r · t per metre of depth, exactly (the lattice fits the layer).
      EXPECT_NEAR(s.mass, rho * Wr * t, 1e-12 * rho * Wr * t) << name;
      EXPECT_EQ(s.material, name == "plate" ? kAl : kGrEp) << name;
      // Particle centres lie inside the layer's band [top − t, top].
      EXPECT_LT(s.y_top, top) << name;
      EXPECT_GT(s.y_bottom, top - t) << name;
      top -= t;
    }
    EXPECT_NEAR(top, -Hr, 1e-15);
  }
}

TEST(PaperSetup, PlyAnglesFollowTheLayup) {
  BuiltScenario b = build_scenario(build_paper_setup(coarse_params("1")).scenario);
  std::map<std::string, double> angle;
  for (const auto& l : b.model.layers) angle[l.name] = l.ply_angle_deg;
  EXPECT_EQ(angle.at("ply1"), 0.0);
  EXPECT_EQ(angle.at("ply2"), 90.0);
  EXPECT_EQ(angle.at("ply3"), 90.0);
  EXPECT_EQ(angle.at("ply4"), 0.0);
}

TEST(PaperSetup, ProjectileAndShieldMasses) {
  PaperParams p = coarse_params("1");
  BuiltScenario b = build_scenario(build_paper_setup(p).scenario);
  EXPECT_NEAR(body_mass(b, BodyRole::Projectile), 0.011, 1e-15);              // m′ = ρ0 a²
  EXPECT_NEAR(body_mass(b, BodyRole::Shield), 2785.0 * 30e-3 * 1.4e-3, 1e-15);  // ρ0 W_d H_d
  EXPECT_NEAR(body_mass(b, BodyRole::Wall), 1600.0 * 0.4 * 16e-3, 1e-12);      // ρ0 W_r H_r
}

TEST(PaperSetup, GradedWallKeepsTheCoreSpacing) {
  // Within the core the wall has the preset's spacing; outside, coarser
  // bands, never coarser than the thinnest layer.
  PaperParams p = coarse_params("2-A");
  PaperSetup s = build_paper_setup(p);
  ASSERT_GE(s.wall_bodies.size(), 3u);
  for (const auto& b : s.scenario.bodies) {
    if (b.role != BodyRole::Wall) continue;
    if (b.name == "wall") {
      EXPECT_DOUBLE_EQ(b.spacing, p.resolution.wall_spacing);
      EXPECT_DOUBLE_EQ(b.x1, p.resolution.wall_core_half_width);
    }
    EXPECT_GE(b.spacing, p.resolution.wall_spacing);
    EXPECT_LE(b.spacing, 3e-3);  // 3/16 × 16 mm, the thinnest ply of 2-A
  }
}

TEST(PaperSetup, PlateBondedUnlessContactIsAsked) {
  auto plate_and_ply4 = [](const BuiltScenario& b, bool& bonded, bool& ply_pair_bonded) {
    int plate = -1, ply4 = -1, ply3 = -1;
    for (std::size_t l = 0; l < b.model.layers.size(); ++l) {
      if (b.model.bodies[b.model.layers[l].body].name != "wall") continue;
      if (b.model.layers[l].name == "plate") plate = static_cast<int>(l);
      if (b.model.layers[l].name == "ply4") ply4 = static_cast<int>(l);
      if (b.model.layers[l].name == "ply3") ply3 = static_cast<int>(l);
    }
    ASSERT_TRUE(plate >= 0 && ply4 >= 0 && ply3 >= 0);
    bonded = b.model.interactions.is_bonded(plate, ply4);
    ply_pair_bonded = b.model.interactions.is_bonded(ply3, ply4);
  };
  bool bonded = false, plies = true;
  PaperParams p = coarse_params("2-A");
  plate_and_ply4(build_scenario(build_paper_setup(p).scenario), bonded, plies);
  EXPECT_TRUE(bonded);   // the hybrid's plate is bonded to its laminate by default
  EXPECT_FALSE(plies);   // plies meet through the contact rule (Figure 2)
  p.bonded = false;
  plate_and_ply4(build_scenario(build_paper_setup(p).scenario), bonded, plies);
  EXPECT_FALSE(bonded);  // wall.bond = contact
}

TEST(PaperSetup, BandsOfOneLayerAreOneContinuum) {
  BuiltScenario b = build_scenario(build_paper_setup(coarse_params("1")).scenario);
  std::vector<int> ply1;
  for (std::size_t l = 0; l < b.model.layers.size(); ++l)
    if (b.model.layers[l].name == "ply1") ply1.push_back(static_cast<int>(l));
  ASSERT_GE(ply1.size(), 3u);
  for (int a : ply1)
    for (int c : ply1) EXPECT_TRUE(b.model.interactions.is_bonded(a, c));
}

TEST(PaperSetup, BadLayupsAreRejected) {
  PaperParams p = coarse_params("1");
  p.wall.layers[1].ply_angle_deg = 45;
  EXPECT_THROW(build_paper_setup(p), std::invalid_argument);
  p = coarse_params("1");
  p.wall.layers[0].fraction = 0.3;  // sums to 1.05
  EXPECT_THROW(build_paper_setup(p), std::invalid_argument);
  p = coarse_params("2-A");
  p.wall.bonded = {{"ply4", "plates"}};
  EXPECT_THROW(build_paper_setup(p), std::invalid_argument);
  p = coarse_params("1");
  p.wall.layers[0].material = 7;
  EXPECT_THROW(build_paper_setup(p), std::invalid_argument);
  EXPECT_THROW(paper_resolution("medium"), std::invalid_argument);
}

TEST(PaperSetup, DebrisOnlyHasTheSensorLineAndNoWall) {
  PaperParams p = coarse_params("1");
  p.has_wall = false;
  PaperSetup s = build_paper_setup(p);
  BuiltScenario b = build_scenario(s.scenario);
  EXPECT_EQ(body_mass(b, BodyRole::Wall), 0.0);
  EXPECT_FALSE(s.has_wall);
  EXPECT_GT(s.sensor.y_line, 0.0);
  // The with-wall reference time, so both get the same hard limit.
  EXPECT_NEAR(s.reference_time, 62.025e-6, 1e-12);
}

// The sleeping wall is exact: a small shot (projectile on a thin plate, a
// wall 5 mm below) run with the wall asleep until the debris comes near and
// run with it awake from the start ends in the same state, bit for bit.
TEST(PaperSetup, SleepingWallIsAnExactShortcut) {
  auto run = [](bool sleep, double& wake_time) {
    PaperParams p;
    p.materials = {paper_aluminium()};
    p.wall.type = "al";
    p.wall.layers = {{"plate", 0, 1.0, 0.0}};
    p.velocity = 3000;
    p.projectile_mass = 2785.0 * 1e-6;  // a = 1 mm
    p.shield_thickness = 0.5e-3;
    p.shield_width = 4e-3;
    p.standoff = 3e-3;
    p.wall_width = 12e-3;
    p.wall_thickness = 2e-3;
    p.resolution = {"test", 0.25e-3, 0.25e-3, 1.2, 6e-3, 0.25e-3};
    p.end_time = 1.6e-6;
    p.sleep_wall = sleep;
    PaperSetup s = build_paper_setup(p);
    BuiltScenario b = build_scenario(s.scenario);
    if (s.sleep_wall) put_wall_to_sleep(b.particles, b.model);
    Simulation sim(std::move(b.model), std::move(b.particles), s.scenario.settings);
    WallWaker waker(sim);
    DebrisFluxSensor sensor(s.sensor);
    sim.add_observer(&waker);
    sim.add_observer(&sensor);
    sim.run();
    wake_time = waker.wake_time();
    std::map<int, std::array<double, 4>> state;
    const auto& ps = sim.particles();
    for (std::size_t i = 0; i < ps.size(); ++i) state[ps.id[i]] = {ps.x[i], ps.y[i], ps.vx[i], ps.vy[i]};
    return std::pair{state, sensor.fluence()};
  };
  double wake_asleep = 0, wake_awake = 0;
  auto [asleep, fl_asleep] = run(true, wake_asleep);
  auto [awake, fl_awake] = run(false, wake_awake);
  // The wall slept while the debris crossed most of the 3 mm standoff (the
  // front, slower than 3 km/s after the shield, must come within 3h = 0.9 mm
  // of the wall's top row: ≥ 2.2 mm / 3 km/s = 0.74 µs) and then took part.
  EXPECT_GT(wake_asleep, 0.6e-6);
  EXPECT_LT(wake_asleep, 1.3e-6);
  EXPECT_EQ(wake_awake, 0.0);
  ASSERT_EQ(asleep.size(), awake.size());
  for (const auto& [id, v] : awake) EXPECT_EQ(asleep.at(id), v) << "particle " << id;
  EXPECT_EQ(fl_asleep, fl_awake);
  double e = 0;
  for (double f : fl_awake) e = std::max(e, f);
  EXPECT_GT(e, 0.0);
}

// ---------------------------------------------------------------------------
// The `paper:` document, the layup templates and bad input (study/input/paper_io.h).

namespace fs = std::filesystem;
using whipple::study::InputError;

namespace {

const std::string kSource = WHIPPLE_TEST_SOURCE_DIR;
const std::string kWallYaml = kSource + "/templates/paper/wall.yaml";

whipple::study::PaperInput paper_input(const std::vector<std::string>& overrides = {}) {
  auto doc = whipple::study::YamlDocument::load_file(kWallYaml);
  YAML::Node main = doc.root()["paper"];
  doc.apply_overrides(main, overrides);
  return whipple::study::read_paper_input(doc, main);
}

// A layup directory with one file, type<name>.yaml.
struct TempDir {
  fs::path path;
  TempDir() {
    char pattern[] = "/tmp/whipple_paper_XXXXXX";
    path = ::mkdtemp(pattern);
  }
  ~TempDir() { fs::remove_all(path); }
  void write(const std::string& name, const std::string& text) const { std::ofstream(path / name) << text; }
};

}  // namespace

TEST(PaperInput, TemplateDefaults) {
  // templates/paper/wall.yaml: 4 km/s, 0.11 g/cm, 1.4 mm shield, Type 1, 16 mm, default.
  const auto in = paper_input();
  const auto& p = in.params;
  EXPECT_DOUBLE_EQ(p.velocity, 4000.0);
  EXPECT_DOUBLE_EQ(p.projectile_mass, 0.011);  // 0.11 g/cm = 0.011 kg/m
  EXPECT_DOUBLE_EQ(p.shield_thickness, 1.4e-3);
  EXPECT_DOUBLE_EQ(p.shield_width, 30e-3);
  EXPECT_DOUBLE_EQ(p.standoff, 0.1);
  EXPECT_TRUE(p.has_wall);
  EXPECT_EQ(p.wall.type, "1");
  EXPECT_DOUBLE_EQ(p.wall_thickness, 16e-3);
  EXPECT_DOUBLE_EQ(p.wall_width, 0.4);
  EXPECT_TRUE(p.bonded);
  EXPECT_EQ(p.resolution.name, "default");
  EXPECT_EQ(p.end_time, 0.0);  // auto
  EXPECT_EQ(p.materials[p.aluminium].name, "aluminium");
}

TEST(PaperInput, LayupTemplatesMatchTheSpecLayups) {
  for (const std::string type : {"1", "2-A", "2-B", "3-A", "3-B"}) {
    SCOPED_TRACE("type " + type);
    const auto in = paper_input({"wall.type=" + type});
    const WallLayup& got = in.params.wall;
    const WallLayup want = spec_layup(type);
    ASSERT_EQ(got.layers.size(), want.layers.size());
    for (std::size_t i = 0; i < want.layers.size(); ++i) {
      EXPECT_EQ(got.layers[i].name, want.layers[i].name);
      EXPECT_DOUBLE_EQ(got.layers[i].fraction, want.layers[i].fraction);
      EXPECT_EQ(got.layers[i].ply_angle_deg, want.layers[i].ply_angle_deg);
      const std::string mat = in.params.materials[got.layers[i].material].name;
      EXPECT_EQ(mat, want.layers[i].material == kAl ? "aluminium" : "gr_ep");
    }
    EXPECT_EQ(got.bonded, want.bonded);
  }
  EXPECT_EQ(whipple::study::wall_type_names(whipple::study::default_walls_dir()),
            (std::vector<std::string>{"1", "2-A", "2-B", "3-A", "3-B"}));
}

TEST(PaperInput, TheOrchestratorsOverrides) {
  const auto in = paper_input({"velocity=3km/s", "projectile.mass=0.028g/cm", "shield.thickness=2.5mm",
                               "wall.type=2-A", "wall.thickness=8mm", "resolution=coarse", "wall.bond=contact"});
  const auto& p = in.params;
  EXPECT_DOUBLE_EQ(p.velocity, 3000.0);
  EXPECT_DOUBLE_EQ(p.projectile_mass, 0.0028);
  EXPECT_DOUBLE_EQ(p.shield_thickness, 2.5e-3);
  EXPECT_EQ(p.wall.type, "2-A");
  EXPECT_DOUBLE_EQ(p.wall_thickness, 8e-3);
  EXPECT_EQ(p.resolution.name, "coarse");
  EXPECT_FALSE(p.bonded);
  EXPECT_FALSE(paper_input({"wall.type=none"}).params.has_wall);
}

TEST(PaperInput, LoadsAsAScenarioKind) {
  const auto s = whipple::study::load_scenario(kWallYaml, {"resolution=coarse", "wall.type=3-B"});
  EXPECT_EQ(s.kind, "paper");
  EXPECT_EQ(s.extras.size(), 1u);
  int walls = 0;
  for (const auto& b : s.spec.bodies) walls += b.role == BodyRole::Wall;
  EXPECT_EQ(walls, 9);  // the core |x| < 20 mm, then [20,40], [40,80], [80,160], [160,200] mm each side
}

// `--set materials.NAME...` reaches the materials file the scenario reads
// (here the template, named by no `materials:` key), and the layups' roles
// take the materials `wall.laminate` and `wall.plate` name.
TEST(PaperInput, MaterialKeysAndLayupRolesReachTheWall) {
  // The material of the top ply of a wall body.
  auto ply_of = [](const whipple::study::LoadedScenario& s, const std::string& body) -> const Material& {
    for (const auto& b : s.spec.bodies)
      if (b.name == body && !b.layers.empty()) return s.spec.materials.at(b.layers.front().material);
    throw std::runtime_error("no wall body " + body);
  };
  const auto base = whipple::study::load_scenario(kWallYaml, {"resolution=coarse"});
  const auto weak = whipple::study::load_scenario(kWallYaml, {"resolution=coarse", "materials.gr_ep.failure.scale=0.25"});
  std::string body;
  for (const auto& b : base.spec.bodies)
    if (b.role == BodyRole::Wall) body = b.name;
  ASSERT_EQ(ply_of(base, body).name, "gr_ep");
  // Table 2: Xt = 1.45 GPa; all six strengths are scaled by the same factor.
  EXPECT_DOUBLE_EQ(ply_of(base, body).composite.Xt, 1.45e9);
  EXPECT_DOUBLE_EQ(ply_of(weak, body).composite.Xt, 0.25 * 1.45e9);
  EXPECT_DOUBLE_EQ(ply_of(weak, body).composite.S12, 0.25 * ply_of(base, body).composite.S12);
  EXPECT_DOUBLE_EQ(ply_of(weak, body).composite.Yc, 0.25 * ply_of(base, body).composite.Yc);
  // The fingerprint sees the option (a checkpoint of the other run is refused).
  EXPECT_NE(whipple::study::scenario_fingerprint(base), whipple::study::scenario_fingerprint(weak));

  // Type 2-A: the plies from the laminate role, the plate from the plate role.
  const auto swapped = whipple::study::load_scenario(
      kWallYaml, {"resolution=coarse", "wall.type=2-A", "wall.laminate=aluminium", "wall.plate=gr_ep"});
  const auto in = paper_input({"wall.type=2-A", "wall.laminate=aluminium", "wall.plate=gr_ep"});
  for (const auto& l : in.params.wall.layers)
    EXPECT_EQ(in.params.materials[l.material].name, l.name == "plate" ? "gr_ep" : "aluminium") << l.name;
  (void)swapped;
  try {
    paper_input({"wall.laminate=gr_epp"});
    ADD_FAILURE() << "an unknown laminate was accepted";
  } catch (const whipple::study::InputError& e) {
    EXPECT_NE(e.message().find("did you mean `gr_ep`"), std::string::npos) << e.what();
  }
}

// A checkpoint is of its run when the run is made of the same things: the
// materials it uses, not every definition of the materials file. An edit to
// a material the run does not use keeps the fingerprint (its checkpoints
// resume); an edit to one it uses, directly or through a YAML alias, does not.
TEST(PaperInput, TheFingerprintCoversTheMaterialsTheRunUsesAndNoOthers) {
  whipple::test_support::ScratchDir scratch("fingerprint_parts");
  const std::string original = whipple::test_support::slurp(kSource + "/templates/materials.yaml");
  const std::string file = (scratch.dir / "materials.yaml").string();
  auto write = [&](const std::string& text) { std::ofstream(file, std::ios::trunc) << text; };
  auto edited = [&](const std::string& from, const std::string& to) {
    const std::size_t at = original.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    EXPECT_EQ(original.find(from, at + 1), std::string::npos) << from << " is not unique";
    std::string t = original;
    return t.replace(at, from.size(), to);
  };
  auto load = [&](const std::string& laminate) {
    return whipple::study::load_scenario(kWallYaml,
                                         {"resolution=coarse", "materials=" + file, "wall.laminate=" + laminate});
  };
  using whipple::study::fingerprint_matches;
  using whipple::study::scenario_fingerprint;

  write(original);
  const auto table2 = load("gr_ep"), calibrated = load("gr_ep_calibrated");
  const std::string fp_table2 = scenario_fingerprint(table2), fp_calibrated = scenario_fingerprint(calibrated);
  EXPECT_NE(fp_table2, fp_calibrated);
  EXPECT_TRUE(fingerprint_matches(fp_table2, table2));
  EXPECT_FALSE(fingerprint_matches(fp_calibrated, table2));
  // A checkpoint written before materials were fingerprinted one by one
  // carries the digest of each input file whole: accepted while nothing
  // has changed.
  std::string whole;
  for (const auto& [path, digest] : table2.input_files) whole += "file " + digest + "\n";
  for (const auto& o : table2.overrides) whole += "set " + o + "\n";
  EXPECT_TRUE(fingerprint_matches(whipple::study::sha256_hex(whole), table2));

  // The calibrated laminate's scale: only the calibrated run changes.
  write(edited("scale: 0.2125 ", "scale: 0.3 "));
  EXPECT_EQ(scenario_fingerprint(load("gr_ep")), fp_table2);
  EXPECT_NE(scenario_fingerprint(load("gr_ep_calibrated")), fp_calibrated);
  // ... while the whole-file fingerprint of before sees the edit.
  EXPECT_FALSE(fingerprint_matches(whipple::study::sha256_hex(whole), load("gr_ep")));

  // Table 2's sound speed: both change, the calibrated one through its
  // alias `eos: *gr_ep_eos`.
  write(edited("c0: 4.69 km/s", "c0: 4.70 km/s"));
  EXPECT_NE(scenario_fingerprint(load("gr_ep")), fp_table2);
  EXPECT_NE(scenario_fingerprint(load("gr_ep_calibrated")), fp_calibrated);

  // A material neither run uses, and a comment: both keep their fingerprints.
  write("# a note\n" + edited("Aluminium EOS of Table 1 without strength", "Table 1's EOS, no strength"));
  EXPECT_EQ(scenario_fingerprint(load("gr_ep")), fp_table2);
  EXPECT_EQ(scenario_fingerprint(load("gr_ep_calibrated")), fp_calibrated);
  // ... but a used material that no definition of the file names (a kind
  // that derived one under a new name) makes every definition count: the
  // unused material's edit is then seen.
  auto renamed = load("gr_ep");
  renamed.spec.materials.back().name += " (derived)";
  write(original);
  auto renamed_before = load("gr_ep");
  renamed_before.spec.materials.back().name += " (derived)";
  EXPECT_NE(scenario_fingerprint(renamed), scenario_fingerprint(renamed_before));
}

TEST(PaperInput, UnknownWallTypeNamesTheOptionAndTheKnownTypes) {
  try {
    paper_input({"wall.type=4-C"});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), kWallYaml);
    EXPECT_GT(e.line(), 0);
    const std::string m = e.message();
    EXPECT_NE(m.find("unknown wall type `4-C`"), std::string::npos) << m;
    EXPECT_NE(m.find("`2-A`"), std::string::npos) << m;
    EXPECT_NE(m.find("--set wall.type=4-C"), std::string::npos) << m;
  }
}

TEST(PaperInput, BadLayupFilesArePositioned) {
  TempDir dir;
  dir.write("typeX.yaml", "layup:\n  type: X\n  layers:\n"
                          "    - {name: a, material: gr_ep, fraction: 1/2, ply_angle: 0}\n"
                          "    - {name: b, material: gr_ep, fraction: 1/2, ply_angle: 45}\n");
  dir.write("typeY.yaml", "layup:\n  type: Y\n  layers:\n"
                          "    - {name: a, material: gr_ep, fraction: 1/2, ply_angle: 0}\n"
                          "    - {name: b, material: gr_ep, fraction: 0.4, ply_angle: 90}\n");
  dir.write("typeZ.yaml", "layup:\n  type: Z\n  layers:\n"
                          "    - {name: a, material: unobtainium, fraction: 1}\n");
  const std::string layups = "wall.layups=" + dir.path.string();
  auto error_of = [&](const std::string& type) {
    try {
      paper_input({layups, "wall.type=" + type});
    } catch (const InputError& e) {
      return e;
    }
    ADD_FAILURE() << "no error for type " << type;
    return InputError("", 0, 0, "");
  };
  const InputError angle = error_of("X");
  EXPECT_EQ(angle.file(), (dir.path / "typeX.yaml").string());
  EXPECT_EQ(angle.line(), 5);  // the 45° ply, at its value
  EXPECT_GT(angle.column(), 50);
  EXPECT_NE(angle.message().find("ply angle of 0"), std::string::npos) << angle.message();
  const InputError sum = error_of("Y");
  EXPECT_EQ(sum.line(), 4);  // at `layers`
  EXPECT_NE(sum.message().find("add up to 0.9"), std::string::npos) << sum.message();
  const InputError mat = error_of("Z");
  EXPECT_EQ(mat.line(), 4);
  EXPECT_NE(mat.message().find("unknown material `unobtainium`"), std::string::npos) << mat.message();
}

TEST(PaperInput, AnOverridePathThatDoesNotExist) {
  EXPECT_THROW(paper_input({"walls.type=1"}), InputError);       // no `walls`
  EXPECT_THROW(paper_input({"wall.colour=red"}), InputError);    // unknown key of `wall`
  EXPECT_THROW(paper_input({"resolution=medium"}), InputError);  // unknown preset
  EXPECT_THROW(paper_input({"wall.bond=glued"}), InputError);
}

namespace {

int run_whipple(const std::string& args, std::string& err) {
  TempDir tmp;
  const fs::path log = tmp.path / "stderr.txt";
  const std::string cmd = std::string(WHIPPLE_BINARY) + " " + args + " 2> " + log.string();
  const int raw = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream s;
  s << in.rdbuf();
  err = s.str();
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

using whipple::test_support::slurp;

}  // namespace

TEST(PaperCli, BadInputExitsTwoAndWritesNothing) {
  TempDir tmp;
  const fs::path out = tmp.path / "out";
  std::string err;
  EXPECT_EQ(run_whipple("simulate " + kWallYaml + " --set wall.type=7 --out " + out.string(), err), 2);
  EXPECT_NE(err.find("wall.yaml:"), std::string::npos) << err;
  EXPECT_NE(err.find("unknown wall type `7`"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(run_whipple("simulate " + kWallYaml + " --set wall.thicknes=8mm --out " + out.string(), err), 2);
  EXPECT_NE(err.find("wall.thicknes"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(PaperCli, ResultCarriesTheWallKeys) {
  // Coarse, stopped at 0.5 µs (before the debris reaches the wall): the keys of
  // the result.json contract are there, Ê is still zero and the wall is NP.
  TempDir tmp;
  const fs::path out = tmp.path / "out";
  std::string err;
  ASSERT_EQ(run_whipple("simulate " + kWallYaml + " --set resolution=coarse --set time.end=0.5us --threads 1 "
                        "--quiet --out " + out.string(), err), 0) << err;
  const std::string json = slurp(out / "result.json");
  for (const char* key : {"\"outcome\": \"NP\"", "\"e_max_J_per_m2\": 0", "\"e_max_x_m\"", "\"fluence_profile\"",
                          "\"bin_width_m\": 0.001", "\"flux_history\"", "\"power_W_per_m\"", "\"paper\"",
                          "\"projectile_side_m\": 0.0019873929405579394"})
    EXPECT_NE(json.find(key), std::string::npos) << key;
  EXPECT_NE(json.find("\"end_reason\": \"end_time\""), std::string::npos);  // a fixed end
  // An auto end whose verdict has not settled by the hard limit says so.
  ASSERT_EQ(run_whipple("simulate " + kWallYaml + " --set resolution=coarse --set time.limit=0.5us --threads 1 "
                        "--quiet --out " + out.string(), err), 0) << err;
  const std::string limited = slurp(out / "result.json");
  EXPECT_NE(limited.find("\"end_reason\": \"hard_limit\""), std::string::npos);
  EXPECT_NE(limited.find("\"run_end\""), std::string::npos);
  EXPECT_NE(limited.find("\"time_step_history\""), std::string::npos);
  // Debris only: no wall, so no outcome.
  ASSERT_EQ(run_whipple("simulate " + kWallYaml + " --set resolution=coarse --set wall.type=none --set time.end=0.5us "
                        "--threads 1 --quiet --out " + out.string(), err), 0) << err;
  const std::string json2 = slurp(out / "result.json");
  EXPECT_EQ(json2.find("\"outcome\""), std::string::npos);
  EXPECT_NE(json2.find("\"wall_type\": \"none\""), std::string::npos);
}

namespace {

// 1-based line of the first line of templates/paper/wall.yaml that contains `text`.
int template_line_of(const std::string& text) {
  std::ifstream in(kWallYaml);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n)
    if (line.find(text) != std::string::npos) return n;
  ADD_FAILURE() << "no `" << text << "` in " << kWallYaml;
  return 0;
}

}  // namespace

TEST(PaperInput, AdaptivityKeysReachTheSettings) {
  const auto defaults = paper_input();
  EXPECT_TRUE(defaults.adaptivity);  // on by default for the paper configuration (docs/adaptivity.md)
  EXPECT_EQ(defaults.adaptivity_settings.interval, 10);  // section 2.5, step 5: every 10 steps
  const auto in = paper_input({"adaptivity.interval=20", "adaptivity.generation_stretch=2.5",
                               "adaptivity.merge_distance=0.2", "adaptivity.max_particles=50000",
                               "adaptivity.merger=false", "adaptivity.h_over_dx=1.3",
                               "adaptivity.min_mass_fraction=0.01"});
  const auto& s = in.adaptivity_settings;
  EXPECT_EQ(s.interval, 20);
  EXPECT_DOUBLE_EQ(s.generation_stretch, 2.5);
  EXPECT_DOUBLE_EQ(s.merge_distance, 0.2);
  EXPECT_EQ(s.max_particles, 50000u);
  EXPECT_FALSE(s.merger);
  EXPECT_TRUE(s.generation);
  EXPECT_DOUBLE_EQ(s.h_over_dx, 1.3);
  EXPECT_DOUBLE_EQ(s.min_mass_fraction, 0.01);
  // The template's floor is the default: a tenth of the lightest particle
  // default runs make (docs/adaptivity.md "The mass floor").
  EXPECT_DOUBLE_EQ(defaults.adaptivity_settings.min_mass_fraction, 1e-3);
  EXPECT_FALSE(paper_input({"adaptivity.enabled=false"}).adaptivity);
  EXPECT_FALSE(paper_input({"adaptivity=false"}).adaptivity);  // the scalar form replaces the mapping
}

TEST(PaperInput, AdaptivityThresholdsThatCannotWorkArePositioned) {
  struct Case {
    std::string set, key, fragment;
  };
  const std::vector<Case> cases = {
      // A merge distance above half the generation length merges every new particle back.
      {"adaptivity.merge_distance=1.5", "merge_distance:", "below half of `generation_stretch`"},
      {"adaptivity.generation_stretch=1.2", "generation_stretch:", "must exceed sqrt(2)"},
      {"adaptivity.interval=0", "interval:", "`interval` must be a positive number of steps"},
      {"adaptivity.interval=-3", "interval:", "`interval` must be a positive number of steps"},
      {"adaptivity.max_particles=-5", "max_particles:", "`max_particles` must be a positive"},
      {"adaptivity.h_over_dx=3", "h_over_dx: 0", "`h_over_dx` must be 0"},
      {"adaptivity.min_mass_fraction=0.5", "min_mass_fraction:", "must lie in [0, 0.1]"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.set);
    try {
      paper_input({c.set});
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), kWallYaml);
      EXPECT_EQ(e.line(), template_line_of(c.key));  // where the value that --set replaced stands
      EXPECT_NE(e.message().find(c.fragment), std::string::npos) << e.message();
      EXPECT_NE(e.message().find("--set " + c.set), std::string::npos) << e.message();
    }
  }
}

TEST(PaperCli, BadAdaptivityExitsTwoAndWritesNothing) {
  TempDir tmp;
  const fs::path out = tmp.path / "out";
  std::string err;
  EXPECT_EQ(run_whipple("simulate " + kWallYaml + " --set adaptivity.merge_distance=1.2 --out " + out.string(), err),
            2);
  EXPECT_NE(err.find("wall.yaml:" + std::to_string(template_line_of("merge_distance:")) + ":"), std::string::npos)
      << err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(PaperInput, EndAndSensorKeysReachTheSettings) {
  const auto d = paper_input();
  EXPECT_EQ(d.params.sensor_deposit, FluxDeposit::Kernel);  // the SPH estimate of the fluence
  EXPECT_DOUBLE_EQ(d.params.sensor_averaging, 40e-3);  // the narrowest window that converged (docs/walls.md)
  EXPECT_DOUBLE_EQ(d.params.run_end.settle_fraction, 0.5);
  EXPECT_DOUBLE_EQ(d.params.run_end.quiet_time, 30e-6);  // a plate's runaway 21 µs after a 10 µs calm (docs/walls.md)
  EXPECT_TRUE(d.params.run_end.stop_on_perforation);
  EXPECT_FALSE(d.params.run_end.settle_cracked_through);  // a wall cut through goes on (docs/walls.md)
  const auto in = paper_input({"sensor.deposit=particle", "sensor.averaging_width=16mm", "time.limit=300us",
                               "time.quiet_time=5us", "time.stop_on_perforation=false", "time.zone_half_width=30mm",
                               "time.settle_cracked_through=true"});
  const auto& p = in.params;
  EXPECT_EQ(p.sensor_deposit, FluxDeposit::Particle);
  EXPECT_DOUBLE_EQ(p.sensor_averaging, 16e-3);
  EXPECT_DOUBLE_EQ(p.end_limit, 300e-6);
  EXPECT_DOUBLE_EQ(p.run_end.quiet_time, 5e-6);
  EXPECT_FALSE(p.run_end.stop_on_perforation);
  EXPECT_TRUE(p.run_end.settle_cracked_through);
  EXPECT_DOUBLE_EQ(p.run_end.zone_half_width, 30e-3);
  const PaperSetup s = build_paper_setup(p);
  EXPECT_DOUBLE_EQ(s.end_time, 300e-6);  // the hard limit given
  EXPECT_DOUBLE_EQ(s.sensor.averaging_width, 16e-3);
}

TEST(PaperInput, ValuesOutsideTheModelAreRefusedAtTheirPosition) {
  auto refused = [](const std::vector<std::string>& set, const std::string& key, const std::string& words) {
    try {
      whipple::study::load_scenario(kWallYaml, set);
      ADD_FAILURE() << set[0] << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), template_line_of(key)) << e.formatted();
      EXPECT_NE(e.message().find(words), std::string::npos) << e.formatted();
    }
  };
  refused({"velocity=1e9km/s"}, "velocity:", "hold up to 20 km/s");
  // 0.11 g/cm of aluminium is a square of 1.99 mm.
  refused({"standoff=1.5mm"}, "standoff:", "shorter than the projectile (1.99 mm)");
  // 0.01 mm everywhere: 400 mm × 16 mm of wall alone is 64 million particles.
  refused({"resolution={base: fine, debris_spacing: 0.01 mm, wall_spacing: 0.01 mm, max_wall_spacing: 0.01 mm}"},
          "resolution:", "million particles");
  EXPECT_NO_THROW(whipple::study::load_scenario(kWallYaml, {"velocity=15km/s", "standoff=2mm"}));
}
