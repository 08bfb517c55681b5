#include "reports/report.h"
#include "reports/jsc_whipple.h"
#include "reports/numbers.h"
#include "reports/vtu_frames.h"

#include "db/limits.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <set>
#include <sstream>

namespace whipple::reports {

namespace fs = std::filesystem;

namespace {

// --- formatting -------------------------------------------------------------

std::string num(double v, const char* f = "%.6g") {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}
std::string opt_num(const std::optional<double>& v, double scale = 1, const char* f = "%.6g") {
  return v ? num(*v * scale, f) : std::string();
}

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}
std::string md_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '|') o += "\\|";
    else if (c == '\n') o += ' ';
    else o += c;
  }
  return o;
}
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}
std::string shell_quote(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

// Display units of the searched variables (the paper's: km/s, g/cm, mm).
struct Axis {
  double scale;
  const char* unit;
  const char* label;
};
Axis axis_of(const db::SeriesRecord& r) {
  const std::string& v = r.variable;
  if (v == "velocity") return {1e-3, "km/s", "impact velocity"};
  if (v == "projectile_mass") return {10.0, "g/cm", "projectile mass"};  // kg/m -> g/cm
  if (v == "shield_thickness") return {1e3, "mm", "shield thickness"};
  if (v == "wall_thickness") return {1e3, "mm", "wall thickness"};
  // A scenario key (docs/studies.md "Any key as a variable"), in the unit the study wrote it in.
  return {r.variable_unit_si > 0 ? 1.0 / r.variable_unit_si : 1.0, r.variable_unit.c_str(), v.c_str()};
}
constexpr double kE = 1e-6;  // J/m² -> MJ/m²

// How charts and tables show a limit metric.
struct MetricInfo {
  const char* chart;      // the chart's name
  const char* gp;         // gnuplot's enhanced-text symbol
  const char* text;       // in tables
  const char* quantity;   // the run's metric
  const char* gp_unit;
  const char* unit;
  double scale;           // SI -> display unit
  db::Separation SeriesSummary::*member;
};
const MetricInfo kEMaxB{"emax_b", "Ê_{max,b}", "Ê_max,b", "Ê_max", "MJ/m^2", "MJ/m²", 1e-6, &SeriesSummary::e_max_b};
const MetricInfo kIMaxB{"imax_b", "Î_{max,b}", "Î_max,b", "Î_max", "kN s/m^2", "kN s/m²", 1e-3, &SeriesSummary::i_max_b};

std::string label_of(const db::SeriesRecord& s) {
  std::string l = "S";
  l += std::to_string(s.ordinal);
  return l;
}

// The --set pairs of a series' runs, from its stored inputs.
std::map<std::string, std::string> set_pairs_of(const db::SeriesRecord& s) {
  std::map<std::string, std::string> out;
  try {
    for (const auto& e : YAML::Load(s.inputs_json)["set"]) {
      const std::string kv = e.as<std::string>("");
      const auto eq = kv.find('=');
      if (eq != std::string::npos) out[kv.substr(0, eq)] = kv.substr(eq + 1);
    }
  } catch (const YAML::Exception&) {
  }
  return out;
}

// The value a series' runs give `key` with --set, or "".
std::string set_value(const db::SeriesRecord& s, const std::string& key) {
  const auto pairs = set_pairs_of(s);
  const auto it = pairs.find(key);
  return it == pairs.end() ? std::string() : it->second;
}

// The laminate a series' wall is made of, as every legend and table names
// it: Table 2's unless the series sets another, and a calibrated one says so
// (docs/reports.md "Labels").
std::string laminate_of(const db::SeriesRecord& s) {
  if (s.wall_type == "none") return "";
  std::string m = set_value(s, "wall.laminate");
  if (m.empty()) m = "gr_ep";
  std::string t = m == "gr_ep" ? "Gr/Ep of Table 2" : m;
  if (m.find("calibrated") != std::string::npos) t += " (CALIBRATED, not Table 2)";
  if (!s.variable.empty() && s.variable.rfind("materials.", 0) == 0) t += ", " + s.variable + " searched";
  if (const std::string v = set_value(s, "materials.gr_ep.failure.scale"); !v.empty()) t += ", strengths × " + v;
  return t;
}

// Text from the data inside a gnuplot label: enhanced mode reads _ ^ { } @ & ~
// as markup, so each is escaped. In single quotes (key titles) a backslash
// reaches enhanced mode as it is, and a quote is doubled; in double quotes
// (titles, axis labels) gnuplot first turns \\ into \ and drops a backslash
// before any other character, so every backslash is doubled (`gr_ep` as
// `gr\\_ep`), and a quote is \".
std::string gp_text(const std::string& t, char quote = '\'') {
  const std::string escape = quote == '"' ? "\\\\" : "\\";
  std::string o;
  for (char c : t) {
    if (c == '_' || c == '^' || c == '{' || c == '}' || c == '@' || c == '&' || c == '~' || c == '\\') o += escape;
    if (c == quote || (c == '\\' && quote == '"')) o += quote == '"' ? '\\' : '\'';
    o += c;
  }
  return o;
}

std::string series_title(const db::SeriesRecord& s);

// The curve a series belongs to on a chart against wall thickness: the series'
// words without its thickness.
std::string curve_of(const db::SeriesRecord& s) {
  db::SeriesRecord r = s;
  r.wall_thickness_m.reset();
  return series_title(r);
}

// What a series is, in words: "wall 1, 2 mm, coarse, Gr/Ep of Table 2".
std::string series_title(const db::SeriesRecord& s) {
  std::string t = s.wall_type == "none" ? "debris only" : "wall " + s.wall_type;
  if (s.wall_thickness_m && s.wall_type != "none") t += ", " + plain_number(*s.wall_thickness_m * 1e3) + " mm";
  t += ", " + s.resolution;
  const std::string lam = laminate_of(s);
  if (!lam.empty()) t += ", " + lam;
  return t;
}

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
  if (!f) throw std::runtime_error("cannot write " + p.string());
}

bool gnuplot_available() { return std::system("gnuplot --version >/dev/null 2>&1") == 0; }

// --- charts -------------------------------------------------------------------

struct Chart {
  std::string name, title, caption;
  int width = 900, height = 600;  // pixels of the PNG (and SVG) page
};

// Writes NAME.dat and NAME.gp (which draws NAME.png and NAME.svg), then runs
// gnuplot on it in `dir`.
void render(const fs::path& dir, const Chart& c, const std::string& dat, const std::string& body) {
  write_file(dir / (c.name + ".dat"), dat);
  std::ostringstream gp;
  gp << "# whipple report: " << c.title << "\n"
     << "# Re-run from this directory: gnuplot " << c.name << ".gp\n"
     << "set encoding utf8\n"
     << "set terminal pngcairo size " << c.width << "," << c.height << " enhanced font 'Sans,11'\n"
     << "set output '" << c.name << ".png'\n"
     << "set title \"" << c.title << "\"\n"
     // The legend below the plot: its titles name wall, preset and laminate
     // and are long, and beside the plot they took most of the page's width.
     << "set grid\nset key outside below\n"
     << body
     << "set terminal svg size " << c.width << "," << c.height << " enhanced font 'Sans,11'\n"
     << "set output '" << c.name << ".svg'\n"
     << "replot\n";
  write_file(dir / (c.name + ".gp"), gp.str());
  const fs::path err = dir / ".gnuplot_stderr";
  const std::string cmd = "cd " + shell_quote(dir.string()) + " && gnuplot " + shell_quote(c.name + ".gp") +
                          " >/dev/null 2>" + shell_quote(err.string());
  const int rc = std::system(cmd.c_str());
  std::ifstream ef(err);
  std::stringstream es;
  es << ef.rdbuf();
  fs::remove(err);
  if (rc != 0 || !fs::exists(dir / (c.name + ".png")) || !fs::exists(dir / (c.name + ".svg")))
    throw std::runtime_error("gnuplot failed on " + c.name + ".gp: " + es.str());
}

std::string check_cell(const db::ResolutionCheck& c);

// Figure 5: Ê_max of every run against the searched variable, the series' Ê_max,b as a line.
Chart chart_emax(const fs::path& dir, const SeriesSummary& s) {
  const Axis a = axis_of(s.rec);
  Chart c{"emax_" + label_of(s.rec),
          "Ê_{max} against " + gp_text(a.label, '"') + ", series " + label_of(s.rec) + "\\n" +
              gp_text(series_title(s.rec), '"') + "\\n" + gp_text(check_cell(s.check), '"'),
          "Ê_max of each run of series " + label_of(s.rec) + " (" + series_title(s.rec) + "; " + s.rec.key +
              "): perforated runs as crosses, not perforated as open circles; Ê_max,b as the dashed line."};
  std::ostringstream d;
  d << "# series " << label_of(s.rec) << " " << s.rec.key << "\n"
    << "# " << s.rec.variable << "[" << a.unit << "] E_max[MJ/m^2] failure(1|0) outcome run_id\n";
  for (const auto& r : s.runs) {
    if (!r.e_max) continue;
    d << num(r.value * a.scale, "%.10g") << " " << num(*r.e_max * kE, "%.10g") << " "
      << (db::counts_as_failure(s.rec, r.outcome) ? 1 : 0) << " " << r.outcome << " " << r.id << "\n";
  }
  std::ostringstream b;
  b << "set xlabel \"" << gp_text(a.label, '"') << (*a.unit ? std::string(" (") + a.unit + ")" : std::string())
    << "\"\n"
    << "set ylabel \"Ê_{max} (MJ/m^2)\"\nset offsets graph 0.05, graph 0.05, graph 0.1, graph 0.1\n";
  if (s.e_max_b.value) b << "EB = " << num(*s.e_max_b.value * kE, "%.10g") << "\n";
  b << "plot '" << c.name << ".dat' using 1:($3==1?$2:1/0) with points pt 2 ps 1.6 lw 2 lc rgb '#c00000'"
    << " title 'perforated', \\\n     '' using 1:($3==0?$2:1/0) with points pt 6 ps 1.6 lw 2"
    << " lc rgb '#0050c0' title 'not perforated'";
  if (s.e_max_b.value) b << ", \\\n     EB with lines dt 2 lw 2 lc rgb 'black' title sprintf('Ê_{max,b} = %.4g MJ/m^2', EB)";
  b << "\n";
  render(dir, c, d.str(), b.str());
  return c;
}

