#include "solver/sensors/time_step_history.h"

#include <stdexcept>

#include "solver/checkpoint/archive.h"

namespace whipple::solver {

TimeStepHistory::TimeStepHistory(double interval) : interval_(interval) {
  if (!(interval > 0)) throw std::invalid_argument("time-step history: interval must be positive");
}

void TimeStepHistory::on_step(const Simulation& sim) {
  // A collapse is caught when it happens, with the particle behind it, not
  // at the next interval (which a collapsed step may never reach).
  const bool collapse = !samples_.empty() && sim.last_time_step() < kCollapseFactor * samples_.back().dt;
  if (sim.time() >= next_ || collapse) sample(sim);
}

void TimeStepHistory::sample(const Simulation& sim) {
  next_ = sim.time() + interval_;
  const ParticleSet& ps = sim.particles();
  if (ps.size() == 0) return;
  const TimeStepLimiter l = sim.time_step_limiter();
  Sample s;
  s.t = sim.time();
  s.dt = l.dt;
  s.step = sim.step_count();
  s.id = ps.id[l.index];
  s.body = sim.model().bodies[ps.body[l.index]].name;
  s.material = sim.model().materials[ps.material[l.index]].name;
  s.h = ps.h[l.index];
  s.signal_speed = l.signal_speed;
  s.speed = l.speed;
  s.rho = ps.rho[l.index];
  s.pressure = ps.p[l.index];
  s.flags = ps.flags[l.index];
  samples_.push_back(std::move(s));
}

void TimeStepHistory::write_json(output::JsonWriter& w) const {
  w.key("time_step_history");
  w.begin_object();
  w.field("interval_s", interval_);
  std::vector<double> t, dt, step, id, h, c, u, rho, p, flags;
  for (const auto& s : samples_) {
    t.push_back(s.t); dt.push_back(s.dt); step.push_back(static_cast<double>(s.step));
    id.push_back(static_cast<double>(s.id)); h.push_back(s.h); c.push_back(s.signal_speed);
    u.push_back(s.speed); rho.push_back(s.rho); p.push_back(s.pressure); flags.push_back(static_cast<double>(s.flags));
  }
  w.field("t_s", t);
  w.field("dt_s", dt);
  w.field("step", step);
  w.field("particle_id", id);
  w.key("body");
  w.begin_array(true);
  for (const auto& s : samples_) w.value(s.body);
  w.end_array();
  w.key("material");
  w.begin_array(true);
  for (const auto& s : samples_) w.value(s.material);
  w.end_array();
  w.field("h_m", h);
  w.field("signal_speed_m_per_s", c);
  w.field("speed_m_per_s", u);
  w.field("density_kg_per_m3", rho);
  w.field("pressure_Pa", p);
  w.field("flags", flags);
  w.end_object();
}

void TimeStepHistory::checkpoint(checkpoint::Archive& a) {
  a.io(next_);
  a.io_each(samples_, [&](Sample& s) {
    a.io(s.t);
    a.io(s.dt);
    a.io(s.step);
    a.io(s.id);
    a.io(s.body);
    a.io(s.material);
    a.io(s.h);
    a.io(s.signal_speed);
    a.io(s.speed);
    a.io(s.rho);
    a.io(s.pressure);
    a.io(s.flags);
  });
}

}  // namespace whipple::solver
