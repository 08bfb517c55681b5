#include "solver/adaptivity/adaptivity_summary.h"

namespace whipple::solver {

void AdaptivitySummary::add_particle_counts(output::ParticleCounts& counts) const {
  counts.generated += a_.generated_count();
  counts.merged += a_.merged_count();
}

void AdaptivitySummary::write_json(output::JsonWriter& w) const {
  const AdaptivitySettings& s = a_.settings();
  w.key("adaptivity");
  w.begin_object();
  w.field("interval_steps", s.interval);
  w.field("generation", s.generation);
  w.field("merger", s.merger);
  w.field("generation_stretch", s.generation_stretch);
  w.field("merge_distance", s.merge_distance);
  w.field("max_particles", static_cast<std::uint64_t>(s.max_particles));
  w.field("min_mass_fraction", s.min_mass_fraction);
  w.field("generated", a_.generated_count());
  w.field("merged", a_.merged_count());
  w.field("elements", static_cast<std::uint64_t>(a_.mesh().alive_count()));
  w.field("elements_dropped", a_.elements_dropped());
  w.field("elements_below_mass_floor", a_.elements_below_mass_floor());
  w.field("cap_reached", a_.cap_reached());
  w.end_object();
}

}  // namespace whipple::solver