// Figure 6 (Ê_max,b) and its Î_max,b twin: the metric of each series that
// has one, with its uncertainty; the .dat marks an overlapping series.
std::optional<Chart> chart_metric_b(const fs::path& dir, const std::vector<SeriesSummary>& ss, const MetricInfo& m,
                                    const std::string& caption_tail) {
  Chart c{m.chart, std::string(m.gp) + " of each series",
          std::string(m.text) + " of each series with its uncertainty (half the gap between the bracketing " +
              m.quantity + " values)." + caption_tail};
  std::ostringstream d;
  d << "# index value[" << m.gp_unit << "] uncertainty[" << m.gp_unit << "] series wall_type overlap(1|0)\n";
  int i = 0;
  for (const auto& s : ss) {
    const db::Separation& x = s.*m.member;
    if (!x.value) continue;
    d << i++ << " " << num(*x.value * m.scale, "%.10g") << " " << num(*x.half_gap * m.scale, "%.10g") << " "
      << label_of(s.rec) << " " << s.rec.wall_type << " " << (x.overlap ? 1 : 0) << "\n";
  }
  if (i == 0) return std::nullopt;
  std::ostringstream b;
  b << "set xlabel 'series'\nset ylabel \"" << m.gp << " (" << m.gp_unit << ")\"\nset xrange [-0.5:" << i - 0.5
    << "]\nset yrange [0:*]\nset key off\n"
    << "plot '" << c.name << ".dat' using 1:2:3:xticlabels(4) with yerrorbars pt 7 ps 1.3 lw 2 lc rgb '#0050c0'\n";
  render(dir, c, d.str(), b.str());
  return c;
}

// One curve per wall type of y(series) against wall thickness (Figure 7 and
// the threshold-velocity chart). `rows` maps wall type to (t, y, u) in display units.
Chart chart_by_wall(const fs::path& dir, Chart c, const std::string& ylabel,
                    const std::map<std::string, std::vector<std::array<double, 3>>>& rows) {
  std::ostringstream d, b;
  d << "# wall_thickness[mm] value uncertainty; one block per wall type\n";
  b << "set xlabel 'wall thickness (mm)'\nset ylabel \"" << ylabel << "\"\n"
    << "set offsets graph 0.05, graph 0.05, graph 0.1, graph 0.1\nplot ";
  int i = 0;
  for (const auto& [wall, pts] : rows) {
    auto sorted = pts;
    std::sort(sorted.begin(), sorted.end());
    if (i > 0) d << "\n\n";
    d << "# wall type " << wall << "\n";
    for (const auto& p : sorted) d << num(p[0], "%.10g") << " " << num(p[1], "%.10g") << " " << num(p[2], "%.10g") << "\n";
    b << (i > 0 ? ", \\\n     " : "") << "'" << c.name << ".dat' index " << i
      << " using 1:2:3 with yerrorlines lw 2 pt 7 title '" << gp_text(wall) << "'";
    ++i;
  }
  b << "\n";
  render(dir, c, d.str(), b.str());
  return c;
}

// Ê(x) along the wall for the two runs that define Ê_max,b.
std::optional<Chart> chart_profile(const fs::path& dir, const SeriesSummary& s) {
  struct P {
    const db::RunRecord* run;
    Profile prof;
    const char* what;
  };
  std::vector<P> ps;
  for (auto [r, what] : {std::pair{&s.min_fail_run, "perforated"}, std::pair{&s.max_safe_run, "not perforated"}}) {
    if (!*r) continue;
    Profile p = read_profile((*r)->result_path);
    if (!p.x_m.empty()) ps.push_back({&**r, std::move(p), what});
  }
  if (ps.empty()) return std::nullopt;
  const Axis a = axis_of(s.rec);
  Chart c{"profile_" + label_of(s.rec), "Ê(x) along the wall, series " + label_of(s.rec) + "\\n" +
                                            gp_text(series_title(s.rec), '"') + "\\n" +
                                            gp_text(check_cell(s.check), '"'),
          "Fluence Ê(x) along the wall for the runs of series " + label_of(s.rec) +
              " that define its Ê_max,b bracket, averaged over the sensor's averaging width (the curve whose "
              "maximum is Ê_max) where the runs record it."};
  // Zoom to the loaded span: where any profile exceeds 2 % of the largest.
  double peak = 0, lo = 0, hi = 0;
  for (const auto& p : ps)
    for (double e : p.prof.e_J_per_m2) peak = std::max(peak, e);
  bool any = false;
  for (const auto& p : ps)
    for (std::size_t k = 0; k < p.prof.x_m.size(); ++k)
      if (p.prof.e_J_per_m2[k] > 0.02 * peak) {
        lo = any ? std::min(lo, p.prof.x_m[k]) : p.prof.x_m[k];
        hi = any ? std::max(hi, p.prof.x_m[k]) : p.prof.x_m[k];
        any = true;
      }
  const double width = ps[0].prof.averaging_width_m;
  std::ostringstream d, b;
  d << "# x[mm] E[MJ/m^2]" << (width > 0 ? " averaged over " + num(width * 1e3, "%.4g") + " mm" : "")
    << "; one block per run\n";
  b << "set xlabel 'x along the wall (mm)'\nset ylabel \"Ê (MJ/m^2)"
    << (width > 0 ? ", averaged over " + num(width * 1e3, "%.4g") + " mm" : "") << "\"\n";
  if (any && hi > lo) {
    const double pad = 0.1 * (hi - lo) + 1e-3;
    b << "set xrange [" << num((lo - pad) * 1e3, "%.4g") << ":" << num((hi + pad) * 1e3, "%.4g") << "]\n";
  }
  b << "plot ";
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (i > 0) d << "\n\n";
    d << "# run " << ps[i].run->id << " " << ps[i].run->outcome << " at " << num(ps[i].run->value * a.scale) << " "
      << a.unit << "\n";
    for (std::size_t k = 0; k < ps[i].prof.x_m.size(); ++k)
      d << num(ps[i].prof.x_m[k] * 1e3, "%.10g") << " " << num(ps[i].prof.e_J_per_m2[k] * kE, "%.10g") << "\n";
    b << (i > 0 ? ", \\\n     " : "") << "'" << c.name << ".dat' index " << i << " using 1:2 with lines lw 2 title '"
      << ps[i].what << ", " << num(ps[i].run->value * a.scale, "%.4g") << " " << a.unit << "'";
  }
  b << "\n";
  render(dir, c, d.str(), b.str());
  return c;
}

// The ballistic-limit curve, the field's own chart: critical projectile mass
// against impact velocity, one curve per wall (type, thickness, preset,
// laminate). A mass series gives a point at its fixed velocity with the
// mass's uncertainty; a velocity series one at its fixed mass with the
// velocity's. Drawn where some wall has points at two velocities or more;
// else nullopt and `why` says what there is.
std::optional<Chart> chart_ballistic_limit(const fs::path& dir, const std::vector<SeriesSummary>& ss, std::string& why) {
  std::map<std::string, std::vector<std::array<double, 4>>> rows;  // (V km/s, m′ g/cm, dV, dm′)
  std::map<std::string, std::string> searched;  // per wall, its one limit in words
  for (const auto& s : ss) {
    const auto& r = s.rec;
    if (!r.threshold || r.wall_type == "none") continue;
    const double u = r.threshold_uncertainty.value_or(0);
    if (r.variable == "projectile_mass" && r.velocity_m_per_s) {
      rows[series_title(r)].push_back({*r.velocity_m_per_s * 1e-3, *r.threshold * 10.0, 0, u * 10.0});  // kg/m -> g/cm
      searched[series_title(r)] = "critical mass " + with_uncertainty(*r.threshold * 10.0, u * 10.0, "g/cm") + " at " +
                                  plain_number(*r.velocity_m_per_s * 1e-3) + " km/s";
    } else if (r.variable == "velocity" && r.projectile_mass_kg_per_m) {
      rows[series_title(r)].push_back({*r.threshold * 1e-3, *r.projectile_mass_kg_per_m * 10.0, u * 1e-3, 0});
      searched[series_title(r)] = "critical velocity " + with_uncertainty(*r.threshold * 1e-3, u * 1e-3, "km/s") +
                                  " at " + plain_number(*r.projectile_mass_kg_per_m * 10.0) + " g/cm";
    }
  }
  why.clear();
  if (rows.empty()) return std::nullopt;
  std::size_t most = 0;
  for (const auto& [wall, pts] : rows) most = std::max(most, pts.size());
  if (most < 2) {
    for (const auto& [wall, pts] : rows) why += (why.empty() ? "" : "; ") + wall + ": one limit, " + searched[wall];
    return std::nullopt;
  }
  Chart c{"threshold_mass_vs_velocity", "Ballistic-limit curve: critical projectile mass against impact velocity",
          "Ballistic-limit curves: the critical projectile mass against the impact velocity, one curve per wall, from "
          "the series that search the projectile mass (vertical bars: its uncertainty) or the velocity (horizontal "
          "bars). Above a curve the wall is perforated."};
  std::ostringstream d, b;
  d << "# velocity[km/s] critical_mass[g/cm] velocity_uncertainty[km/s] mass_uncertainty[g/cm]; one block per wall\n";
  b << "set xlabel 'impact velocity (km/s)'\nset ylabel \"critical projectile mass (g/cm)\"\n"
    << "set offsets graph 0.05, graph 0.05, graph 0.1, graph 0.1\nplot ";
  int i = 0;
  for (auto& [wall, pts] : rows) {
    std::sort(pts.begin(), pts.end());
    if (i > 0) d << "\n\n";
    d << "# wall " << wall << "\n";
    for (const auto& p : pts)
      d << num(p[0], "%.10g") << " " << num(p[1], "%.10g") << " " << num(p[2], "%.10g") << " " << num(p[3], "%.10g") << "\n";
    b << (i > 0 ? ", \\\n     " : "") << "'" << c.name << ".dat' index " << i
      << " using 1:2:3:4 with xyerrorlines lw 2 pt 7 title '" << gp_text(wall) << "'";
    ++i;
  }
  b << "\n";
  render(dir, c, d.str(), b.str());
  return c;
}

