/// @file extends.cpp
/// `extends: BASE` and `--set` overrides: the scenario tree before validation.
#include <algorithm>
#include <filesystem>

#include "loader_parts.hpp"
#include "resbed/errors.hpp"
#include "resbed/spec/limits.hpp"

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

std::string referenced_path(const Node& value, const std::string& key, const std::string& referring_file) {
  if (!value.is_scalar() || value.scalar.empty() || !value.tag.empty())
    throw ScenarioError(value.file, value.line, key, "expected a file name, got " + value.describe());
  const std::string& written = value.scalar;
  if (const std::string why = spec::path_problem(written); !why.empty())
    throw ScenarioError(value.file, value.line, key, why);
  const std::string path = written[0] == '/' ? written : folder_of(referring_file) + written;
  if (const std::string why = spec::path_problem(path); !why.empty())
    throw ScenarioError(value.file, value.line, key, why + " after joining it to the folder of " +
                                                         spec::printable(referring_file));
  return path;
}

Node parse_referenced_file(const Node& value, const std::string& key, const std::string& path, const std::string& what) {
  std::string text;
  try {
    text = spec::read_input_file(path);
  } catch (const spec::InputFileError& e) {
    using P = spec::InputFileError::Problem;
    const std::string quoted = "'" + spec::printable(path) + "'";
    throw ScenarioError(value.file, value.line, key,
                        e.problem() == P::kMissing     ? "no such " + what + " " + quoted
                        : e.problem() == P::kDirectory ? quoted + " is a directory, not a " + what
                                                       : quoted + " " + e.detail());
  }
  return spec::parse_yaml(text, path);
}

namespace {

/// A file system identity of `path` for cycle detection: its canonical form
/// if it has one, else the path as written (never throws).
std::string identity(const std::string& path) {
  std::error_code ec;
  const std::filesystem::path canonical = std::filesystem::canonical(path, ec);
  return ec ? path : canonical.string();
}

/// `extends: BASE` (path relative to the extending file's folder): the file
/// is deep-merged over BASE (itself possibly extending another file). Maps
/// merge key by key; any other value (lists, scalars) replaces the base's.
Node resolve_extends(Node root, const std::string& path, std::vector<std::string>& chain) {
  if (!root.is_map()) return root;
  const Node* ext = root.find("extends");
  if (ext == nullptr) return root;
  const std::string base_path = referenced_path(*ext, "extends", path);
  const std::string id = identity(base_path);
  if (std::find(chain.begin(), chain.end(), id) != chain.end()) {
    std::string cycle;
    for (const auto& c : chain) cycle += spec::printable(c) + " -> ";
    throw ScenarioError(ext->file, ext->line, "extends", "cyclic extends: " + cycle + spec::printable(id));
  }
  if (chain.size() >= spec::limits::kExtendsChain)
    throw ScenarioError(ext->file, ext->line, "extends",
                        "extends chain longer than " + std::to_string(spec::limits::kExtendsChain) + " files");
  Node parsed = parse_referenced_file(*ext, "extends", base_path, "scenario file");
  if (!parsed.is_map())
    throw ScenarioError(ext->file, ext->line, "extends",
                        "'" + spec::printable(base_path) + "' is not a scenario map (its top level is " +
                            (parsed.is_null()     ? "empty"
                             : parsed.is_scalar() ? "a string"
                                                  : "a list") +
                            ")");
  chain.push_back(id);
  Node base = resolve_extends(std::move(parsed), base_path, chain);
  remove_key(root, "extends");
  return spec::deep_merge(base, root);
}

}  // namespace

Node merged_tree(const std::string& path, const std::vector<std::string>& overrides) {
  std::vector<std::string> chain{identity(path)};
  Node root = resolve_extends(spec::parse_yaml_file(path), path, chain);
  for (const auto& o : overrides) {
    if (!root.is_map() && !root.is_null()) break;  // the loader reports the bad root
    spec::apply_override(root, o);
  }
  return root;
}

}  // namespace resbed::loader
