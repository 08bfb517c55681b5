#include "study/input/whipple_io.h"

#include <algorithm>
#include <memory>

#include "solver/adaptivity/adaptivity_summary.h"
#include "solver/adaptivity/particle_adaptivity.h"
#include "solver/cases/whipple_setup.h"
#include "study/input/materials_io.h"
#include "study/input/paper_io.h"

namespace whipple::study {

namespace k = units::kinds;

namespace {

solver::WhippleResolution read_whipple_resolution(const YamlDocument& doc, const YAML::Node& node) {
  const std::vector<std::string> names = solver::whipple_resolution_names();
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "`" : ", `") + n + "`";
  const std::string name = read_string(doc, node, "a resolution preset (" + list + ")");
  if (std::find(names.begin(), names.end(), name) == names.end())
    doc.fail(node, "unknown resolution `" + name + "`" + did_you_mean(name, names) + "; expected " + list);
  return solver::whipple_resolution(name);
}

}  // namespace

LoadedScenario read_whipple_scenario(const YamlDocument& doc, const YAML::Node& main) {
  MapReader r(doc, main, "`whipple`");
  r.allow("name");
  MaterialLibrary library = read_scenario_materials(doc, r);
  std::vector<int> used(library.materials.size(), -1);
  solver::WhippleParams p;
  auto material = [&](MapReader& m, const char* fallback) {
    return use_material(doc, m.has("material") ? m.get("material") : YAML::Node(fallback), library, p.materials,
                        used);
  };
  {
    MapReader pr(doc, r.require("projectile"), "`projectile`");
    p.projectile_diameter = pr.positive("diameter", k::length);
    p.velocity = pr.positive("velocity", k::speed);
    p.projectile_material = material(pr, "aluminium");
    pr.finish();
  }
  {
    MapReader b(doc, r.require("bumper"), "`bumper`");
    p.bumper_thickness = b.positive("thickness", k::length);
    p.bumper_radius = b.positive("radius", k::length, 0.0);
    p.bumper_material = material(b, "aluminium");
    b.finish();
  }
  p.standoff = r.positive("standoff", k::length);
  if (p.standoff < p.projectile_diameter)
    r.fail(r.get("standoff"), "the standoff is shorter than the projectile's diameter: the debris cloud could not form");
  {
    MapReader w(doc, r.require("wall"), "`wall`");
    p.wall_thickness = w.positive("thickness", k::length);
    p.wall_radius = w.positive("radius", k::length, 0.0);
    p.wall_reference_yield = w.positive("reference_yield", k::pressure, 0.0);
    p.wall_material = material(w, "aluminium");
    w.finish();
  }
  if (r.has("resolution")) p.resolution = read_whipple_resolution(doc, r.get("resolution"));
  p.sleep_wall = r.boolean("sleep_wall", true);

  // `time:` and `outcome:` as in the paper kind; the wall's response time
  // per thickness is longer for a thin metal wall (docs/whipple.md).
  PaperInput in;
  in.params.wall_time_per_thickness = p.wall_time_per_thickness;
  in.check_every = 1e-6;
  // A wall cracked through may settle: the kind's measured results
  // (docs/whipple.md) are with that rule; the paper kind's rule that it may
  // not was measured on laminate and hybrid walls (docs/walls.md "End time").
  in.params.run_end.settle_cracked_through = true;
  in.params.run_end.quiet_time = 10e-6;  // and its calm lasts 10 µs, as then
  if (r.has("time")) read_time(doc, r.get("time"), in.params, in);
  if (r.has("outcome")) read_outcome(doc, r.get("outcome"), in.params, in);
  // Generation and merger, off unless asked for: the kind's measured
  // results (docs/whipple.md) are without them.
  in.adaptivity = false;
  if (r.has("adaptivity")) read_adaptivity(doc, r.get("adaptivity"), in);
  if (r.has("artificial_stress")) read_artificial_stress(doc, r.get("artificial_stress"), p.artificial_stress);
  p.end_time = in.params.end_time;
  p.end_limit = in.params.end_limit;
  p.limit_factor = in.params.limit_factor;
  p.arrival_factor = in.params.arrival_factor;
  p.wall_time_per_thickness = in.params.wall_time_per_thickness;
  p.run_end = in.params.run_end;
  p.courant = in.params.courant;
  p.outcome = in.params.outcome;
  r.finish();

  solver::WhippleSetup setup;
  try {
    setup = solver::build_whipple_setup(p);
  } catch (const std::invalid_argument& e) {
    doc.fail(main, e.what());
  }
  LoadedScenario out;
  out.file = doc.file();
  out.kind = "whipple";
  out.position = doc.position(main);
  out.spec = setup.impact.scenario;
  MapReader names(doc, main, "`whipple`");
  if (names.has("name")) out.spec.name = names.string("name");
  out.output_every = in.output_every > 0 ? in.output_every : setup.impact.reference_time / 10;
  out.named.emplace_back("projectile", doc.position(main["projectile"]["diameter"]));
  out.named.emplace_back("bumper", doc.position(main["bumper"]["thickness"]));
  out.named.emplace_back("wall", doc.position(main["wall"]["thickness"]));
  const double check_every = in.check_every, step_every = in.step_history_every;
  const bool adapt = in.adaptivity;
  const solver::AdaptivitySettings adapt_settings = in.adaptivity_settings;
  out.extras.push_back([setup, p, check_every, step_every, adapt, adapt_settings](solver::Simulation& sim,
                                                                                  RunExtras& ex) {
    auto waker = attach_impact_observers(setup.impact, check_every, step_every, sim, ex);
    if (adapt) {
      auto a = std::make_shared<solver::ParticleAdaptivity>(adapt_settings);
      ex.adapter = a;
      ex.contributors.push_back(std::make_shared<solver::AdaptivitySummary>(*a));
    }
    ex.contributors.push_back(std::make_shared<solver::WhippleSummary>(setup, p, waker));
  });
  return out;
}

}  // namespace whipple::study