// The shield and impact velocity of a Whipple-shield run (result.json
// "whipple", written by the `whipple:` kind); nullopt for any other run.
struct WhippleShot {
  WhippleShield shield;
  double velocity = 0;
};
std::optional<WhippleShot> whipple_shot_of(const std::string& result_path) {
  if (result_path.empty() || !fs::exists(result_path)) return std::nullopt;
  try {
    const YAML::Node w = YAML::LoadFile(result_path)["whipple"];
    if (!w || !w["wall_reference_yield_Pa"]) return std::nullopt;
    WhippleShot s;
    s.velocity = w["velocity_m_per_s"].as<double>();
    s.shield = {w["bumper_thickness_m"].as<double>(),           w["standoff_m"].as<double>(),
                w["wall_thickness_m"].as<double>(),             w["projectile_density_kg_per_m3"].as<double>(),
                w["bumper_density_kg_per_m3"].as<double>(),     w["wall_reference_yield_Pa"].as<double>()};
    return s;
  } catch (const YAML::Exception&) {
    return std::nullopt;
  }
}

// Whipple-shield studies (docs/whipple.md): the critical sphere diameter of
// each series that searches `projectile.diameter`, against its velocity, over
// the JSC Whipple equation's curve for the same shield; critical_diameter.csv
// holds both sets of points and their ratio.
std::optional<Chart> chart_critical_diameter(const fs::path& dir, const std::vector<SeriesSummary>& ss) {
  // A series gives a limit, or, when it ended as `no_limit`, a bound: the
  // wall failed down to its smallest probed diameter (d_c below it) or held
  // up to its largest (d_c above it).
  enum class Kind { Limit, Below, Above };
  struct Point { double v, dc, u, jsc; std::string series; Kind kind; };
  std::vector<Point> pts;
  std::optional<WhippleShield> shield;
  for (const auto& s : ss) {
    if (s.rec.variable != "projectile.diameter") continue;
    Kind kind = Kind::Limit;
    double dc = 0;
    if (s.rec.threshold) {
      dc = *s.rec.threshold;
    } else if (s.rec.state == "no_limit" && s.rec.bracket_fail && !s.rec.bracket_safe) {
      kind = Kind::Below, dc = *s.rec.bracket_fail;
    } else if (s.rec.state == "no_limit" && s.rec.bracket_safe && !s.rec.bracket_fail) {
      kind = Kind::Above, dc = *s.rec.bracket_safe;
    } else {
      continue;
    }
    std::optional<WhippleShot> shot;
    for (const auto& r : s.runs)
      if ((shot = whipple_shot_of(r.result_path))) break;
    if (!shot) continue;
    if (!shield) shield = shot->shield;
    pts.push_back({shot->velocity, dc, kind == Kind::Limit ? s.rec.threshold_uncertainty.value_or(0) : 0.0,
                   jsc_whipple_critical_diameter(shot->shield, shot->velocity), label_of(s.rec), kind});
  }
  if (pts.empty()) return std::nullopt;
  std::sort(pts.begin(), pts.end(), [](const Point& a, const Point& b) { return a.v < b.v; });
  std::ostringstream csv, d, b;
  csv << "curve,series,velocity_km_per_s,critical_diameter_mm,uncertainty_mm,jsc_critical_diameter_mm,ratio_to_jsc\n";
  d << "# velocity[km/s] critical_diameter[mm] uncertainty[mm]; the JSC equation's curve; "
       "then the bounds of no-limit series (d_c below, d_c above)\n";
  const char* curve_name[] = {"simulated", "simulated_below", "simulated_above"};
  for (const auto& p : pts)
    csv << curve_name[static_cast<int>(p.kind)] << "," << csv_field(p.series) << "," << num(p.v * 1e-3, "%.10g")
        << "," << num(p.dc * 1e3, "%.10g") << "," << (p.kind == Kind::Limit ? num(p.u * 1e3, "%.10g") : "") << ","
        << num(p.jsc * 1e3, "%.10g") << "," << num(p.dc / p.jsc, "%.6g") << "\n";
  auto block = [&](Kind kind) {
    int n = 0;
    for (const auto& p : pts)
      if (p.kind == kind) {
        d << num(p.v * 1e-3, "%.10g") << " " << num(p.dc * 1e3, "%.10g") << " " << num(p.u * 1e3, "%.10g") << "\n";
        ++n;
      }
    if (n == 0) d << "NaN NaN 0\n";  // keeps the block, so the indices below hold
    d << "\n\n";
    return n;
  };
  const int limits = block(Kind::Limit);
  for (int k = 10; k <= 90; ++k) {
    const double v = 100.0 * k;
    const double dc = jsc_whipple_critical_diameter(*shield, v);
    csv << "jsc_equation,," << num(v * 1e-3, "%.10g") << "," << num(dc * 1e3, "%.10g") << ",,,\n";
    d << num(v * 1e-3, "%.10g") << " " << num(dc * 1e3, "%.10g") << "\n";
  }
  d << "\n\n";
  const int below = block(Kind::Below);
  const int above = block(Kind::Above);
  write_file(dir / "critical_diameter.csv", csv.str());
  Chart c{"critical_diameter_vs_velocity", "Ballistic-limit curve: critical sphere diameter against impact velocity",
          "The simulated critical sphere diameter of each series (bars: its uncertainty) over the JSC Whipple "
          "equation's curve for the same shield (docs/whipple.md); above a curve the rear wall fails. A series "
          "without a limit in its bounds is a triangle at the bound it reached: pointing down, the wall failed "
          "down to it; up, it held up to it. Points and ratios: [critical_diameter.csv](critical_diameter.csv)."};
  b << "set xlabel 'impact velocity (km/s)'\nset ylabel 'critical sphere diameter (mm)'\n"
    << "set offsets graph 0.05, graph 0.05, graph 0.1, graph 0.1\n"
    << "plot '" << c.name << ".dat' index 1 using 1:2 with lines lw 2 title 'JSC Whipple equation'";
  if (limits > 0)
    b << ", \\\n     '" << c.name << ".dat' index 0 using 1:2:3 with yerrorbars lw 2 pt 7 ps 1.5 title 'simulated'";
  if (below > 0)
    b << ", \\\n     '" << c.name << ".dat' index 2 using 1:2 with points pt 11 ps 2 title 'simulated: fails down to'";
  if (above > 0)
    b << ", \\\n     '" << c.name << ".dat' index 3 using 1:2 with points pt 9 ps 2 title 'simulated: holds up to'";
  b << "\n";
  render(dir, c, d.str(), b.str());
  return c;
}

// Names of the frames' material indices and roles of their body indices,
// from the run's result.json (empty when it has none).
void read_frame_legend(const std::string& result_path, std::vector<std::string>& materials,
                       std::vector<std::string>& roles) {
  if (result_path.empty() || !fs::exists(result_path)) return;
  try {
    const YAML::Node root = YAML::LoadFile(result_path);
    if (root["materials"] && root["materials"].IsSequence())
      for (const auto& m : root["materials"]) materials.push_back(m.as<std::string>());
    if (root["body_roles"] && root["body_roles"].IsSequence())
      for (const auto& r : root["body_roles"]) roles.push_back(r.as<std::string>());
  } catch (const YAML::Exception&) {
  }
}

// Debris-cloud pictures of one run: particles coloured by material at up to
// four of its stored frames (the first, the last and two between), from the
// VTK series in its run directory. The x range follows the debris (projectile
// and shield particles) so the cloud is not lost in a 400 mm wall.
constexpr std::size_t kCloudFrames = 4;
constexpr std::size_t kCloudMaxPoints = 40000;  // per frame; thinned evenly beyond

