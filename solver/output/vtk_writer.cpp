#include "solver/output/vtk_writer.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "solver/output/run_summary.h"
#include "solver/checkpoint/archive.h"

namespace whipple::solver::output {

namespace {

const char* byte_order() {
  return std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// One array of the appended block: its XML attributes and its bytes.
struct AppendedArray {
  std::string xml_attributes;  // type, Name, NumberOfComponents
  const void* data;
  std::uint64_t bytes;
};

}  // namespace

double von_mises_stress(double sxx, double syy, double szz, double sxy) {
  const double m = (sxx + syy + szz) / 3.0;  // zero for a metal's deviatoric s
  const double dxx = sxx - m, dyy = syy - m, dzz = szz - m;
  const double J2 = 0.5 * (dxx * dxx + dyy * dyy + dzz * dzz) + sxy * sxy;
  return std::sqrt(3.0 * J2);
}

void write_vtu(const std::filesystem::path& file, const ParticleSet& ps, double time) {
  const std::size_t n = ps.size();
  std::vector<double> points(3 * n), velocity(3 * n), von_mises(n), stress(6 * n);
  std::vector<std::int64_t> connectivity(n), offsets(n);
  std::vector<std::uint8_t> types(n, 1);  // VTK_VERTEX
  for (std::size_t i = 0; i < n; ++i) {
    points[3 * i] = ps.x[i];
    points[3 * i + 1] = ps.y[i];
    points[3 * i + 2] = 0.0;
    velocity[3 * i] = ps.vx[i];
    velocity[3 * i + 1] = ps.vy[i];
    velocity[3 * i + 2] = 0.0;
    von_mises[i] = von_mises_stress(ps.sxx[i], ps.syy[i], ps.szz[i], ps.sxy[i]);
    // Total Cauchy stress σ = s − P δ (eq. 7), VTK's symmetric order XX YY ZZ XY YZ XZ.
    stress[6 * i] = ps.sxx[i] - ps.p[i];
    stress[6 * i + 1] = ps.syy[i] - ps.p[i];
    stress[6 * i + 2] = ps.szz[i] - ps.p[i];
    stress[6 * i + 3] = ps.sxy[i];
    connectivity[i] = static_cast<std::int64_t>(i);
    offsets[i] = static_cast<std::int64_t>(i + 1);
  }

  auto f64 = [n](const char* name, const std::vector<double>& v) {
    return AppendedArray{std::string("type=\"Float64\" Name=\"") + name + "\"", v.data(), 8ull * n};
  };
  auto i32 = [n](const char* name, const std::vector<std::int32_t>& v) {
    return AppendedArray{std::string("type=\"Int32\" Name=\"") + name + "\"", v.data(), 4ull * n};
  };
  const std::vector<AppendedArray> point_data = {
      f64("density", ps.rho),
      f64("pressure", ps.p),
      {"type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\"", velocity.data(), 24ull * n},
      f64("von_mises", von_mises),
      {"type=\"Float64\" Name=\"stress\" NumberOfComponents=\"6\"", stress.data(), 48ull * n},
      f64("plastic_strain", ps.eps_p),
      f64("damage", ps.damage),
      f64("temperature", ps.temperature),
      f64("mass", ps.mass),
      f64("smoothing_length", ps.h),
      i32("body", ps.body),
      i32("material", ps.material),
      i32("layer", ps.layer),
      i32("flags", ps.flags),
      i32("id", ps.id),
  };
  const AppendedArray point_array{"type=\"Float64\" Name=\"points\" NumberOfComponents=\"3\"",
                                  points.data(), 24ull * n};
  const std::vector<AppendedArray> cell_data = {
      {"type=\"Int64\" Name=\"connectivity\"", connectivity.data(), 8ull * n},
      {"type=\"Int64\" Name=\"offsets\"", offsets.data(), 8ull * n},
      {"type=\"UInt8\" Name=\"types\"", types.data(), 1ull * n},
  };

  std::ostringstream xml;
  std::uint64_t offset = 0;
  auto declare = [&](const AppendedArray& a, const char* indent) {
    xml << indent << "<DataArray " << a.xml_attributes << " format=\"appended\" offset=\"" << offset
        << "\"/>\n";
    offset += sizeof(std::uint64_t) + a.bytes;  // each block: UInt64 byte count, then the bytes
  };
  xml << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"" << byte_order()
      << "\" header_type=\"UInt64\">\n"
      << "  <UnstructuredGrid>\n"
      << "    <FieldData>\n"
      << "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">"
      << number(time) << "</DataArray>\n"
      << "    </FieldData>\n"
      << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << n << "\">\n"
      << "      <PointData Scalars=\"density\" Vectors=\"velocity\">\n";
  for (const auto& a : point_data) declare(a, "        ");
  xml << "      </PointData>\n      <Points>\n";
  declare(point_array, "        ");
  xml << "      </Points>\n      <Cells>\n";
  for (const auto& a : cell_data) declare(a, "        ");
  xml << "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n"
      << "  <AppendedData encoding=\"raw\">\n   _";

  std::string tmp_name = file.filename().string();
  tmp_name.insert(0, 1, '.');
  tmp_name += ".tmp";
  const std::filesystem::path tmp = file.parent_path() / tmp_name;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
    out << xml.str();
    auto put = [&out](const AppendedArray& a) {
      out.write(reinterpret_cast<const char*>(&a.bytes), sizeof a.bytes);
      out.write(static_cast<const char*>(a.data), static_cast<std::streamsize>(a.bytes));
    };
    for (const auto& a : point_data) put(a);
    put(point_array);
    for (const auto& a : cell_data) put(a);
    out << "\n  </AppendedData>\n</VTKFile>\n";
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::filesystem::rename(tmp, file);
}

VtkWriter::VtkWriter(std::filesystem::path directory, double interval)
    : directory_(std::move(directory)), interval_(interval) {}

std::string VtkWriter::frame_name(std::size_t index) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "frames/frame_%05zu.vtu", index);
  return buf;
}

