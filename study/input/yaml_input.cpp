#include "study/input/yaml_input.h"

#include "study/input/study_spec.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace whipple::study {

namespace {

// Read-only lookup: operator[] on a non-const Node would insert the key.
YAML::Node lookup(const YAML::Node& map, const std::string& key) {
  const YAML::Node& c = map;
  return c[key];
}

void collect_subtree(const YAML::Node& n, std::vector<YAML::Node>& out) {
  out.push_back(n);
  if (n.IsSequence()) {
    for (const auto& child : n) collect_subtree(child, out);
  } else if (n.IsMap()) {
    for (const auto& kv : n) {
      out.push_back(kv.first);
      collect_subtree(kv.second, out);
    }
  }
}

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::string cur;
  for (char ch : path) {
    if (ch == '.') { parts.push_back(cur); cur.clear(); }
    else cur += ch;
  }
  parts.push_back(cur);
  return parts;
}

bool is_index(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> map_keys(const YAML::Node& map) {
  std::vector<std::string> keys;
  for (const auto& kv : map)
    if (kv.first.IsScalar()) keys.push_back(kv.first.Scalar());
  return keys;
}

std::vector<std::string> element_names(const YAML::Node& seq) {
  std::vector<std::string> names;
  for (const auto& el : seq)
    if (el.IsMap()) {
      const YAML::Node n = lookup(el, "name");
      if (n.IsDefined() && n.IsScalar()) names.push_back(n.Scalar());
    }
  return names;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (std::tolower(a[i - 1]) == std::tolower(b[j - 1]) ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

}  // namespace

// --- InputFileRecord ----------------------------------------------------------

namespace {
thread_local InputFileRecord* g_open_record = nullptr;
}

InputFileRecord::InputFileRecord() : outer_(g_open_record) { g_open_record = this; }
InputFileRecord::~InputFileRecord() { g_open_record = outer_; }

void InputFileRecord::add(const std::string& path, const std::string& text) {
  files_.emplace_back(path, sha256_hex(text));
  if (outer_) outer_->add(path, text);
}

void InputFileRecord::add_part(const std::string& path, const std::string& name, const std::string& text) {
  parts_.push_back({path, name, sha256_hex(text)});
  if (outer_) outer_->add_part(path, name, text);
}

InputFileRecord* InputFileRecord::current() { return g_open_record; }

// --- YamlDocument -------------------------------------------------------------

YamlDocument YamlDocument::load_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, 0, std::string("cannot read the file: ") + std::strerror(errno));
  std::stringstream text;
  text << in.rdbuf();
  if (g_open_record) g_open_record->add(path, text.str());
  return load_string(text.str(), path);
}

YamlDocument YamlDocument::load_string(const std::string& text, const std::string& name) {
  YamlDocument doc;
  doc.file_ = name;
  try {
    doc.root_ = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(name, e.mark.line + 1, e.mark.column + 1, "YAML syntax: " + e.msg);
  }
  return doc;
}

const YamlDocument::Override* YamlDocument::find_override(const YAML::Node& node) const {
  if (!node.IsDefined()) return nullptr;
  for (auto it = overrides_.rbegin(); it != overrides_.rend(); ++it)
    for (const auto& n : it->nodes)
      if (n.IsDefined() && node.is(n)) return &*it;
  return nullptr;
}

std::string YamlDocument::override_of(const YAML::Node& node) const {
  const Override* o = find_override(node);
  return o ? o->option : std::string();
}

InputError YamlDocument::error_at(const YAML::Mark& mark, const std::string& message) const {
  if (mark.is_null()) return InputError(file_, 0, 0, message);
  return InputError(file_, mark.line + 1, mark.column + 1, message);
}

InputError YamlDocument::error(const YAML::Node& at, const std::string& message) const {
  if (const Override* o = find_override(at))
    return error_at(o->mark, message + " (from --set " + o->option + ")");
  if (!at.IsDefined()) return error_at(YAML::Mark::null_mark(), message);
  return error_at(at.Mark(), message);
}

SourcePosition YamlDocument::position(const YAML::Node& at) const {
  SourcePosition p;
  p.file = file_;
  YAML::Mark mark = YAML::Mark::null_mark();
  if (const Override* o = find_override(at)) {
    mark = o->mark;
    p.note = " (from --set " + o->option + ")";
  } else if (at.IsDefined()) {
    mark = at.Mark();
  }
  if (!mark.is_null()) { p.line = mark.line + 1; p.column = mark.column + 1; }
  return p;
}

