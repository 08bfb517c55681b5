#pragma once
// Materials from YAML (templates/materials.yaml): every value with its unit,
// converted to SI into solver::Material. See docs/input.md "Materials".
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "solver/materials/material.h"
#include "study/input/yaml_input.h"

namespace whipple::study {

struct MaterialLibrary {
  std::string file;
  std::vector<solver::Material> materials;  // in file order
  std::vector<YAML::Mark> marks;            // where each is defined

  // Index of the material called `name`, or -1.
  int find(const std::string& name) const;
  std::vector<std::string> names() const;
};

// templates/materials.yaml of the source tree.
std::string default_materials_path();

// A file whose single top-level key is `materials:`. `overrides` are --set
// options whose path starts with `materials.`, applied to it before it is read.
MaterialLibrary load_material_library(const std::string& path, const std::vector<std::string>& overrides = {});
// The `materials` key of a scenario's mapping: an inline mapping, a file
// (relative to the scenario), or templates/materials.yaml when absent; a
// file takes the document's material_overrides().
MaterialLibrary read_scenario_materials(const YamlDocument& doc, MapReader& scenario);
// The `materials:` mapping of a document (name -> definition).
MaterialLibrary read_material_library(const YamlDocument& doc, const YAML::Node& materials);
// One definition.
solver::Material read_material(const YamlDocument& doc, const std::string& name,
                               const YAML::Node& definition);

}  // namespace whipple::study