void VtkWriter::write_frame(const Simulation& sim) {
  std::filesystem::create_directories(directory_ / "frames");
  write_vtu(directory_ / frame_name(times_.size()), sim.particles(), sim.time());
  times_.push_back(sim.time());
  write_pvd();
}

void VtkWriter::write_pvd() const {
  std::ostringstream xml;
  xml << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"" << byte_order() << "\">\n"
      << "  <Collection>\n";
  for (std::size_t k = 0; k < times_.size(); ++k)
    xml << "    <DataSet timestep=\"" << number(times_[k]) << "\" group=\"\" part=\"0\" file=\""
        << frame_name(k) << "\"/>\n";
  xml << "  </Collection>\n</VTKFile>\n";
  write_file_atomically(pvd_path(), xml.str());
}

void VtkWriter::on_start(const Simulation& sim) {
  times_.clear();
  write_frame(sim);
  next_time_ = sim.time() + interval_;
}

void VtkWriter::on_step(const Simulation& sim) {
  if (!(interval_ > 0)) return;
  // A step lands a little past an output time; tolerate round-off below it.
  const double t = sim.time();
  if (t < next_time_ * (1 - 1e-12)) return;
  write_frame(sim);
  next_time_ = (std::floor(t / interval_ * (1 + 1e-12)) + 1) * interval_;
}

void VtkWriter::checkpoint(checkpoint::Archive& a) {
  a.io(next_time_);
  a.io(times_);
  // A frame written after the checkpoint (before the run was stopped) is
  // rewritten under the same number; the index lists what the checkpoint knew.
  if (a.loading()) write_pvd();
}

void VtkWriter::on_end(const Simulation& sim) {
  if (times_.empty() || times_.back() != sim.time()) write_frame(sim);
}

}  // namespace whipple::solver::output