std::optional<Chart> chart_cloud(const fs::path& dir, const db::RunRecord& run, const std::string& what,
                                 const Axis& a) {
  if (run.run_dir.empty()) return std::nullopt;
  const std::vector<FrameRef> index = read_frame_index(run.run_dir);
  if (index.empty()) return std::nullopt;
  std::vector<std::size_t> pick;
  for (std::size_t k = 0; k < kCloudFrames; ++k) {
    const std::size_t i = index.size() == 1 ? 0 : (k * (index.size() - 1) + (kCloudFrames - 1) / 2) / (kCloudFrames - 1);
    if (pick.empty() || pick.back() != i) pick.push_back(i);
  }
  std::vector<CloudFrame> frames;
  try {
    for (std::size_t i : pick) frames.push_back(read_frame(index[i]));
  } catch (const FrameError&) {
    return std::nullopt;  // frames of another layout or cut short: no picture rather than a wrong one
  }
  std::vector<std::string> materials, roles;
  read_frame_legend(run.result_path, materials, roles);
  auto is_debris = [&](std::int32_t body) {
    return body >= 0 && static_cast<std::size_t>(body) < roles.size() && roles[body] != "wall";
  };
  double half = 0;
  for (const auto& f : frames)
    for (std::size_t i = 0; i < f.x.size(); ++i)
      if (roles.empty() || is_debris(f.body[i])) half = std::max(half, std::abs(f.x[i]));
  half = std::max(1.15 * half, 20e-3);

  int max_material = 0;
  double ylo = std::numeric_limits<double>::max(), yhi = -ylo;  // of the drawn particles, shared by the panels
  Chart c{"cloud_run" + std::to_string(run.id),
          "Debris cloud, run " + std::to_string(run.id) + " (" + what + ", " + num(run.value * a.scale, "%.4g") +
              (*a.unit ? std::string(" ") + a.unit : std::string()) + ")",
          "Particles coloured by material at " + std::to_string(frames.size()) + " stored times of run " +
              std::to_string(run.id) + " (" + what + "), from its VTK frames.",
          1100, 900};
  std::ostringstream d, b;
  d << "# x[mm] y[mm] material; one block per frame (particles with |x| <= " << num(half * 1e3, "%.4g") << " mm)\n";
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const CloudFrame& f = frames[k];
    std::size_t inside = 0;
    for (double x : f.x) inside += std::abs(x) <= half;
    const std::size_t stride = std::max<std::size_t>(1, (inside + kCloudMaxPoints - 1) / kCloudMaxPoints);
    if (k > 0) d << "\n\n";
    d << "# t = " << num(f.time_s * 1e6, "%.4g") << " us" << (stride > 1 ? ", every " + std::to_string(stride) + "th particle" : "") << "\n";
    std::size_t seen = 0;
    for (std::size_t i = 0; i < f.x.size(); ++i) {
      if (std::abs(f.x[i]) > half) continue;
      if (seen++ % stride) continue;
      max_material = std::max(max_material, f.material[i]);
      ylo = std::min(ylo, f.y[i]);
      yhi = std::max(yhi, f.y[i]);
      d << num(f.x[i] * 1e3, "%.6g") << " " << num(f.y[i] * 1e3, "%.6g") << " " << f.material[i] << "\n";
    }
  }
  static const char* colours[] = {"#1f5fbf", "#d95f02", "#1b9e77", "#7570b3", "#e7298a", "#66a61e"};
  b << "unset title\nset size ratio -1\nset key off\n";
  for (int m = 0; m <= max_material; ++m) b << "set linetype " << m + 1 << " lc rgb '" << colours[m % 6] << "'\n";
  if (ylo > yhi) ylo = yhi = 0;
  const double ypad = 0.03 * std::max(yhi - ylo, 1e-3);
  // The page only as tall as the panels need: each keeps the scene's aspect
  // (size ratio -1), so a wide, flat scene left most of a fixed page empty.
  {
    const int cols = frames.size() > 1 ? 2 : 1, rows = frames.size() > 2 ? 2 : 1;
    const double aspect = (yhi - ylo + 2 * ypad) / (2 * half);
    const double panel_width = 0.8 * c.width / cols;  // px, inside the tic labels
    c.height = std::clamp(static_cast<int>(120 + rows * (panel_width * aspect + 100)), 400, 1600);
  }
  b << "set xrange [" << num(-half * 1e3, "%.4g") << ":" << num(half * 1e3, "%.4g") << "]\n"
    << "set yrange [" << num((ylo - ypad) * 1e3, "%.4g") << ":" << num((yhi + ypad) * 1e3, "%.4g") << "]\n"
    << "set multiplot layout " << (frames.size() > 2 ? 2 : 1) << "," << (frames.size() > 1 ? 2 : 1)
    << " title \"" << c.title << "\"\n";
  for (std::size_t k = 0; k < frames.size(); ++k) {
    b << "set title 't = " << num(frames[k].time_s * 1e6, "%.4g") << " {/Symbol m}s'\n"
      << "set xlabel 'x (mm)'\nset ylabel 'y (mm)'\n";
    if (k == 0) {  // the legend: one entry per material, in the first panel
      b << "set key outside top center horizontal\n";
    } else {
      b << "set key off\n";
    }
    b << "plot '" << c.name << ".dat' index " << k << " using 1:2:($3+1) with points pt 7 ps 0.15 lc variable notitle";
    if (k == 0)
      for (int m = 0; m <= max_material; ++m)
        b << ", NaN with points pt 7 ps 1.5 lt " << m + 1 << " title '"
          << (static_cast<std::size_t>(m) < materials.size() ? materials[m] : "material " + std::to_string(m))
          << "' noenhanced";
    b << "\n";
  }
  b << "unset multiplot\n";
  render(dir, c, d.str(), b.str());
  return c;
}

// --- the design answer ----------------------------------------------------------

bool close_to(double a, double b) { return std::abs(a - b) <= 1e-3 * std::max(std::abs(a), std::abs(b)); }
// A threat entry constrains a series only where the threat sets it.
bool fixed_matches(const std::optional<double>& series, const std::optional<double>& threat) {
  return !threat || (series && close_to(*series, *threat));
}

std::string mm(double m) { return plain_number(m * 1e3) + " mm"; }

std::string answer_text(const DesignAnswer& a) {
  if (!a.covered) return "—";
  if (a.upper_bound) return "≤ " + mm(a.thickness_m);
  return with_uncertainty(a.thickness_m * 1e3, a.uncertainty_m * 1e3, "mm");
}

}  // namespace

SeriesSummary summarise(const db::SeriesRecord& s, const std::vector<db::RunRecord>& runs,
                        const std::vector<db::RunRecord>& checks) {
  SeriesSummary out;
  out.rec = s;
  for (const auto& r : runs)
    if (r.state == "completed") out.runs.push_back(r);
  std::sort(out.runs.begin(), out.runs.end(), [](const auto& a, const auto& b) { return a.value < b.value; });
  out.e_max_b = db::separate_runs(s, out.runs, db::Metric::EMax);
  out.i_max_b = db::separate_runs(s, out.runs, db::Metric::IMax);
  if (out.e_max_b.min_fail_at) out.min_fail_run = out.runs[*out.e_max_b.min_fail_at];
  if (out.e_max_b.max_safe_at) out.max_safe_run = out.runs[*out.e_max_b.max_safe_at];
  out.checks = checks;
  out.check = db::derive_check(s, runs, checks);
  return out;
}

std::vector<DesignAnswer> design_answers(const std::vector<SeriesSummary>& series, const Threat& t) {
  std::set<std::string> walls;
  for (const auto& s : series)
    if (s.rec.wall_type != "none") walls.insert(s.rec.wall_type);
  std::vector<DesignAnswer> out;
  for (const auto& wall : walls) {
    DesignAnswer a;
    a.wall_type = wall;
    // 1. A wall-thickness series of this very impact answers directly.
    for (const auto& s : series) {
      const auto& r = s.rec;
      if (r.wall_type != wall || r.variable != "wall_thickness" || !r.threshold) continue;
      if (!fixed_matches(r.velocity_m_per_s, t.velocity_m_per_s) ||
          !fixed_matches(r.projectile_mass_kg_per_m, t.projectile_mass_kg_per_m) ||
          !fixed_matches(r.shield_thickness_m, t.shield_thickness_m))
        continue;
      a.covered = true;
      a.thickness_m = *r.threshold;
      a.uncertainty_m = r.threshold_uncertainty.value_or(0);
      a.how = "wall-thickness limit of series " + label_of(r);
      break;
    }
    if (a.covered) {
      out.push_back(a);
      continue;
    }
    // 2. Limits of the impact variable at several wall thicknesses: the margin
    //    g(t) = limit(t) - threat (velocity, mass: fail above) or threat -
    //    limit(t) (shield: fails below) is >= 0 where the wall holds; the
    //    smallest such t is found by linear interpolation between neighbours.
    struct V {
      const char* variable;
      std::optional<double> Threat::*member;
      bool fails_above;
    };
    const V vars[] = {{"velocity", &Threat::velocity_m_per_s, true},
                      {"projectile_mass", &Threat::projectile_mass_kg_per_m, true},
                      {"shield_thickness", &Threat::shield_thickness_m, false}};
    std::string why = "not covered by the study";
    for (const auto& v : vars) {
      const auto& threat_value = t.*v.member;
      if (!threat_value) continue;
      struct Pt {
        double t, g, u;
        std::string label;
      };
      std::vector<Pt> pts;
      for (const auto& s : series) {
        const auto& r = s.rec;
        if (r.wall_type != wall || r.variable != v.variable || !r.threshold || !r.wall_thickness_m) continue;
        const bool others =
            (v.member == &Threat::velocity_m_per_s || fixed_matches(r.velocity_m_per_s, t.velocity_m_per_s)) &&
            (v.member == &Threat::projectile_mass_kg_per_m ||
             fixed_matches(r.projectile_mass_kg_per_m, t.projectile_mass_kg_per_m)) &&
            (v.member == &Threat::shield_thickness_m || fixed_matches(r.shield_thickness_m, t.shield_thickness_m));
        if (!others) continue;
        const double g = v.fails_above ? *r.threshold - *threat_value : *threat_value - *r.threshold;
        pts.push_back({*r.wall_thickness_m, g, r.threshold_uncertainty.value_or(0), label_of(r)});
      }
      if (pts.empty()) continue;
      std::sort(pts.begin(), pts.end(), [](const Pt& x, const Pt& y) { return x.t < y.t; });
      if (pts.front().g >= 0) {
        a.covered = true;
        a.thickness_m = pts.front().t;
        a.uncertainty_m = 0;
        a.upper_bound = true;
        a.how = "at most this: the thinnest wall studied (series " + pts.front().label + ") already holds";
        break;
      }
      for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
        const Pt &p = pts[i], &q = pts[i + 1];
        if (p.g < 0 && q.g >= 0) {
          const double w = -p.g / (q.g - p.g);
          a.covered = true;
          a.thickness_m = p.t + w * (q.t - p.t);
          // The limits' uncertainties, carried through the local slope dt/dg.
          a.uncertainty_m = std::abs((q.t - p.t) / (q.g - p.g)) * ((1 - w) * p.u + w * q.u);
          a.how = std::string("interpolated between the ") + v.variable + " limits of series " + p.label + " (" +
                  mm(p.t) + ") and " + q.label + " (" + mm(q.t) + ")";
          break;
        }
      }
      if (a.covered) break;
      why = "not covered by the study: perforated at every wall thickness studied (up to " + mm(pts.back().t) + ")";
    }
    if (!a.covered) a.how = why;
    out.push_back(a);
  }
  return out;
}