void YamlDocument::apply_override(YAML::Node main, const std::string& option) {
  const std::string shown = "--set " + option;
  const auto eq = option.find('=');
  if (eq == std::string::npos || eq == 0)
    fail(main, shown + ": expected KEY=VALUE, e.g. `time.end=4us`");
  const std::string path = trim(option.substr(0, eq));
  const std::string text = option.substr(eq + 1);
  const std::vector<std::string> segments = split_path(path);
  for (const auto& s : segments)
    if (s.empty()) fail(main, shown + ": empty segment in the key `" + path + "`");

  YAML::Node value;
  try {
    value.reset(YAML::Load(text));
  } catch (const YAML::Exception& e) {
    fail(main, shown + ": cannot read the value as YAML: " + e.msg);
  }

  YAML::Node cur = main;
  std::string where = "the top-level mapping";
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const std::string& seg = segments[k];
    const bool last = k + 1 == segments.size();
    if (cur.IsMap()) {
      const YAML::Node child = lookup(cur, seg);
      if (child.IsDefined()) {
        if (last) {
          Override o{option, child.Mark(), {}};
          YAML::Node slot = cur[seg];
          slot = value;
          collect_subtree(value, o.nodes);
          overrides_.push_back(std::move(o));
          return;
        }
        cur.reset(child);  // rebind; `cur = child` would overwrite the node cur refers to
        where = "`" + seg + "`";
        continue;
      }
      if (!last)
        fail(cur, shown + ": " + where + " has no key `" + seg + "`" + did_you_mean(seg, map_keys(cur)));
      // A key the file leaves out: add it; reading the mapping checks it.
      Override o{option, cur.Mark(), {}};
      cur[seg] = value;
      for (const auto& kv : cur)
        if (kv.first.IsScalar() && kv.first.Scalar() == seg) o.nodes.push_back(kv.first);
      collect_subtree(value, o.nodes);
      overrides_.push_back(std::move(o));
      return;
    }
    if (cur.IsSequence()) {
      std::size_t index = cur.size();
      if (is_index(seg)) {
        index = std::stoul(seg);
        if (index >= cur.size())
          fail(cur, shown + ": index " + seg + " is past the end of " + where + " (" +
                        std::to_string(cur.size()) + " entries)");
      } else {
        for (std::size_t i = 0; i < cur.size(); ++i) {
          const YAML::Node el = cur[i];
          if (!el.IsMap()) continue;
          const YAML::Node n = lookup(el, "name");
          if (n.IsDefined() && n.IsScalar() && n.Scalar() == seg) { index = i; break; }
        }
        if (index == cur.size())
          fail(cur, shown + ": " + where + " has no entry named `" + seg + "`" +
                        did_you_mean(seg, element_names(cur)));
      }
      if (last) {
        Override o{option, cur[index].Mark(), {}};
        cur[index] = value;
        collect_subtree(value, o.nodes);
        overrides_.push_back(std::move(o));
        return;
      }
      cur.reset(YAML::Node(cur[index]));
      where = "`" + seg + "`";
      continue;
    }
    fail(cur, shown + ": " + where + " is a single value; it has no `" + seg + "`");
  }
}

// --- scalars ------------------------------------------------------------------

std::string describe_node(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsSequence()) return "a sequence";
  if (node.IsMap()) return "a mapping";
  return "`" + node.Scalar() + "`";
}

double read_quantity(const YamlDocument& doc, const YAML::Node& node, const units::QuantityKind& kind) {
  if (!node.IsDefined() || !node.IsScalar())
    doc.fail(node, "expected " + std::string(kind.description) + ", got " + describe_node(node));
  try {
    return units::parse_quantity(node.Scalar(), kind);
  } catch (const units::UnitError& e) {
    doc.fail(node, e.what());
  }
}

std::string read_string(const YamlDocument& doc, const YAML::Node& node, const std::string& what) {
  if (!node.IsDefined() || !node.IsScalar() || node.Scalar().empty())
    doc.fail(node, "expected " + what + ", got " + describe_node(node));
  return node.Scalar();
}

bool read_bool(const YamlDocument& doc, const YAML::Node& node) {
  if (node.IsDefined() && node.IsScalar()) {
    bool b;
    if (YAML::convert<bool>::decode(node, b)) return b;
  }
  doc.fail(node, "expected true or false, got " + describe_node(node));
}

long read_integer(const YamlDocument& doc, const YAML::Node& node) {
  if (node.IsDefined() && node.IsScalar()) {
    const std::string& s = node.Scalar();
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (!s.empty() && end && *end == '\0' && errno == 0) return v;
  }
  doc.fail(node, "expected an integer, got " + describe_node(node));
}

std::array<double, 2> read_pair(const YamlDocument& doc, const YAML::Node& node,
                                const units::QuantityKind& kind, const std::string& what) {
  if (!node.IsDefined() || !node.IsSequence() || node.size() != 2)
    doc.fail(node, "expected " + what + " as `[a, b]`, two values each " +
                       std::string(kind.description) + ", got " + describe_node(node));
  return {read_quantity(doc, node[0], kind), read_quantity(doc, node[1], kind)};
}

