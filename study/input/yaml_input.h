#pragma once
// Reading YAML input with positions: a document that remembers which of its
// nodes came from `--set key=value` options, a mapping reader that converts
// quantities with units, checks types and reports unknown keys (with a "did
// you mean"), and the override mechanism itself. Every error is an InputError
// at the node's file position; an error in an overridden value is reported at
// the position of the value it replaced and names the option.
#include <array>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "study/input/input_error.h"
#include "study/input/units.h"

namespace whipple::study {

// A resolved input position, kept after the YAML tree is gone (to report an
// error found later, e.g. by the solver's geometry checks).
struct SourcePosition {
  std::string file;
  int line = 0, column = 0;  // 1-based; 0 = unknown
  std::string note;          // " (from --set ...)" when the value came from an option
  InputError error(const std::string& message) const {
    return InputError(file, line, column, message + note);
  }
};

// Every file YamlDocument::load_file reads while a record is open (on this
// thread), with the SHA-256 of its contents: what a run was made of, so a
// checkpoint can tell whether its scenario is still the same.
class InputFileRecord {
 public:
  InputFileRecord();
  ~InputFileRecord();
  InputFileRecord(const InputFileRecord&) = delete;
  InputFileRecord& operator=(const InputFileRecord&) = delete;
  // (path, SHA-256 hex of the contents), in reading order.
  const std::vector<std::pair<std::string, std::string>>& files() const { return files_; }
  void add(const std::string& path, const std::string& text);

  // A named part of a file read above (a material of a materials file), with
  // the SHA-256 of its own text: a run that uses only some parts of a file is
  // made of those parts, not of the whole file (scenario_fingerprint).
  struct Part {
    std::string file, name, digest;
  };
  const std::vector<Part>& parts() const { return parts_; }
  void add_part(const std::string& path, const std::string& name, const std::string& text);
  // The record open on this thread, or nullptr.
  static InputFileRecord* current();

 private:
  std::vector<std::pair<std::string, std::string>> files_;
  std::vector<Part> parts_;
  InputFileRecord* outer_;
};

class YamlDocument {
 public:
  // Loads a file; a missing file or a YAML syntax error is an InputError.
  static YamlDocument load_file(const std::string& path);
  // Parses text as if it were the file `name` (tests, generated input).
  static YamlDocument load_string(const std::string& text, const std::string& name);

  const std::string& file() const { return file_; }
  YAML::Node root() const { return root_; }

  // Applies one `key=value` option to `main`, a mapping of this document.
  // The key is a dotted path: mapping keys, sequence indices (`bodies.0`) or,
  // in a sequence of mappings, the element whose `name` is the segment
  // (`bodies.projectile`). Every segment but the last must exist; the last
  // may name a key the mapping leaves out (it is then checked like any key
  // when the mapping is read). The value is parsed as YAML, so
  // `[0 m/s, -3 km/s]` is a sequence. A bad path is an error naming the option.
  void apply_override(YAML::Node main, const std::string& option);
  void apply_overrides(YAML::Node main, const std::vector<std::string>& options) {
    for (const auto& o : options) apply_override(main, o);
  }

  // The error for node `at` (its position, or the replaced value's position
  // and the option's text when it came from --set).
  InputError error(const YAML::Node& at, const std::string& message) const;
  [[noreturn]] void fail(const YAML::Node& at, const std::string& message) const {
    throw error(at, message);
  }
  InputError error_at(const YAML::Mark& mark, const std::string& message) const;
  SourcePosition position(const YAML::Node& at) const;

  // The --set option a node came from, or empty.
  std::string override_of(const YAML::Node& node) const;

  // `--set materials.NAME...` options for a scenario whose materials live in
  // a file of their own: that file takes them when it is read
  // (read_scenario_materials).
  const std::vector<std::string>& material_overrides() const { return material_overrides_; }
  void set_material_overrides(std::vector<std::string> o) { material_overrides_ = std::move(o); }

 private:
  struct Override {
    std::string option;
    YAML::Mark mark;                 // where the replaced value (or its parent) is in the file
    std::vector<YAML::Node> nodes;   // the inserted subtree (and a new key, if one was made)
  };
  const Override* find_override(const YAML::Node& node) const;

  std::string file_;
  YAML::Node root_;
  std::vector<Override> overrides_;
  std::vector<std::string> material_overrides_;
};

// "a sequence", "a mapping", "`text`", "nothing" — what a node is, for errors.
std::string describe_node(const YAML::Node& node);

// Scalars with checked types.
double read_quantity(const YamlDocument& doc, const YAML::Node& node, const units::QuantityKind& kind);
std::string read_string(const YamlDocument& doc, const YAML::Node& node, const std::string& what);
bool read_bool(const YamlDocument& doc, const YAML::Node& node);
long read_integer(const YamlDocument& doc, const YAML::Node& node);
// A two-element sequence of quantities: `[a, b]`.
std::array<double, 2> read_pair(const YamlDocument& doc, const YAML::Node& node,
                                const units::QuantityKind& kind, const std::string& what);

// The closest of `candidates` to `word` when it is plausibly a typo, else empty.
std::string closest_match(const std::string& word, const std::vector<std::string>& candidates);
// " (did you mean `x`?)" or "".
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

// Reads one YAML mapping. Every key asked for (present or not) is known; at
// finish(), a present key that was never asked for is an error, with the
// closest known key as a suggestion. `what` names the mapping in messages
// ("`time`", "body `shield`").
class MapReader {
 public:
  MapReader(const YamlDocument& doc, YAML::Node node, std::string what);

  bool has(const std::string& key);
  // The value, or an undefined node when absent.
  YAML::Node get(const std::string& key);
  // The value; absent is an error at the mapping.
  YAML::Node require(const std::string& key);

  double quantity(const std::string& key, const units::QuantityKind& kind);
  double quantity(const std::string& key, const units::QuantityKind& kind, double fallback);
  // Required and > 0.
  double positive(const std::string& key, const units::QuantityKind& kind);
  double positive(const std::string& key, const units::QuantityKind& kind, double fallback);
  std::string string(const std::string& key);
  std::string string(const std::string& key, const std::string& fallback);
  bool boolean(const std::string& key, bool fallback);
  long integer(const std::string& key, long fallback);
  std::array<double, 2> pair(const std::string& key, const units::QuantityKind& kind);
  // [a, b] with b > a.
  std::array<double, 2> interval(const std::string& key, const units::QuantityKind& kind);
  // One of `choices`; the index of the one given.
  int choice(const std::string& key, const std::vector<std::string>& choices, int fallback);

  // Marks a key as known without reading it (read elsewhere).
  void allow(const std::string& key) { known_.insert(key); }
  // Unknown or duplicate keys are errors.
  void finish() const;

  const YAML::Node& node() const { return node_; }
  const YamlDocument& doc() const { return doc_; }
  const std::string& what() const { return what_; }
  // The key node of `key` (for errors about the key itself), or the mapping.
  YAML::Node key_node(const std::string& key) const;
  [[noreturn]] void fail(const YAML::Node& at, const std::string& message) const { doc_.fail(at, message); }

 private:
  const YamlDocument& doc_;
  YAML::Node node_;
  std::string what_;
  std::set<std::string> known_;
};

}  // namespace whipple::study