Profile read_profile(const std::string& result_path) {
  Profile p;
  if (result_path.empty() || !fs::exists(result_path)) return p;
  try {
    const YAML::Node root = YAML::LoadFile(result_path);
    const YAML::Node fp = root["fluence_profile"];
    if (!fp || !fp["x_m"] || !fp["E_J_per_m2"]) return p;
    const YAML::Node x = fp["x_m"];
    const bool averaged = fp["E_averaged_J_per_m2"] && fp["averaging_width_m"];
    const YAML::Node e = averaged ? fp["E_averaged_J_per_m2"] : fp["E_J_per_m2"];
    if (averaged) p.averaging_width_m = fp["averaging_width_m"].as<double>();
    if (!x.IsSequence() || !e.IsSequence() || x.size() != e.size()) return p;
    for (std::size_t i = 0; i < x.size(); ++i) {
      p.x_m.push_back(x[i].as<double>());
      p.e_J_per_m2.push_back(e[i].as<double>());
    }
  } catch (const YAML::Exception&) {
    return Profile{};  // an unreadable result has no profile to draw
  }
  return p;
}

namespace {

const char* kChecksIntro =
    "`whipple converge` reruns the two runs that bracket a converged threshold (its largest safe and its "
    "smallest failing value) at the next finer resolution preset. The check holds when both verdicts are "
    "unchanged; Ê_max,b and Î_max,b are the rule over the finer pair against the rule over the pair at the "
    "series' own preset.";

struct Built {
  std::vector<Chart> charts;
};

// --- tables -------------------------------------------------------------------

struct TextTable {
  std::vector<std::string> head;
  std::vector<std::vector<std::string>> rows;
};

std::string md_table(const TextTable& t) {
  std::ostringstream o;
  auto line = [&](const std::vector<std::string>& cells) {
    o << "|";
    for (const auto& c : cells) o << " " << md_escape(c) << " |";
    o << "\n";
  };
  line(t.head);
  o << "|";
  for (std::size_t k = 0; k < t.head.size(); ++k) o << "---|";
  o << "\n";
  for (const auto& r : t.rows) line(r);
  return o.str();
}

std::string html_table(const TextTable& t) {
  std::ostringstream o;
  o << "<table><tr>";
  for (const auto& c : t.head) o << "<th>" << html_escape(c) << "</th>";
  o << "</tr>\n";
  for (const auto& r : t.rows) {
    o << "<tr>";
    for (const auto& c : r) o << "<td>" << html_escape(c) << "</td>";
    o << "</tr>\n";
  }
  o << "</table>\n";
  return o.str();
}

std::string percent(const std::optional<double>& x) {
  return x ? num(*x * 100, "%+.2g") + " %" : std::string("—");
}

std::string metric_cell(const SeriesSummary& s, const MetricInfo& m) {
  const db::Separation& x = s.*m.member;
  if (!x.value) return "—";
  std::string t = with_uncertainty(*x.value * m.scale, *x.half_gap * m.scale);
  if (x.overlap) t += std::string(" (OVERLAP: ") + m.quantity + " does not separate P from NP)";
  return t;
}

std::string separates_cell(const SeriesSummary& s) {
  const std::string t = db::separating_text(s.e_max_b, s.i_max_b, "Ê_max", "Î_max");
  return t.empty() ? "—" : t;
}

std::string check_cell(const db::ResolutionCheck& c) {
  using db::CheckState;
  switch (c.state) {
    case CheckState::NotApplicable:
    case CheckState::NotChecked: return "not checked for resolution";
    case CheckState::AtFinest: return "not checked for resolution (already at fine)";
    case CheckState::Incomplete: return "check at " + c.resolution + " incomplete";
    case CheckState::Failed: return "check at " + c.resolution + " failed: " + c.message;
    case CheckState::Held:
    case CheckState::Changed:
      return std::string(c.state == CheckState::Held ? "held" : "verdicts CHANGED") + " at " + c.resolution +
             ": Ê_max,b " + percent(c.e_change) + ", Î_max,b " + percent(c.i_change);
  }
  return "";
}

// The table's cell: the check, and where a changed one puts the limit.
std::string check_cell_with_shift(const db::SeriesRecord& rec, const db::ResolutionCheck& c) {
  const Axis a = axis_of(rec);
  const std::string shift = db::shift_text(rec, c, [&](double x) { return plain_number(x * a.scale) + " " + a.unit; });
  return check_cell(c) + (shift.empty() ? "" : "; " + shift);
}

std::string threshold_cell(const db::SeriesRecord& r) {
  const Axis a = axis_of(r);
  if (!r.threshold) return "—";
  return with_uncertainty(*r.threshold * a.scale, r.threshold_uncertainty.value_or(0) * a.scale, a.unit);
}

TextTable series_table(const std::vector<SeriesSummary>& ss) {
  TextTable t{{"series", "what", "variable", "state", "threshold", "Ê_max,b (MJ/m²)", "Î_max,b (kN s/m²)",
               "separates", "resolution check", "completed runs", "key"},
              {}};
  for (const auto& s : ss)
    t.rows.push_back({label_of(s.rec), series_title(s.rec), s.rec.variable, s.rec.state, threshold_cell(s.rec),
                      metric_cell(s, kEMaxB), metric_cell(s, kIMaxB), separates_cell(s), check_cell_with_shift(s.rec, s.check),
                      std::to_string(s.runs.size()), s.rec.key});
  return t;
}

// "3.45 km/s: NP → NP": a bracketing value, its verdict at the series' preset and at the finer one.
std::string verdict_cell(const db::SeriesRecord& rec, const std::optional<double>& value,
                         const std::optional<db::RunRecord>& at, const std::optional<db::RunRecord>& finer) {
  const Axis a = axis_of(rec);
  auto outcome = [](const std::optional<db::RunRecord>& r) {
    return r && r->state == "completed" ? r->outcome : std::string("…");
  };
  return plain_number(*value * a.scale) + " " + a.unit + ": " + outcome(at) + " → " + outcome(finer);
}

std::string moved_cell(const db::Separation& from, const db::Separation& to, const std::optional<double>& change,
                       const MetricInfo& m) {
  auto v = [&](const db::Separation& x) { return x.value ? plain_number(*x.value * m.scale) : std::string("—"); };
  return v(from) + " → " + v(to) + " " + m.unit + " (" + percent(change) + ")";
}

bool has_check(const SeriesSummary& s) {
  using db::CheckState;
  return s.check.state != CheckState::NotApplicable && s.check.state != CheckState::NotChecked &&
         s.check.state != CheckState::AtFinest;
}

// One row per series with check runs; the others named below it.
TextTable checks_table(const std::vector<SeriesSummary>& ss) {
  TextTable t{{"series", "preset → finer", "largest safe value", "smallest failing value", "verdicts",
               "Ê_max,b: the pair at its preset → the finer pair", "Î_max,b: the same"},
              {}};
  for (const auto& s : ss) {
    if (!has_check(s)) continue;
    const db::ResolutionCheck& c = s.check;
    t.rows.push_back({label_of(s.rec), s.rec.resolution + " → " + c.resolution,
                      verdict_cell(s.rec, c.safe_value, c.safe, c.safe_check),
                      verdict_cell(s.rec, c.fail_value, c.fail, c.fail_check), db::to_string(c.state),
                      moved_cell(c.e_coarse, c.e_fine, c.e_change, kEMaxB),
                      moved_cell(c.i_coarse, c.i_fine, c.i_change, kIMaxB)});
  }
  return t;
}

std::string unchecked_text(const std::vector<SeriesSummary>& ss) {
  std::string names;
  for (const auto& s : ss)
    if (!has_check(s) && s.rec.kind == "threshold") names += (names.empty() ? "" : ", ") + label_of(s.rec);
  return names.empty() ? "" : "Not checked for resolution: " + names + ".";
}

std::string series_csv(const std::vector<SeriesSummary>& ss) {
  std::ostringstream o;
  o << "series,key,kind,wall_type,variable,wall_thickness_m,projectile_mass_kg_per_m,shield_thickness_m,"
       "velocity_m_per_s,resolution,state,threshold,threshold_uncertainty,e_max_b_J_per_m2,"
       "e_max_b_uncertainty_J_per_m2,e_max_overlap,completed_runs,i_max_b_N_s_per_m2,"
       "i_max_b_uncertainty_N_s_per_m2,i_max_overlap,separates,check_state,check_resolution,"
       "e_max_b_check_J_per_m2,i_max_b_check_N_s_per_m2,e_max_b_check_change,i_max_b_check_change\n";
  for (const auto& s : ss) {
    const auto& r = s.rec;
    o << label_of(r) << "," << csv_field(r.key) << "," << r.kind << "," << csv_field(r.wall_type) << ","
      << r.variable << "," << opt_num(r.wall_thickness_m, 1, "%.10g") << ","
      << opt_num(r.projectile_mass_kg_per_m, 1, "%.10g") << "," << opt_num(r.shield_thickness_m, 1, "%.10g")
      << "," << opt_num(r.velocity_m_per_s, 1, "%.10g") << "," << csv_field(r.resolution) << "," << r.state
      << "," << opt_num(r.threshold, 1, "%.10g") << "," << opt_num(r.threshold_uncertainty, 1, "%.10g") << ","
      << opt_num(s.e_max_b.value, 1, "%.10g") << "," << opt_num(s.e_max_b.half_gap, 1, "%.10g") << ","
      << (s.e_max_b.overlap ? 1 : 0) << "," << s.runs.size() << "," << opt_num(s.i_max_b.value, 1, "%.10g") << ","
      << opt_num(s.i_max_b.half_gap, 1, "%.10g") << "," << (s.i_max_b.overlap ? 1 : 0) << ","
      << csv_field(separates_cell(s)) << "," << csv_field(db::to_string(s.check.state)) << ","
      << s.check.resolution << "," << opt_num(s.check.e_fine.value, 1, "%.10g") << ","
      << opt_num(s.check.i_fine.value, 1, "%.10g") << "," << opt_num(s.check.e_change, 1, "%.6g") << ","
      << opt_num(s.check.i_change, 1, "%.6g") << "\n";
  }
  return o.str();
}

void run_row(std::ostream& o, const SeriesSummary& s, const db::RunRecord& r) {
  o << label_of(s.rec) << "," << r.id << "," << r.seq << "," << s.rec.variable << "," << num(r.value, "%.10g") << ","
    << r.state << "," << r.outcome << "," << opt_num(r.e_max, 1, "%.10g") << "," << opt_num(r.e_max_x, 1, "%.10g")
    << "," << r.started_at << "," << r.ended_at << "," << opt_num(r.wall_seconds, 1, "%.6g") << ","
    << csv_field(r.code_version) << "," << csv_field(r.result_path) << "," << csv_field(r.solver_settings) << ","
    << opt_num(r.i_max, 1, "%.10g") << "," << opt_num(r.i_max_x, 1, "%.10g") << "," << csv_field(r.end_reason)
    << "," << r.check_resolution << "\n";
}

// The series' own runs, then their check runs (check_resolution set).
std::string runs_csv(const std::vector<SeriesSummary>& ss, const std::vector<std::vector<db::RunRecord>>& all) {
  std::ostringstream o;
  o << "series,run_id,seq,variable,value,state,outcome,e_max_J_per_m2,e_max_x_m,started_at,ended_at,"
       "wall_seconds,code_version,result_path,solver_settings,i_max_N_s_per_m2,i_max_x_m,end_reason,"
       "check_resolution\n";
  for (std::size_t i = 0; i < ss.size(); ++i)
    for (const auto& r : all[i]) run_row(o, ss[i], r);
  for (const auto& s : ss)
    for (const auto& r : s.checks) run_row(o, s, r);
  return o.str();
}

// The words of a run's command line, `--set key=value` kept as one word.
std::vector<std::string> words(const std::string& cmd) {
  std::vector<std::string> w;
  std::istringstream in(cmd);
  for (std::string t; in >> t;) {
    if (!w.empty() && w.back() == "--set") w.back() += " " + t;
    else w.push_back(t);
  }
  return w;
}
// Keeps in `common` the words (in first-run order) that every run so far has.
void common_settings(std::vector<std::string>& common, bool& have, const std::string& cmd) {
  const std::vector<std::string> w = words(cmd);
  if (!have) {
    common = w;
    have = true;
    return;
  }
  const std::set<std::string> ws(w.begin(), w.end());
  std::erase_if(common, [&](const std::string& x) { return !ws.count(x); });
}
// A command as people read it: the values a run was given in full precision
// (`projectile.mass=0.011000000000000001kg/m`, the double that 0.11 g/cm is)
// shown to 15 digits (`0.011kg/m`); runs.csv keeps the exact text.
std::string readable(const std::string& cmd) {
  static const std::regex long_number(R"([-+]?[0-9]*\.[0-9]{12,}(e[-+]?[0-9]+)?)");
  std::string out;
  auto at = cmd.cbegin();
  for (std::sregex_iterator it(cmd.begin(), cmd.end(), long_number), end; it != end; ++it) {
    out.append(at, cmd.cbegin() + it->position());
    char b[32];
    std::snprintf(b, sizeof b, "%.15g", std::strtod(it->str().c_str(), nullptr));
    out += b;
    at = cmd.cbegin() + it->position() + it->length();
  }
  out.append(at, cmd.cend());
  return out;
}
std::string join_words(const std::vector<std::string>& w) {
  std::string o;
  for (const auto& x : w) o += (o.empty() ? "" : " ") + x;
  return readable(o);
}

// Key/value rows of the provenance section.
std::vector<std::pair<std::string, std::string>> provenance(const db::StudyRecord& st,
                                                            const std::vector<SeriesSummary>& ss,
                                                            const std::vector<std::vector<db::RunRecord>>& all,
                                                            const ReportOptions& opt) {
  std::set<std::string> versions, resolutions;
  std::vector<std::string> common;  // the command-line words shared by every run
  bool have_common = false;
  std::map<std::string, int> states;
  std::string first, last;
  int n = 0;
  for (std::size_t i = 0; i < ss.size(); ++i) {
    resolutions.insert(ss[i].rec.resolution);
    for (const auto& r : all[i]) {
      ++n;
      ++states[r.state];
      if (!r.code_version.empty()) versions.insert(r.code_version);
      if (!r.solver_settings.empty()) common_settings(common, have_common, r.solver_settings);
      if (!r.started_at.empty() && (first.empty() || r.started_at < first)) first = r.started_at;
      if (!r.ended_at.empty() && r.ended_at > last) last = r.ended_at;
    }
  }
  auto join = [](const std::set<std::string>& s, const char* sep) {
    std::string o;
    for (const auto& x : s) o += (o.empty() ? "" : sep) + x;
    return o.empty() ? std::string("(none)") : o;
  };
  std::string st_text;
  for (const auto& [k, v] : states) st_text += (st_text.empty() ? "" : ", ") + std::to_string(v) + " " + k;
  return {{"study", st.name},
          {"study file", st.spec_path},
          {"study spec hash", st.spec_hash},
          {"study created", st.created_at},
          {"code version (study)", st.code_version},
          {"code versions (runs)", join(versions, ", ")},
          {"runs", std::to_string(n) + (st_text.empty() ? "" : " (" + st_text + ")")},
          {"first run started", first.empty() ? "(none)" : first},
          {"last run ended", last.empty() ? "(none)" : last},
          {"resolution", join(resolutions, ", ")},
          {"solver settings (common to every run; each run's in runs.csv)",
           have_common ? join_words(common) : std::string("(none)")},
          {"series", std::to_string(ss.size())},
          {"report written", db::utc_now_iso8601()},
          {"report written by", opt.generator_version}};
}

// --- side by side ------------------------------------------------------------

// A series' key without the values of its `set` axes: the key two series
// share when they differ only in a set value (a laminate, say).
std::string pair_key(const std::string& key) {
  for (const char* word : {" search ", " sweep "}) {
    const std::size_t at = key.rfind(word);
    if (at == std::string::npos) continue;
    const std::size_t var = at + std::strlen(word);
    const std::size_t end = key.find_first_of(" ]", var);
    return end == std::string::npos ? key : key.substr(0, end) + "]";
  }
  return key;
}

// "wall.laminate: gr_ep → gr_ep_calibrated": the options in which b's runs differ from a's.
std::string differences(const db::SeriesRecord& a, const db::SeriesRecord& b) {
  const auto x = set_pairs_of(a), y = set_pairs_of(b);
  std::string t;
  std::set<std::string> keys;
  for (const auto& [k, v] : x) keys.insert(k);
  for (const auto& [k, v] : y) keys.insert(k);
  for (const auto& k : keys) {
    const auto i = x.find(k), j = y.find(k);
    const std::string u = i == x.end() ? "(unset)" : i->second, v = j == y.end() ? "(unset)" : j->second;
    if (u != v) t += (t.empty() ? "" : "; ") + k + ": " + u + " → " + v;
  }
  if (a.resolution != b.resolution) t += (t.empty() ? "" : "; ") + std::string("resolution: ") + a.resolution + " → " + b.resolution;
  return t.empty() ? "nothing in their options" : t;
}

// Point by point: the verdicts of the two series at the values both ran.
std::string common_verdicts(const SeriesSummary& a, const SeriesSummary& b) {
  const Axis ax = axis_of(a.rec);
  std::string t;
  for (const auto& r : a.runs)
    for (const auto& q : b.runs)
      if (std::abs(r.value - q.value) <= 1e-9 * std::max(std::abs(r.value), 1.0))
        t += (t.empty() ? "" : "; ") + plain_number(r.value * ax.scale) + " " + ax.unit + ": " + r.outcome + " | " +
             q.outcome;
  return t.empty() ? "no common value" : t;
}

// The series of `a` (and of `b`, another study, where given) paired with the
// series they differ from only in a set value or in their study.
std::optional<TextTable> side_by_side(const std::vector<SeriesSummary>& a, const std::vector<SeriesSummary>* b,
                                      const std::string& a_name, const std::string& b_name) {
  TextTable t{{"series", "beside", "what differs", "threshold", "beside: threshold", "Ê_max,b (MJ/m²)",
               "beside: Ê_max,b", "Î_max,b (kN s/m²)", "beside: Î_max,b", "verdicts at common values (series | beside)"},
              {}};
  auto row = [&](const SeriesSummary& x, const SeriesSummary& y, const std::string& xl, const std::string& yl) {
    t.rows.push_back({xl, yl, differences(x.rec, y.rec), threshold_cell(x.rec), threshold_cell(y.rec),
                      metric_cell(x, kEMaxB), metric_cell(y, kEMaxB), metric_cell(x, kIMaxB), metric_cell(y, kIMaxB),
                      common_verdicts(x, y)});
  };
  if (b) {
    for (const auto& x : a)
      for (const auto& y : *b)
        if (x.rec.key == y.rec.key || pair_key(x.rec.key) == pair_key(y.rec.key))
          row(x, y, a_name + " " + label_of(x.rec), b_name + " " + label_of(y.rec));
  } else {
    for (std::size_t i = 0; i < a.size(); ++i)
      for (std::size_t j = i + 1; j < a.size(); ++j)
        if (a[i].rec.key != a[j].rec.key && pair_key(a[i].rec.key) == pair_key(a[j].rec.key))
          row(a[i], a[j], label_of(a[i].rec), label_of(a[j].rec));
  }
  if (t.rows.empty()) return std::nullopt;
  return t;
}

// A chart left out because its x axis would hold fewer than two values: the
// report gives its content as a table row instead.
struct Skipped {
  std::string chart, what;
};

std::vector<Chart> draw_charts(const fs::path& tmp, const std::vector<SeriesSummary>& ss, std::vector<Skipped>& skipped) {
  std::vector<Chart> charts;
  // Figure 5 per series: Ê_max of each run against the searched variable.
  for (const auto& s : ss) {
    std::set<double> xs;
    const db::RunRecord* one = nullptr;
    for (const auto& r : s.runs)
      if (r.e_max) xs.insert(r.value), one = &r;
    if (xs.size() >= 2) {
      charts.push_back(chart_emax(tmp, s));
    } else if (one) {
      const Axis a = axis_of(s.rec);
      skipped.push_back({"emax_" + label_of(s.rec), "series " + label_of(s.rec) + " (" + series_title(s.rec) +
                                                        "): one run, " + plain_number(one->value * a.scale) + " " +
                                                        a.unit + ", " + one->outcome + ", Ê_max " +
                                                        plain_number(*one->e_max * kE) + " MJ/m²"});
    }
  }
  // The charts of Ê_max,b and Î_max,b (Figures 6 and 7) draw a series only
  // once its search has ended: while it still searches, its bracket is wider
  // than the tolerance and its midpoint not yet the limit load, so a point
  // drawn from it would read as a result. The series table still lists it.
  std::vector<SeriesSummary> ended;
  std::string still_searching;
  for (const auto& s : ss) {
    if (s.rec.ended()) ended.push_back(s);
    else if (s.e_max_b.value || s.i_max_b.value)
      still_searching += (still_searching.empty() ? "" : ", ") + label_of(s.rec);
  }
  const std::string left_out =
      still_searching.empty() ? "" : " Left out while their search goes on: " + still_searching + ".";
  // Figure 6 and its twin: one point per series.
  for (const MetricInfo* m : {&kEMaxB, &kIMaxB}) {
    std::vector<const SeriesSummary*> with;
    for (const auto& s : ended)
      if ((s.*m->member).value) with.push_back(&s);
    if (with.size() >= 2) {
      if (auto c = chart_metric_b(tmp, ended, *m, left_out)) charts.push_back(*c);
    } else if (with.size() == 1) {
      const db::Separation& x = (*with[0]).*m->member;
      skipped.push_back({m->chart, std::string("one series has ") + m->text + ": " + label_of(with[0]->rec) + " (" +
                                       series_title(with[0]->rec) + "), " +
                                       with_uncertainty(*x.value * m->scale, *x.half_gap * m->scale, m->unit) +
                                       (x.overlap ? std::string(" (OVERLAP: ") + m->quantity + " does not separate P from NP)" : "") +
                                       left_out});
    } else if (!still_searching.empty()) {
      skipped.push_back({m->chart, std::string("no series with ") + m->text + " has ended its search yet: " + still_searching +
                                       " still searching"});
    }
  }
  // Figure 7 and the threshold velocity, per curve against wall thickness.
  std::map<std::string, std::vector<std::array<double, 3>>> fig7, fig7_impulse, vlim;
  for (const auto& s : ended) {
    if (s.rec.wall_type == "none" || !s.rec.wall_thickness_m) continue;
    const double t = *s.rec.wall_thickness_m * 1e3;
    if (s.e_max_b.value) fig7[curve_of(s.rec)].push_back({t, *s.e_max_b.value * kE, *s.e_max_b.half_gap * kE});
    if (s.i_max_b.value)
      fig7_impulse[curve_of(s.rec)].push_back(
          {t, *s.i_max_b.value * kIMaxB.scale, *s.i_max_b.half_gap * kIMaxB.scale});
    if (s.rec.variable == "velocity" && s.rec.threshold)
      vlim[curve_of(s.rec)].push_back({t, *s.rec.threshold * 1e-3, s.rec.threshold_uncertainty.value_or(0) * 1e-3});
  }
  auto by_wall = [&](const std::map<std::string, std::vector<std::array<double, 3>>>& rows, Chart c,
                     const std::string& ylabel, const std::string& what, const std::string& unit,
                     const std::string& note = "") {
    if (rows.empty()) return;
    std::size_t most = 0;
    for (const auto& [curve, pts] : rows) {
      std::set<double> ts;
      for (const auto& p : pts) ts.insert(p[0]);
      most = std::max(most, ts.size());
    }
    if (most >= 2) {
      charts.push_back(chart_by_wall(tmp, c, ylabel, rows));
      return;
    }
    std::string text;
    for (const auto& [curve, pts] : rows)
      text += (text.empty() ? "" : "; ") + curve + ": one wall thickness, " + plain_number(pts[0][0]) + " mm, " + what +
              " " + with_uncertainty(pts[0][1], pts[0][2], unit);
    skipped.push_back({c.name, note.empty() ? text : text + "." + note});
  };
  by_wall(fig7,
          {"emax_b_vs_wall", "Ê_{max,b} against wall thickness",
           "Ê_max,b against wall thickness for each wall (a series whose Ê_max does not separate P from NP is "
           "drawn too; the series table flags it)." + left_out},
          "Ê_{max,b} (MJ/m^2)", "Ê_max,b", "MJ/m²", left_out);
  // Figure 7's twin for the impulse: the paper draws Ê_max,b only, and Î_max,b
  // beside it shows whether the other load orders the walls the same way.
  by_wall(fig7_impulse,
          {"imax_b_vs_wall", "Î_{max,b} against wall thickness",
           "Î_max,b against wall thickness for each wall (a series whose Î_max does not separate P from NP is "
           "drawn too; the series table flags it)." + left_out},
          "Î_{max,b} (kN s/m^2)", "Î_max,b", "kN s/m²", left_out);
  by_wall(vlim,
          {"threshold_velocity_vs_wall", "Threshold velocity against wall thickness",
           "Threshold (ballistic-limit) velocity against wall thickness for each wall."},
          "threshold velocity (km/s)", "threshold velocity", "km/s");
  if (auto c = chart_critical_diameter(tmp, ss)) charts.push_back(*c);
  std::string why;
  if (auto c = chart_ballistic_limit(tmp, ss, why)) charts.push_back(*c);
  else if (!why.empty()) skipped.push_back({"threshold_mass_vs_velocity", why});
  for (const auto& s : ss)
    if (auto c = chart_profile(tmp, s)) charts.push_back(*c);
  // Debris-cloud pictures of the runs that bracket each series' limit.
  std::set<std::int64_t> drawn;
  for (const auto& s : ss)
    for (auto [r, what] : {std::pair{&s.min_fail_run, "perforated"}, std::pair{&s.max_safe_run, "not perforated"}})
      if (*r && drawn.insert((*r)->id).second)
        if (auto c = chart_cloud(tmp, **r, what, axis_of(s.rec))) charts.push_back(*c);
  return charts;
}

// The report as sections of paragraphs and tables, rendered to Markdown and
// to HTML by the same order: the design answer first, then the series, the
// resolution checks, the charts (and those not drawn) and the provenance.
struct Section {
  std::string title;
  std::vector<std::string> paragraphs;
  std::vector<TextTable> tables;
  std::vector<std::string> after;  // paragraphs below the tables
};
struct Page {
  std::string title;
  std::vector<Section> sections;
  std::vector<Chart> charts;
  std::vector<std::pair<std::string, std::string>> provenance;
};

// The areal mass of an answer's wall: "4.9 ± 0.3 kg/m²", or "—" where unknown.
std::string areal_mass_text(const DesignAnswer& a) {
  if (!a.covered || !a.density_kg_per_m3) return "—";
  const double m = *a.density_kg_per_m3 * a.thickness_m, u = *a.density_kg_per_m3 * a.uncertainty_m;
  return (a.upper_bound ? "≤ " + plain_number(m) + " kg/m²" : with_uncertainty(m, u, "kg/m²"));
}

Section design_section(const std::vector<DesignAnswer>& answers, const std::optional<Threat>& threat, bool from_study,
                       const std::vector<std::string>& predictions) {
  Section s{"Design answer", {}, {}, {}};
  if (!threat) {
    s.paragraphs.push_back("No threat given: add `threat:` to the study file or pass `--threat velocity=...,mass=...,shield=...`.");
    return s;
  }
  const Threat& t = *threat;
  std::string words;
  if (t.velocity_m_per_s) words += "V = " + plain_number(*t.velocity_m_per_s * 1e-3) + " km/s";
  if (t.projectile_mass_kg_per_m) words += (words.empty() ? "" : ", ") + std::string("m′ = ") + plain_number(*t.projectile_mass_kg_per_m * 10.0) + " g/cm";
  if (t.shield_thickness_m) words += (words.empty() ? "" : ", ") + std::string("H_d = ") + plain_number(*t.shield_thickness_m * 1e3) + " mm";
  s.paragraphs.push_back("Threat" + std::string(from_study ? " (the study's)" : "") + ": " + words +
                         ". Per wall type, the thinnest rear wall the threat does not perforate:");
  TextTable a{{"wall type", "smallest wall thickness not perforated", "areal mass", "from"}, {}};
  const DesignAnswer* lightest = nullptr;
  for (const auto& x : answers) {
    a.rows.push_back({x.wall_type, answer_text(x), areal_mass_text(x), x.how});
    if (x.covered && x.density_kg_per_m3 &&
        (!lightest || *x.density_kg_per_m3 * x.thickness_m < *lightest->density_kg_per_m3 * lightest->thickness_m))
      lightest = &x;
  }
  if (answers.empty()) a.rows.push_back({"—", "not covered by the study (no series with a rear wall)", "—", ""});
  s.tables.push_back(a);
  if (lightest)
    s.after.push_back("Lightest wall that holds: type " + lightest->wall_type + ", " + answer_text(*lightest) + ", " +
                      areal_mass_text(*lightest) + ".");
  if (predictions.empty()) {
    s.after.push_back("No debris-only run of this threat in the study: a `wall_type: none` sweep at it predicts its "
                      "verdict on every wall whose limit is known in debris-only load, without a wall run "
                      "(`whipple predict`).");
  } else {
    s.after.push_back("From the threat's debris-only run, against each wall's limit in debris-only load "
                      "(`whipple predict`):");
    for (const auto& l : predictions) s.after.push_back("- " + l);
  }
  return s;
}

Page make_page(const db::StudyRecord& study, const std::vector<SeriesSummary>& ss, const std::vector<Chart>& charts,
               const std::vector<Skipped>& skipped, const std::vector<DesignAnswer>& answers,
               const std::optional<Threat>& threat, bool from_study, const std::vector<std::string>& predictions,
               const std::vector<std::pair<std::string, std::string>>& prov) {
  Page p;
  p.title = "Ballistic-limit report: " + study.name;
  p.sections.push_back(design_section(answers, threat, from_study, predictions));
  p.sections.push_back({"Series", {}, {series_table(ss)}, {"Tables: [series.csv](series.csv), [runs.csv](runs.csv)"}});
  Section checks{"Resolution checks", {kChecksIntro}, {}, {}};
  const TextTable ct = checks_table(ss);
  if (!ct.rows.empty()) checks.tables.push_back(ct);
  if (const std::string u = unchecked_text(ss); !u.empty()) checks.after.push_back(u);
  p.sections.push_back(checks);
  Section notes{"Charts not drawn", {}, {}, {}};
  if (!skipped.empty()) {
    notes.paragraphs.push_back("A chart whose x axis would hold fewer than two values is given as a row here instead.");
    TextTable t{{"chart", "what the study has"}, {}};
    for (const auto& k : skipped) t.rows.push_back({k.chart, k.what});
    notes.tables.push_back(t);
    p.sections.push_back(notes);
  }
  p.charts = charts;
  p.provenance = prov;
  return p;
}

// [text](target) links of a paragraph as HTML, the rest escaped; `code` as <code>.
std::string html_paragraph(const std::string& md) {
  static const std::regex link(R"(\[([^\]]*)\]\(([^)]*)\)|`([^`]*)`)");
  std::string out;
  auto at = md.cbegin();
  for (std::sregex_iterator it(md.begin(), md.end(), link), end; it != end; ++it) {
    out += html_escape(std::string(at, md.cbegin() + it->position()));
    const auto& m = *it;
    if (m[1].matched) out += "<a href=\"" + html_escape(m[2].str()) + "\">" + html_escape(m[1].str()) + "</a>";
    else out += "<code>" + html_escape(m[3].str()) + "</code>";
    at = md.cbegin() + it->position() + it->length();
  }
  return out + html_escape(std::string(at, md.cend()));
}

std::string markdown_of(const Page& p) {
  std::ostringstream md;
  md << "# " << p.title << "\n\n";
  for (const auto& s : p.sections) {
    md << "## " << s.title << "\n\n";
    for (const auto& x : s.paragraphs) md << x << "\n\n";
    for (const auto& t : s.tables) md << md_table(t) << "\n";
    for (const auto& x : s.after) md << x << "\n\n";
  }
  md << "## Charts\n\n";
  for (const auto& c : p.charts)
    md << "### " << c.name << "\n\n![" << c.name << "](" << c.name << ".png)\n\n" << c.caption << " Files: ["
       << c.name << ".svg](" << c.name << ".svg), [" << c.name << ".gp](" << c.name << ".gp), [" << c.name
       << ".dat](" << c.name << ".dat)\n\n";
  md << "## Provenance\n\n| | |\n|---|---|\n";
  for (const auto& [k, v] : p.provenance) md << "| " << k << " | " << md_escape(v) << " |\n";
  return md.str();
}

std::string html_of(const Page& p) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" << html_escape(p.title)
    << "</title>\n<style>body{font-family:sans-serif;max-width:1000px;margin:auto;"
    << "padding:1em}table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:3px 8px;text-align:left}"
    << "img{max-width:100%}pre{white-space:pre-wrap}</style></head><body>\n<h1>" << html_escape(p.title)
    << "</h1>\n<p><a href=\"report.md\">report.md</a> · <a href=\"series.csv\">series.csv</a> · <a "
    << "href=\"runs.csv\">runs.csv</a></p>\n";
  for (const auto& s : p.sections) {
    h << "<h2>" << html_escape(s.title) << "</h2>\n";
    for (const auto& x : s.paragraphs) h << "<p>" << html_paragraph(x) << "</p>\n";
    for (const auto& t : s.tables) h << html_table(t);
    for (const auto& x : s.after) h << "<p>" << html_paragraph(x) << "</p>\n";
  }
  h << "<h2>Charts</h2>\n";
  for (const auto& c : p.charts)
    h << "<figure><img src=\"" << c.name << ".png\" alt=\"" << html_escape(c.name) << "\"><figcaption>"
      << html_escape(c.caption) << " <a href=\"" << c.name << ".svg\">SVG</a> · <a href=\"" << c.name
      << ".gp\">gnuplot script</a> · <a href=\"" << c.name << ".dat\">data</a></figcaption></figure>\n";
  h << "<h2>Provenance</h2>\n<table>\n";
  for (const auto& [k, v] : p.provenance)
    h << "<tr><th>" << html_escape(k) << "</th><td><pre>" << html_escape(v) << "</pre></td></tr>\n";
  h << "</table>\n</body></html>\n";
  return h.str();
}

}  // namespace

