/// @file loader_parts.hpp
/// Internal to resbed_core: the parts of the scenario loader (loader.cpp
/// puts them together). The format is documented in docs/scenarios.md.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "resbed/scenario.hpp"
#include "resbed/spec/node.hpp"
#include "resbed/spec/writer.hpp"

namespace resbed::loader {

/// `topology:` (adjacency | laplacian | ring) -> adjacency a_ij.
Eigen::MatrixXd parse_topology(const spec::Node& n);

/// `attacks:` against the scenario's links (sc.links() must be final).
void parse_attacks(const spec::Node* n, Scenario& sc);
void write_attacks(spec::Writer& w, const std::vector<AttackSpec>& attacks);

/// The folder of a file path, with its trailing '/' ("" for a bare name).
std::string folder_of(const std::string& path);

/// The scenario tree with `extends:` resolved and the overrides applied
/// (`gains_file:` still a key).
spec::Node merged_tree(const std::string& path, const std::vector<std::string>& overrides);

/// `gains_file: FILE` applied to the tree and the key removed (gains_file.cpp).
void apply_gains_file(spec::Node& root, const std::string& scenario_path);
/// Removes a top-level key if present.
void remove_key(spec::Node& root, const std::string& key);

}  // namespace resbed::loader
