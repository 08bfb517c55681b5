#pragma once
// Reading a whole file in tests (results, reports, logs).
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace whipple::test_support {

// The file's bytes; empty if it cannot be read (the test's assertions on the
// content then fail with it shown).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace whipple::test_support
