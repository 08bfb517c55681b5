#include "study/cli/progress.h"

#include "study/input/units.h"

#include <algorithm>
#include <cmath>
#include <unistd.h>
#include <utility>
#include <vector>

namespace whipple::study {

namespace {
double seconds_between(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}
// ", dt 9.9e-09 s": the last step, so a collapsing step shows in the log.
std::string step_text(const solver::Simulation& sim) {
  if (sim.step_count() == 0) return {};
  char buf[48];
  std::snprintf(buf, sizeof buf, ", dt %.2g s", sim.last_time_step());
  return buf;
}
}  // namespace

bool stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

std::string ProgressObserver::report(double time, double end_time, long steps, double wall, double time0,
                                     long steps0) {
  const double fraction = end_time > 0 ? std::min(1.0, time / end_time) : 0.0;
  std::string text = "t = " + format_sim_time(time) + " / " + format_sim_time(end_time);
  char buf[160];
  std::snprintf(buf, sizeof buf, " (%.0f%%), step %ld", 100 * fraction, steps);
  text += buf;
  if (wall > 0 && steps > steps0) {
    std::snprintf(buf, sizeof buf, ", %.0f steps/s", (steps - steps0) / wall);
    text += buf;
  }
  // Simulated time advances at a roughly steady rate once the step settles.
  const double done = end_time > time0 ? (std::min(time, end_time) - time0) / (end_time - time0) : 0.0;
  if (done > 0 && done < 1) text += ", ETA " + format_duration(wall * (1 - done) / done);
  return text;
}

std::string ProgressObserver::phase_text(const solver::SimulationTimings& a, const solver::SimulationTimings& b,
                                         double wall, double pairs_per_particle) {
  std::vector<std::pair<double, const char*>> phases;
  for (const auto& phase : solver::SimulationTimings::kPhases)
    phases.push_back({b.*phase.seconds - a.*phase.seconds, phase.name});
  const double timed = b.total() - a.total();
  const double total = std::max(wall, timed);
  if (!(total > 0)) return {};
  phases.push_back({total - timed, "other"});
  std::stable_sort(phases.begin(), phases.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  std::string text = ", since last:";
  bool first = true;
  for (const auto& [seconds, name] : phases) {
    const double percent = 100 * seconds / total;
    if (percent < 1) continue;
    char buf[48];
    std::snprintf(buf, sizeof buf, "%s %s %.0f%%", first ? "" : ",", name, percent);
    text += buf;
    first = false;
  }
  if (pairs_per_particle > 0) {
    char buf[48];
    std::snprintf(buf, sizeof buf, ", %.1f pairs/particle", pairs_per_particle);
    text += buf;
  }
  return text;
}

ProgressObserver::ProgressObserver(std::FILE* out, Mode mode, double min_interval_seconds)
    : out_(out), mode_(mode), min_interval_(min_interval_seconds) {}

void ProgressObserver::on_start(const solver::Simulation& sim) {
  start_ = last_print_ = std::chrono::steady_clock::now();
  timings_at_last_line_ = sim.timings();
  wall_at_last_line_ = 0;
  pairs_at_last_line_ = sim.pair_interactions();
  evaluations_at_last_line_ = sim.particle_evaluations();
  next_tenth_ = 1;
  time0_ = 0;
  steps0_ = 0;
  if (mode_ == Mode::Terminal) print(sim, true);
}

void ProgressObserver::on_resume(const solver::Simulation& sim) {
  on_start(sim);
  time0_ = sim.time();
  steps0_ = sim.step_count();
  const double end = sim.settings().end_time;
  while (end > 0 && next_tenth_ <= 10 && sim.time() >= end * next_tenth_ / 10.0) ++next_tenth_;
}

void ProgressObserver::print(const solver::Simulation& sim, bool force) {
  const auto now = std::chrono::steady_clock::now();
  const double end = sim.settings().end_time;
  const double wall = seconds_between(start_, now);
  if (mode_ == Mode::Terminal) {
    if (!force && seconds_between(last_print_, now) < min_interval_) return;
    // \x1b[K clears what a longer previous line left behind.
    std::fprintf(out_, "\r%s\x1b[K", (report(sim.time(), end, sim.step_count(), wall, time0_, steps0_) + step_text(sim)).c_str());
    line_open_ = true;
  } else {
    const std::uint64_t evaluations = sim.particle_evaluations() - evaluations_at_last_line_;
    const double pairs_per_particle =
        evaluations > 0 ? static_cast<double>(sim.pair_interactions() - pairs_at_last_line_) / evaluations : 0.0;
    std::fprintf(out_, "%s%s\n", (report(sim.time(), end, sim.step_count(), wall, time0_, steps0_) + step_text(sim)).c_str(),
                 phase_text(timings_at_last_line_, sim.timings(), wall - wall_at_last_line_, pairs_per_particle).c_str());
    timings_at_last_line_ = sim.timings();
    wall_at_last_line_ = wall;
    pairs_at_last_line_ = sim.pair_interactions();
    evaluations_at_last_line_ = sim.particle_evaluations();
  }
  std::fflush(out_);
  last_print_ = now;
}

void ProgressObserver::on_step(const solver::Simulation& sim) {
  if (mode_ == Mode::Terminal) {
    print(sim, false);
    return;
  }
  const double end = sim.settings().end_time;
  // A line per tenth of the run, and one a minute between them (a run that
  // slows down still shows that it lives, and where its time step went).
  const bool minute = seconds_between(last_print_, std::chrono::steady_clock::now()) >= 60.0;
  if (minute) { print(sim, true); return; }
  if (!(end > 0) || next_tenth_ > 10 || sim.time() < end * next_tenth_ / 10.0 * (1 - 1e-12)) return;
  while (next_tenth_ <= 10 && sim.time() >= end * next_tenth_ / 10.0 * (1 - 1e-12)) ++next_tenth_;
  print(sim, true);
}

void ProgressObserver::on_end(const solver::Simulation& sim) {
  if (mode_ == Mode::Terminal) print(sim, true);
  finish();
}

void ProgressObserver::finish() {
  if (line_open_) {
    std::fputc('\n', out_);
    std::fflush(out_);
    line_open_ = false;
  }
}

}  // namespace whipple::study
