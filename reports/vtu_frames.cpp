#include "reports/vtu_frames.h"

#include <cstring>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

namespace whipple::reports {

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw FrameError("cannot read " + p.string());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool little_endian_host() {
  const std::uint16_t one = 1;
  std::uint8_t first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

}  // namespace

std::vector<FrameRef> read_frame_index(const fs::path& run_dir) {
  const fs::path pvd = run_dir / "particles.pvd";
  std::vector<FrameRef> frames;
  if (!fs::exists(pvd)) return frames;
  const std::string text = slurp(pvd);
  const std::regex entry(R"re(<DataSet\s+timestep="([^"]+)"[^>]*\sfile="([^"]+)")re");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), entry); it != std::sregex_iterator(); ++it) {
    FrameRef f;
    f.time_s = std::stod((*it)[1]);
    f.file = (run_dir / std::string((*it)[2])).lexically_normal();
    frames.push_back(f);
  }
  return frames;
}

CloudFrame read_frame(const FrameRef& ref) {
  const std::string text = slurp(ref.file);
  const std::string where = ref.file.string() + ": ";
  if (text.find("header_type=\"UInt64\"") == std::string::npos)
    throw FrameError(where + "not a frame of whipple's VTK writer (UInt64 headers expected)");
  const bool little = text.find("byte_order=\"LittleEndian\"") != std::string::npos;
  if (little != little_endian_host()) throw FrameError(where + "written with the other byte order");
  const std::regex piece(R"re(NumberOfPoints="(\d+)")re");
  std::smatch m;
  if (!std::regex_search(text, m, piece)) throw FrameError(where + "no NumberOfPoints");
  const std::size_t n = std::stoull(m[1]);

  // Offsets of the arrays by name, into the appended block after `_`.
  std::map<std::string, std::pair<std::string, std::uint64_t>> arrays;  // name -> (type, offset)
  const std::regex decl(R"re(<DataArray type="(\w+)" Name="(\w+)"[^>]*format="appended" offset="(\d+)")re");
  const std::size_t appended = text.find("<AppendedData encoding=\"raw\">");
  if (appended == std::string::npos) throw FrameError(where + "no raw AppendedData");
  const std::string header = text.substr(0, appended);
  for (auto it = std::sregex_iterator(header.begin(), header.end(), decl); it != std::sregex_iterator(); ++it)
    arrays[(*it)[2]] = {(*it)[1], std::stoull((*it)[3])};
  const std::size_t base = text.find('_', appended);
  if (base == std::string::npos) throw FrameError(where + "no start of the appended data");

  auto block = [&](const std::string& name, const std::string& type, std::size_t bytes) -> const char* {
    const auto a = arrays.find(name);
    if (a == arrays.end()) throw FrameError(where + "no array `" + name + "`");
    if (a->second.first != type) throw FrameError(where + "array `" + name + "` is " + a->second.first);
    const std::size_t at = base + 1 + a->second.second;
    std::uint64_t count = 0;
    if (at + sizeof count > text.size()) throw FrameError(where + "truncated at `" + name + "`");
    std::memcpy(&count, text.data() + at, sizeof count);
    if (count != bytes || at + sizeof count + bytes > text.size())
      throw FrameError(where + "array `" + name + "` has the wrong size (truncated file?)");
    return text.data() + at + sizeof count;
  };

  CloudFrame f;
  f.time_s = ref.time_s;
  const char* pts = block("points", "Float64", 24 * n);
  f.x.resize(n);
  f.y.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::memcpy(&f.x[i], pts + 24 * i, 8);
    std::memcpy(&f.y[i], pts + 24 * i + 8, 8);
  }
  auto ints = [&](const char* name, std::vector<std::int32_t>& v) {
    v.resize(n);
    if (n) std::memcpy(v.data(), block(name, "Int32", 4 * n), 4 * n);
  };
  ints("material", f.material);
  ints("body", f.body);
  ints("flags", f.flags);
  return f;
}

}  // namespace whipple::reports
