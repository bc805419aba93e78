/// @file extends.cpp
/// `extends: BASE` and `--set` overrides: the scenario tree before validation.
#include <algorithm>
#include <filesystem>

#include "loader_parts.hpp"
#include "resbed/errors.hpp"

namespace resbed::loader {

using spec::Node;

std::string folder_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

void remove_key(Node& root, const std::string& key) {
  if (!root.is_map()) return;
  for (size_t i = 0; i < root.keys.size(); ++i)
    if (root.keys[i] == key) {
      root.keys.erase(root.keys.begin() + static_cast<long>(i));
      root.values.erase(root.values.begin() + static_cast<long>(i));
      return;
    }
}

namespace {

/// `extends: BASE` (path relative to the extending file's folder): the file
/// is deep-merged over BASE (itself possibly extending another file). Maps
/// merge key by key; any other value (lists, scalars) replaces the base's.
Node resolve_extends(Node root, const std::string& path, std::vector<std::string>& chain) {
  if (!root.is_map()) return root;
  const Node* ext = root.find("extends");
  if (ext == nullptr) return root;
  if (!ext->is_scalar() || ext->scalar.empty())
    throw ScenarioError(ext->file, ext->line, "extends", "expected a scenario file name, got " + ext->describe());
  const std::string base_path = ext->scalar[0] == '/' ? ext->scalar : folder_of(path) + ext->scalar;
  const std::string canonical = std::filesystem::weakly_canonical(base_path).string();
  if (std::find(chain.begin(), chain.end(), canonical) != chain.end()) {
    std::string cycle;
    for (const auto& c : chain) cycle += c + " -> ";
    throw ScenarioError(ext->file, ext->line, "extends", "cyclic extends: " + cycle + canonical);
  }
  if (!std::filesystem::is_regular_file(base_path))
    throw ScenarioError(ext->file, ext->line, "extends", "no such scenario file '" + base_path + "'");
  chain.push_back(canonical);
  Node base = resolve_extends(spec::parse_yaml_file(base_path), base_path, chain);
  remove_key(root, "extends");
  if (!base.is_map()) throw ScenarioError(base_path, base.line, "", "the extended scenario must be a map, got " + base.describe());
  return spec::deep_merge(base, root);
}

}  // namespace

Node merged_tree(const std::string& path, const std::vector<std::string>& overrides) {
  std::vector<std::string> chain{std::filesystem::weakly_canonical(path).string()};
  Node root = resolve_extends(spec::parse_yaml_file(path), path, chain);
  for (const auto& o : overrides) {
    if (!root.is_map() && !root.is_null()) break;  // the loader reports the bad root
    spec::apply_override(root, o);
  }
  return root;
}

}  // namespace resbed::loader
