#pragma once
// The VTK time series of a run, for ParaView: one XML UnstructuredGrid file
// per frame (frames/frame_NNNNN.vtu, one VTK_VERTEX cell per particle, raw
// binary appended data) and particles.pvd, the collection that lists every
// frame with its simulated time. Frames are written at a fixed interval of
// simulated time, plus the first and the last state; particles.pvd is
// rewritten after every frame, so a run that stops early still has an index
// of what it wrote.
#include <filesystem>
#include <string>
#include <vector>

#include "solver/simulation.h"

namespace whipple::solver::output {

class VtkWriter : public StepObserver {
 public:
  // `interval` in seconds of simulated time; <= 0 writes only the first and
  // the last state.
  VtkWriter(std::filesystem::path directory, double interval);

  void on_start(const Simulation& sim) override;
  void on_step(const Simulation& sim) override;
  void on_end(const Simulation& sim) override;
  // The frames written before the checkpoint stay; numbering continues.
  std::string checkpoint_name() const override { return "vtk_writer"; }
  void checkpoint(checkpoint::Archive& a) override;

  // Writes the current state as the next frame and updates particles.pvd.
  void write_frame(const Simulation& sim);

  const std::vector<double>& frame_times() const { return times_; }
  std::filesystem::path pvd_path() const { return directory_ / "particles.pvd"; }
  static std::string frame_name(std::size_t index);  // "frames/frame_00012.vtu"

 private:
  void write_pvd() const;

  std::filesystem::path directory_;
  double interval_;
  double next_time_ = 0;
  std::vector<double> times_;
};

// The von Mises stress sqrt(3 J2) of the total stress σ = s − Pδ from a
// particle's stored stress s (with s_zz). J2 is taken of the deviator of s,
// which is that of σ: for a metal s is already the deviator, for a lamina
// the stored stress is σ + Pδ (docs/materials.md) and carries a trace.
double von_mises_stress(double sxx, double syy, double szz, double sxy);

// Writes one particle state as a .vtu file (atomically: temporary + rename).
// Point data: density, pressure, velocity (vector), von_mises
// (von_mises_stress), stress (total, six components), plastic_strain,
// damage, temperature, mass, smoothing_length, body, material, layer,
// flags, id.
void write_vtu(const std::filesystem::path& file, const ParticleSet& ps, double time);

}  // namespace whipple::solver::output