std::string closest_match(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) { best_d = d; best = c; }
  }
  // A typo changes a few letters; a different word changes most of them.
  const std::size_t limit = std::max<std::size_t>(1, std::min(word.size(), best.size()) / 3 + 1);
  return best_d <= limit && best_d > 0 ? best : std::string();
}

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string m = closest_match(word, candidates);
  return m.empty() ? std::string() : " (did you mean `" + m + "`?)";
}

// --- MapReader ----------------------------------------------------------------

MapReader::MapReader(const YamlDocument& doc, YAML::Node node, std::string what)
    : doc_(doc), node_(node), what_(std::move(what)) {
  if (!node_.IsDefined() || !node_.IsMap())
    doc_.fail(node_, "expected " + what_ + " to be a mapping of `key: value`, got " + describe_node(node_));
}

bool MapReader::has(const std::string& key) {
  known_.insert(key);
  const YAML::Node n = lookup(node_, key);
  return n.IsDefined() && !n.IsNull();
}

YAML::Node MapReader::get(const std::string& key) {
  known_.insert(key);
  return lookup(node_, key);
}

YAML::Node MapReader::require(const std::string& key) {
  YAML::Node n = get(key);
  if (!n.IsDefined() || n.IsNull()) {
    if (n.IsDefined()) doc_.fail(n, "`" + key + "` in " + what_ + " has no value");
    doc_.fail(node_, what_ + " needs the key `" + key + "`");
  }
  return n;
}

YAML::Node MapReader::key_node(const std::string& key) const {
  for (const auto& kv : node_)
    if (kv.first.IsScalar() && kv.first.Scalar() == key) return kv.first;
  return node_;
}

double MapReader::quantity(const std::string& key, const units::QuantityKind& kind) {
  return read_quantity(doc_, require(key), kind);
}

double MapReader::quantity(const std::string& key, const units::QuantityKind& kind, double fallback) {
  return has(key) ? read_quantity(doc_, get(key), kind) : fallback;
}

double MapReader::positive(const std::string& key, const units::QuantityKind& kind) {
  const YAML::Node n = require(key);
  const double v = read_quantity(doc_, n, kind);
  if (!(v > 0)) doc_.fail(n, "`" + key + "` must be positive, got " + describe_node(n));
  return v;
}

double MapReader::positive(const std::string& key, const units::QuantityKind& kind, double fallback) {
  return has(key) ? positive(key, kind) : fallback;
}

std::string MapReader::string(const std::string& key) {
  return read_string(doc_, require(key), "a name or text for `" + key + "`");
}

std::string MapReader::string(const std::string& key, const std::string& fallback) {
  return has(key) ? string(key) : fallback;
}

bool MapReader::boolean(const std::string& key, bool fallback) {
  return has(key) ? read_bool(doc_, get(key)) : fallback;
}

long MapReader::integer(const std::string& key, long fallback) {
  return has(key) ? read_integer(doc_, get(key)) : fallback;
}

std::array<double, 2> MapReader::pair(const std::string& key, const units::QuantityKind& kind) {
  return read_pair(doc_, require(key), kind, "`" + key + "`");
}

std::array<double, 2> MapReader::interval(const std::string& key, const units::QuantityKind& kind) {
  const YAML::Node n = require(key);
  const auto v = read_pair(doc_, n, kind, "an interval `" + key + "`");
  if (!(v[1] > v[0]))
    doc_.fail(n, "the interval `" + key + "` must have its second value larger than its first");
  return v;
}

int MapReader::choice(const std::string& key, const std::vector<std::string>& choices, int fallback) {
  if (!has(key)) return fallback;
  const YAML::Node n = get(key);
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  if (n.IsScalar())
    for (std::size_t i = 0; i < choices.size(); ++i)
      if (n.Scalar() == choices[i]) return static_cast<int>(i);
  const std::string hint = n.IsScalar() ? did_you_mean(n.Scalar(), choices) : std::string();
  doc_.fail(n, "`" + key + "` must be one of " + list + ", got " + describe_node(n) + hint);
}

void MapReader::finish() const {
  std::set<std::string> seen;
  std::vector<std::string> known(known_.begin(), known_.end());
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) doc_.fail(kv.first, "keys of " + what_ + " must be plain names");
    const std::string& key = kv.first.Scalar();
    if (!seen.insert(key).second) doc_.fail(kv.first, "duplicate key `" + key + "` in " + what_);
    if (known_.count(key)) continue;
    doc_.fail(kv.first, "unknown key `" + key + "` in " + what_ + did_you_mean(key, known));
  }
}

}  // namespace whipple::study
