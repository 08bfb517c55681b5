#include "solver/sensors/run_end.h"

#include <cmath>
#include <stdexcept>

#include "solver/checkpoint/archive.h"

namespace whipple::solver {

namespace {
// `elapsed` ≥ `wanted`, forgiving the rounding of sums of steps.
bool lasted(double elapsed, double wanted) { return elapsed >= wanted * (1 - 1e-9); }
}  // namespace

RunEndMonitor::RunEndMonitor(RunEndSettings settings, WallGeometry wall, FluxSensorSettings line,
                             std::shared_ptr<const DebrisFluxSensor> sensor,
                             std::shared_ptr<const OutcomeMonitor> outcome)
    : settings_(settings), wall_(wall), line_(line), sensor_(std::move(sensor)), outcome_(std::move(outcome)) {
  if (!sensor_) throw std::invalid_argument("run end: the criterion needs the flux sensor");
  if (!(settings_.check_interval > 0) || !(settings_.quiet_time >= 0) || !(settings_.zone_half_width > 0) ||
      !(settings_.settle_fraction > 0 && settings_.settle_fraction < 1) || !(settings_.failure_growth >= 0) ||
      !(settings_.flux_fraction > 0 && settings_.flux_fraction < 1) || !(settings_.perforation_hold >= 0))
    throw std::invalid_argument("run end: check interval and zone must be positive, fractions in (0, 1)");
}

RunEndMonitor::Sample RunEndMonitor::measure(const Simulation& sim) const {
  const ParticleSet& ps = sim.particles();
  const Model& model = sim.model();
  Sample s;
  s.t = sim.time();
  const double depth = wall_.y_top - wall_.y_rear;
  // The wall's mean velocity first (its drift as a free body).
  double m = 0, px = 0, py = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (model.bodies[ps.body[i]].role != BodyRole::Wall) continue;
    m += ps.mass[i]; px += ps.mass[i] * ps.vx[i]; py += ps.mass[i] * ps.vy[i];
  }
  const double ux = m > 0 ? px / m : 0, uy = m > 0 ? py / m : 0;
  const double horizon = sim.settings().end_time - sim.time();
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const bool wall = model.bodies[ps.body[i]].role == BodyRole::Wall;
    if (!wall) {
      const double above = ps.y[i] - line_.y_line;
      const bool coming = above > 0 && ps.vy[i] < 0 && above <= -ps.vy[i] * horizon;
      if (coming && ps.x[i] >= line_.x0 && ps.x[i] <= line_.x1)
        s.pending += 0.5 * ps.mass[i] * (ps.vx[i] * ps.vx[i] + ps.vy[i] * ps.vy[i]);
      continue;
    }
    if (is_loose(ps, model, i)) {
      ++s.loose;
      if (std::abs(ps.x0[i] - wall_.x_impact) <= settings_.zone_half_width && depth > 0) {
        s.depth = std::max(s.depth, (wall_.y_top - ps.y0[i]) / depth);
        // Its centre began in the rear row: half a spacing from the face.
        if (!s.through && ps.y0[i] - wall_.y_rear <= reference_spacing(ps, model, i, wall_.rings)) s.through = true;
      }
      continue;
    }
    const bool in_zone = std::abs(ps.x[i] - wall_.x_impact) <= settings_.zone_half_width &&
                         ps.y[i] <= wall_.y_top + depth && ps.y[i] >= wall_.y_rear - depth;
    if (!in_zone) continue;
    const double dx = ps.vx[i] - ux, dy = ps.vy[i] - uy;
    s.zone_energy += 0.5 * ps.mass[i] * (dx * dx + dy * dy);
  }
  return s;
}

void RunEndMonitor::decide(const Sample& s) {
  const double crossed = sensor_->energy_crossed() + sensor_->energy_outside();
  const bool arrived = sensor_->crossings() > 0;
  const bool flux_passed = arrived && s.pending <= settings_.flux_fraction * crossed;
  if (s.zone_energy > peak_) { peak_ = s.zone_energy; peak_time_ = s.t; }

  if (!outcome_) {  // debris only: the flux alone decides
    if (flux_passed) reason_ = "flux_passed";
    return;
  }
  if (settings_.stop_on_perforation && outcome_->outcome() == Outcome::P && flux_passed &&
      lasted(s.t - outcome_->outcome_time(), settings_.perforation_hold)) {
    reason_ = "perforated";
    return;
  }
  // The damage is compared with what it was when the calm began.
  const bool failing = calm_since_ >= 0 &&
                       (s.depth > calm_depth_ ||
                        s.loose > calm_loose_ + settings_.failure_growth * static_cast<double>(calm_loose_));
  const bool cracked_through = s.through && !settings_.settle_cracked_through;
  const bool calm = flux_passed && !failing && !cracked_through && peak_ > 0 &&
                    s.zone_energy <= settings_.settle_fraction * peak_;
  if (!calm) { calm_since_ = -1; return; }
  if (calm_since_ < 0) { calm_since_ = s.t; calm_loose_ = s.loose; calm_depth_ = s.depth; }
  if (lasted(s.t - calm_since_, settings_.quiet_time)) reason_ = "settled";
}

void RunEndMonitor::on_step(const Simulation& sim) {
  if (!reason_.empty()) return;
  if (sim.time() >= sim.settings().end_time * (1 - 1e-12)) {  // the verdict never settled
    reason_ = "hard_limit";
    return;
  }
  if (sim.time() < next_) return;
  next_ = sim.time() + settings_.check_interval;
  observe(measure(sim));
}

void RunEndMonitor::observe(const Sample& s) {
  if (!reason_.empty()) return;
  history_.push_back(s);
  decide(s);
}

void RunEndMonitor::write_json(output::JsonWriter& w) const {
  w.key("run_end");
  w.begin_object();
  w.field("reason", reason_.empty() ? std::string("not_ended") : reason_);
  w.field("check_interval_s", settings_.check_interval);
  w.field("zone_half_width_m", settings_.zone_half_width);
  w.field("settle_fraction", settings_.settle_fraction);
  w.field("failure_growth", settings_.failure_growth);
  w.field("quiet_time_s", settings_.quiet_time);
  w.field("flux_fraction", settings_.flux_fraction);
  w.field("stop_on_perforation", settings_.stop_on_perforation);
  w.field("perforation_hold_s", settings_.perforation_hold);
  w.field("settle_cracked_through", settings_.settle_cracked_through);
  w.field("peak_zone_energy_J_per_m", peak_);
  w.field("peak_time_s", peak_time_);
  w.field("calm_since_s", calm_since_);
  std::vector<double> t, e, p, l, d, c;
  for (const auto& s : history_) {
    t.push_back(s.t); e.push_back(s.zone_energy); p.push_back(s.pending);
    l.push_back(static_cast<double>(s.loose)); d.push_back(s.depth); c.push_back(s.through ? 1 : 0);
  }
  w.key("history");
  w.begin_object();
  w.field("t_s", t);
  w.field("zone_energy_J_per_m", e);
  w.field("pending_debris_J_per_m", p);
  w.field("loose_wall_particles", l);
  w.field("damage_depth", d);
  w.field("cracked_through", c);
  w.end_object();
  w.end_object();
}

void RunEndMonitor::checkpoint(checkpoint::Archive& a) {
  a.io(history_);
  a.io(next_);
  a.io(peak_);
  a.io(peak_time_);
  a.io(calm_since_);
  a.io(calm_loose_);
  a.io(calm_depth_);
  a.io(reason_);
}

}  // namespace whipple::solver
