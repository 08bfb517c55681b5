// The data flow of docs/design.md "Folders and what they may include",
// enforced: every #include "..." of the product's sources names a folder its
// own folder may depend on. A new include against the flow fails here with
// the file, the line and the rule it breaks.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

// Folder → the folders (prefixes) it may include from. A folder not listed
// under a prefix of another inherits nothing: each is listed in full.
const std::vector<std::pair<std::string, std::vector<std::string>>> kRules = {
    {"solver/", {"solver/"}},
    {"db/", {"db/"}},
    {"reports/", {"reports/", "db/"}},
    {"study/input/", {"study/input/", "solver/", "db/"}},
    {"study/executors/", {"study/executors/", "study/input/", "solver/", "db/"}},
    {"study/search/", {"study/search/", "study/executors/", "study/input/", "solver/", "db/"}},
    {"study/cli/", {"study/cli/", "study/search/", "study/executors/", "study/input/", "solver/", "db/", "reports/"}},
};

const std::pair<std::string, std::vector<std::string>>* rule_for(const std::string& file) {
  for (const auto& rule : kRules)
    if (file.rfind(rule.first, 0) == 0) return &rule;
  return nullptr;
}

const std::vector<std::string>* allowed_for(const std::string& file) {
  const auto* rule = rule_for(file);
  return rule ? &rule->second : nullptr;
}

struct Include {
  std::string file;
  int line;
  std::string target;
};

std::vector<Include> product_includes(const fs::path& root, std::vector<std::string>& unruled) {
  std::vector<Include> out;
  const std::regex quoted(R"re(^\s*#\s*include\s+"([^"]+)")re");
  for (const char* top : {"solver", "db", "reports", "study"}) {
    for (const auto& e : fs::recursive_directory_iterator(root / top)) {
      if (!e.is_regular_file()) continue;
      const auto ext = e.path().extension();
      if (ext != ".h" && ext != ".cpp") continue;
      const std::string rel = fs::relative(e.path(), root).generic_string();
      if (!allowed_for(rel)) unruled.push_back(rel);
      std::ifstream in(e.path());
      std::string text;
      int n = 0;
      while (std::getline(in, text)) {
        ++n;
        std::smatch m;
        if (std::regex_search(text, m, quoted)) out.push_back({rel, n, m[1]});
      }
    }
  }
  return out;
}

}  // namespace

TEST(IncludeRules, EveryProductIncludeFollowsTheDataFlow) {
  std::vector<std::string> unruled;
  const auto includes = product_includes(WHIPPLE_TEST_SOURCE_DIR, unruled);
  // The scan saw the tree (228 includes when this was written).
  EXPECT_GT(includes.size(), 150u);
  EXPECT_TRUE(unruled.empty()) << "a source outside every rule's folder: " << unruled.front()
                               << " (add its folder to kRules and docs/design.md)";
  std::map<std::string, int> per_folder;
  for (const Include& inc : includes) {
    const auto* allowed = allowed_for(inc.file);
    ASSERT_NE(allowed, nullptr) << inc.file;
    // A header next to the file (same folder, no path) is always fine.
    if (inc.target.find('/') == std::string::npos) continue;
    bool ok = false;
    for (const auto& prefix : *allowed) ok = ok || inc.target.rfind(prefix, 0) == 0;
    EXPECT_TRUE(ok) << inc.file << ":" << inc.line << ": includes \"" << inc.target
                    << "\", against docs/design.md \"Folders and what they may include\"";
    ++per_folder[rule_for(inc.file)->first];
  }
  for (const char* f : {"solver/", "db/", "reports/", "study/input/", "study/search/", "study/executors/",
                        "study/cli/"})
    EXPECT_GT(per_folder[f], 0) << "no include seen in " << f;
}

TEST(IncludeRules, TheRuleCatchesAnIncludeAgainstTheFlow) {
  // The check itself: the solver may not include the store, the store no
  // solver, the input no search.
  auto breaks = [](const std::string& file, const std::string& target) {
    const auto* allowed = allowed_for(file);
    for (const auto& prefix : *allowed)
      if (target.rfind(prefix, 0) == 0) return false;
    return true;
  };
  EXPECT_TRUE(breaks("solver/simulation.cpp", "db/store.h"));
  EXPECT_TRUE(breaks("solver/simulation.cpp", "study/input/units.h"));
  EXPECT_TRUE(breaks("db/store.cpp", "solver/simulation.h"));
  EXPECT_TRUE(breaks("study/input/study_spec.h", "study/search/threshold_search.h"));
  EXPECT_TRUE(breaks("study/search/planner.cpp", "study/cli/progress.h"));
  EXPECT_FALSE(breaks("study/cli/cli.cpp", "study/search/planner.h"));
  EXPECT_FALSE(breaks("reports/report.cpp", "db/store.h"));
}
