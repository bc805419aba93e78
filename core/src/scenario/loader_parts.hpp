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
void write_attacks(spec::Writer& w, const Scenario& sc);

/// `network:` and `hosts:` (deployment.cpp; sc.agents must be final).
void parse_deployment(const spec::Node* network, const spec::Node* hosts, const spec::Node* processes, Scenario& sc);
/// Written only when not the default (loopback, one host).
void write_deployment(spec::Writer& w, const DeploymentSpec& deployment);

/// The folder of a file path, with its trailing '/' ("" for a bare name).
std::string folder_of(const std::string& path);

/// The path a file-name value (`extends:`, `gains_file:`) refers to, relative
/// to the folder of `referring_file`; a value that is no usable path (empty,
/// a NUL byte, too long) throws ScenarioError at the value, under `key`.
std::string referenced_path(const spec::Node& value, const std::string& key, const std::string& referring_file);
/// Reads and parses the file `path` named by `value`; a file that cannot be
/// read (missing, a directory, a FIFO, a device, too large) throws
/// ScenarioError at the value, under `key`, calling it a `what`.
spec::Node parse_referenced_file(const spec::Node& value, const std::string& key, const std::string& path,
                                 const std::string& what);

/// The scenario tree with `extends:` resolved and the overrides applied
/// (`gains_file:` still a key).
spec::Node merged_tree(const std::string& path, const std::vector<std::string>& overrides);

/// `gains_file: FILE` applied to the tree and the key removed (gains_file.cpp).
void apply_gains_file(spec::Node& root, const std::string& scenario_path);
/// Removes a top-level key if present.
void remove_key(spec::Node& root, const std::string& key);

}  // namespace resbed::loader
