#include "solver/output/run_summary.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <system_error>
#include <unistd.h>

#include "solver/checkpoint/archive.h"

namespace whipple::solver::output {

void RunRecorder::on_start(const Simulation& sim) {
  started_ = true;
  ended_ = false;
  initial_particles_ = sim.particles().size();
  particle_steps_ = 0;
  start_ = std::chrono::steady_clock::now();
}

void RunRecorder::on_resume(const Simulation&) {
  started_ = true;
  ended_ = false;
  start_ = std::chrono::steady_clock::now();
}

void RunRecorder::checkpoint(checkpoint::Archive& a) {
  a.io(initial_particles_);
  a.io(particle_steps_);
  double seconds = wall_seconds();
  a.io(seconds);
  if (a.loading()) earlier_seconds_ = seconds;
}

void RunRecorder::on_step(const Simulation& sim) { particle_steps_ += sim.particles().size(); }

void RunRecorder::on_end(const Simulation&) {
  ended_ = true;
  end_ = std::chrono::steady_clock::now();
}

double RunRecorder::wall_seconds() const {
  if (!started_) return 0.0;
  const auto stop = ended_ ? end_ : std::chrono::steady_clock::now();
  return earlier_seconds_ + std::chrono::duration<double>(stop - start_).count();
}

std::string version_string() {
  return std::string(WHIPPLE_VERSION) + " (git " + git_version() + ")";
}

void write_run_summary(std::ostream& out, const Simulation& sim, const RunRecorder& recorder,
                       const RunInfo& info, const std::vector<const SummaryContributor*>& contributors) {
  const ConservationTotals& ini = sim.initial_totals();
  const ConservationTotals now = sim.totals();
  const ConservationTotals& gone = sim.removed();

  ParticleCounts counts;
  counts.initial = recorder.started() ? recorder.initial_particles() : sim.particles().size();
  counts.final = sim.particles().size();
  for (const auto* c : contributors) c->add_particle_counts(counts);
  // Particles only leave through the domain box, merger, or enter by
  // generation, so the count balance gives the number removed.
  const std::int64_t removed = static_cast<std::int64_t>(counts.initial + counts.generated) -
                               static_cast<std::int64_t>(counts.merged + counts.final);
  counts.removed = removed > 0 ? static_cast<std::uint64_t>(removed) : 0;

  // What left the domain is still in the balance: final = inside + removed.
  const double mass_final = now.mass + gone.mass;
  const double px_final = now.momentum_x + gone.momentum_x;
  const double py_final = now.momentum_y + gone.momentum_y;
  const double e_initial = ini.total_energy();
  const double e_final = now.total_energy() + gone.total_energy();
  const double e_scale = std::abs(e_initial) > 0 ? std::abs(e_initial) : std::abs(e_final);
  const double e_error = e_scale > 0 ? (e_final - e_initial) / e_scale : 0.0;

  const double wall = recorder.wall_seconds();
  const double updates = static_cast<double>(recorder.particle_steps());

  JsonWriter w(out);
  w.begin_object();
  w.field("whipple_version", version_string());
  w.field("scenario", info.scenario);
  w.field("status", info.status);
  w.field("message", info.message);
  w.field("steps", sim.step_count());
  w.field("end_time_s", sim.time());
  w.field("requested_end_time_s", sim.settings().end_time);
  w.field("end_reason", sim.end_reason());
  w.field("wall_seconds", wall);

  // Names of the material indices the VTK frames carry (the reports colour
  // debris-cloud pictures by them).
  w.key("materials");
  w.begin_array(true);
  for (const auto& m : sim.model().materials) w.value(m.name);
  w.end_array();
  // Roles of the body indices, so a reader of the frames can tell the debris
  // (projectile, shield) from the wall.
  w.key("body_roles");
  w.begin_array(true);
  for (const auto& b : sim.model().bodies) {
    switch (b.role) {
      case BodyRole::Projectile: w.value("projectile"); break;
      case BodyRole::Shield: w.value("shield"); break;
      case BodyRole::Wall: w.value("wall"); break;
      default: w.value("other"); break;
    }
  }
  w.end_array();

  w.key("particles");
  w.begin_object();
  w.field("initial", counts.initial);
  w.field("final", counts.final);
  w.field("generated", counts.generated);
  w.field("merged", counts.merged);
  w.field("removed", counts.removed);
  w.end_object();

  w.key("conservation");
  w.begin_object();
  w.field("mass_initial", ini.mass);
  w.field("mass_final", mass_final);
  w.field("momentum_x_initial", ini.momentum_x);
  w.field("momentum_x_final", px_final);
  w.field("momentum_y_initial", ini.momentum_y);
  w.field("momentum_y_final", py_final);
  w.field("energy_initial", e_initial);
  w.field("energy_final", e_final);
  w.field("energy_relative_error", e_error);
  w.field("kinetic_energy_final", now.kinetic);
  w.field("internal_energy_final", now.internal);
  w.end_object();

  // The part of the final balance that left through the domain box.
  w.key("left_domain");
  w.begin_object();
  w.field("mass", gone.mass);
  w.field("momentum_x", gone.momentum_x);
  w.field("momentum_y", gone.momentum_y);
  w.field("energy", gone.total_energy());
  w.end_object();

  const SimulationTimings& t = sim.timings();
  w.key("performance");
  w.begin_object();
  w.field("particle_updates_per_second", wall > 0 ? updates / wall : 0.0);
  w.field("pair_interactions", sim.pair_interactions());
  w.field("particle_updates", recorder.particle_steps());
  w.key("seconds");
  w.begin_object();
  for (const auto& phase : SimulationTimings::kPhases) w.field(phase.name, t.*phase.seconds);
  w.end_object();
  w.end_object();

  for (const auto* c : contributors) c->write_json(w);
  w.end_object();
}

void write_file_atomically(const std::filesystem::path& file, const std::string& content) {
  std::string tmp_name = file.filename().string();
  tmp_name.insert(0, 1, '.');
  tmp_name += ".tmp" + std::to_string(::getpid());
  const std::filesystem::path tmp = file.parent_path() / tmp_name;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
    out << content;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    std::filesystem::remove(tmp);
    throw std::runtime_error("cannot rename " + tmp.string() + " to " + file.string() + ": " + ec.message());
  }
}

void write_run_summary_file(const std::filesystem::path& file, const Simulation& sim,
                            const RunRecorder& recorder, const RunInfo& info,
                            const std::vector<const SummaryContributor*>& contributors) {
  std::ostringstream text;
  write_run_summary(text, sim, recorder, info, contributors);
  write_file_atomically(file, text.str());
}

}  // namespace whipple::solver::output