void write_report(const ReportOptions& opt) {
  // Everything that can make the report impossible is checked before a byte is written.
  if (!gnuplot_available()) throw ReportError("gnuplot not found (`gnuplot --version` failed); install gnuplot with the pngcairo terminal");
  if (opt.out_dir.empty()) throw ReportError("--out DIR is required");
  std::optional<db::Store> store;
  try {
    store.emplace(db::Store::open(opt.db_path, db::OpenMode::ReadOnly));
  } catch (const db::Error& e) {
    throw ReportError(e.what());
  }
  const auto studies = store->studies();
  if (studies.empty()) throw ReportError("no study in " + opt.db_path + ": nothing to report");
  const db::StudyRecord* study = nullptr;
  if (opt.study.empty()) {
    if (studies.size() > 1) {
      std::string names;
      for (const auto& s : studies) names += (names.empty() ? "" : ", ") + s.name;
      throw ReportError(opt.db_path + " holds several studies (" + names + "): choose one with --study NAME");
    }
    study = &studies.front();
  } else {
    for (const auto& s : studies)
      if (s.name == opt.study) study = &s;
    if (!study) throw ReportError("no study `" + opt.study + "` in " + opt.db_path);
  }

  std::vector<SeriesSummary> ss;
  std::vector<std::vector<db::RunRecord>> all;
  for (const auto& rec : store->series_of_study(study->id)) {
    all.push_back(store->runs_of_series(rec.id));
    ss.push_back(summarise(rec, all.back(), store->runs_of_series(rec.id, db::RunKind::Check)));
  }
  std::sort(ss.begin(), ss.end(), [](const auto& a, const auto& b) { return a.rec.ordinal < b.rec.ordinal; });
  // The study set beside it, read the same way.
  std::vector<SeriesSummary> other;
  if (!opt.compare_study.empty()) {
    const db::StudyRecord* b = nullptr;
    for (const auto& s : studies)
      if (s.name == opt.compare_study) b = &s;
    if (!b) throw ReportError("no study `" + opt.compare_study + "` (--compare) in " + opt.db_path);
    for (const auto& rec : store->series_of_study(b->id))
      other.push_back(summarise(rec, store->runs_of_series(rec.id), store->runs_of_series(rec.id, db::RunKind::Check)));
    std::sort(other.begin(), other.end(), [](const auto& x, const auto& y) { return x.rec.ordinal < y.rec.ordinal; });
  }
  {
    std::map<std::int64_t, std::vector<db::RunRecord>> by;
    for (std::size_t i = 0; i < all.size(); ++i)
      if (!all[i].empty()) by[all[i].front().series_id] = all[i];
    all.clear();
    for (const auto& s : ss) all.push_back(by[s.rec.id]);
  }

  const fs::path out = fs::absolute(opt.out_dir).lexically_normal();
  const fs::path parent = out.parent_path();
  if (!parent.empty() && !fs::is_directory(parent))
    throw ReportError("the parent of --out, " + parent.string() + ", is not a directory");
  const std::string tag = std::to_string(getpid());
  const fs::path tmp = parent / ("." + out.filename().string() + ".tmp-" + tag);
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  try {
    std::vector<Skipped> skipped;
    const std::vector<Chart> charts = draw_charts(tmp, ss, skipped);

    write_file(tmp / "series.csv", series_csv(ss));
    write_file(tmp / "runs.csv", runs_csv(ss, all));
    const auto prov = provenance(*study, ss, all, opt);
    std::vector<DesignAnswer> answers;
    std::optional<Threat> threat = opt.threat;
    bool from_study = false;
    if (!threat && opt.study_threat) threat = opt.study_threat(*study), from_study = threat.has_value();
    if (threat) answers = design_answers(ss, *threat);
    for (auto& a : answers)
      for (const auto& s : ss)
        if (opt.wall_density && s.rec.wall_type == a.wall_type && !a.density_kg_per_m3)
          a.density_kg_per_m3 = opt.wall_density(s.rec);

    std::vector<std::string> predictions;
    if (threat && opt.threat_predictions) predictions = opt.threat_predictions(*study, *threat);
    Page page = make_page(*study, ss, charts, skipped, answers, threat, from_study, predictions, prov);
    // Side by side: after the design answer.
    const auto pairs = opt.compare_study.empty() ? side_by_side(ss, nullptr, "", "")
                                                 : side_by_side(ss, &other, study->name, opt.compare_study);
    if (pairs || !opt.compare_study.empty()) {
      Section sbs{"Side by side", {}, {}, {}};
      sbs.paragraphs.push_back(
          opt.compare_study.empty()
              ? "Series that differ only in a `set` value (a laminate, say), point by point."
              : "This study's series beside those of study `" + opt.compare_study +
                    "` with the same key, or the same key but for a `set` value, point by point.");
      if (pairs) sbs.tables.push_back(*pairs);
      else sbs.paragraphs.push_back("No series of the two studies pair up (their keys differ in more than a `set` value).");
      page.sections.insert(page.sections.begin() + 1, sbs);
    }
    write_file(tmp / "report.md", markdown_of(page));
    write_file(tmp / "index.html", html_of(page));

    // Into place: an existing DIR is moved aside first and removed after.
    if (fs::exists(out)) {
      const fs::path old = parent / ("." + out.filename().string() + ".old-" + tag);
      fs::remove_all(old);
      fs::rename(out, old);
      fs::rename(tmp, out);
      fs::remove_all(old);
    } else {
      fs::rename(tmp, out);
    }
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
}

}  // namespace whipple::reports
