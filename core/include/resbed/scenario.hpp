/// @file scenario.hpp
/// The scenario model: everything a run needs, parsed from YAML and fully
/// validated by load_scenario() before any process starts. Every process of
/// a run loads the same resolved scenario file, so they all agree on sizes,
/// links and seeds. Matrices are Eigen; times are seconds.
///
/// The generic parts (timing, topology, links, attacks, recording, lockstep)
/// are plain structs. What a plant model, an agent algorithm or a design
/// needs is its kind's own spec, held in an AnySpec and defined, parsed and
/// written by the kind (registry.hpp); the loader reads a plant only through
/// its PlantDescriptor.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "resbed/security.hpp"
#include "resbed/attack_spec.hpp"
#include "resbed/deployment_spec.hpp"
#include "resbed/integrator_spec.hpp"
#include "resbed/link.hpp"
#include "resbed/plant_descriptor.hpp"
#include "resbed/spec/any_spec.hpp"
#include "resbed/spec/node.hpp"

namespace resbed {

/// The plant process' configuration (`plant:`).
struct PlantSpec {
  std::string model;          ///< plant kind
  IntegratorSpec integrator;  ///< CVODE settings of the plant (`plant.integrator`)
  AnySpec spec;               ///< the kind's own spec
  PlantDescriptor descriptor; ///< computed by the kind from `spec`
  /// `plant.agents_model`: the plant kind (and its spec) the agents are
  /// designed with, when the plant is one they cannot read (an FMU); its
  /// inputs and sensors match `descriptor`. "" and empty: none.
  std::string agents_model;
  AnySpec agents_model_spec;

  template <class T>
  const T& as() const {
    return spec.as<T>();
  }
  template <class T>
  T& as_mut() {
    return spec.as_mut<T>();
  }
};

/// Network graph: a_ij > 0 means agent i receives from agent j.
struct TopologySpec {
  Eigen::MatrixXd adjacency;  ///< N x N, zero diagonal, a_ij >= 0
};

/// An actuation channel an agent drives (`actuations:`). The agent's
/// algorithm computes u_k for it; if it does not, `nominal` is sent.
struct ActuationSpec {
  int channel = -1;        ///< plant input channel
  Eigen::VectorXd nominal; ///< the channel's size; default zero
};

struct AgentSpec {
  int id = 0;             ///< 1..N
  std::string algorithm;  ///< the agent's kind: an estimator, a controller or a leader (scenario key `algorithm`)
  AnySpec spec;           ///< the kind's own spec (section `agents[k].<kind>`)
  std::vector<ActuationSpec> actuations;  ///< ascending by channel
  int record_size = 0;    ///< entries of the recorded vector, declared by the kind

  template <class T>
  const T& as() const {
    return spec.as<T>();
  }
  template <class T>
  T& as_mut() {
    return spec.as_mut<T>();
  }
};

struct RecordingSpec {
  int every = 1;  ///< record every n-th step
};

struct LockstepSpec {
  double step_timeout_s = 10.0;       ///< wall time a step may take before the run fails
  double discovery_timeout_s = 30.0;  ///< wall time for discovery and the ready barrier
};

struct MetricWindow {
  std::string name;
  double start = 0.0, end = 0.0;
};

/// Optional LMI design request (`design:`, docs/lmi.md), run by `resbed design`.
struct DesignSpec {
  std::string kind;  ///< design kind
  AnySpec spec;      ///< the kind's own parameters
  std::string file;  ///< where `design:` was written (for the messages of a design that fails on its data)
  int line = 0;

  template <class T>
  const T& as() const {
    return spec.as<T>();
  }
};

/// A problem of a scenario that does not stop it (a deprecated spelling), at its origin.
struct ScenarioWarning {
  std::string file;
  int line = 0;
  std::string key;
  std::string reason;
  /// "file:line: key: reason", as errors read.
  std::string text() const { return file + ":" + std::to_string(line) + ": " + key + ": " + reason; }
};

struct Scenario {
  std::string name;
  std::string description;  ///< free text (optional)
  std::string source_file;  ///< path it was loaded from
  /// The plugins loaded when it was (plugin.hpp): those of its `plugins:`
  /// and any loaded before (--plugin, RESBED_PLUGIN_PATH), canonical paths;
  /// the resolved scenario lists them all, so every process loads the same.
  std::vector<std::string> plugins;
  double duration = 0.0;    ///< [s]
  double step = 0.0;        ///< [s]
  uint64_t seed = 0;        ///< root seed
  PlantSpec plant;
  TopologySpec topology;
  std::vector<AgentSpec> agents;  ///< ordered by id 1..N
  std::vector<AttackSpec> attacks;
  RecordingSpec recording;
  LockstepSpec lockstep;
  std::vector<MetricWindow> metric_windows;
  std::optional<DesignSpec> design;  ///< `design:` (optional)
  DeploymentSpec deployment;         ///< `network:` and `hosts:` (optional; default loopback, one host)
  SecuritySpec security;             ///< `security:` (optional; default none, docs/security.md)
  /// What the loader noticed but accepted (deprecated spellings), in file order.
  /// Not part of the scenario: neither written nor compared.
  std::vector<ScenarioWarning> warnings;

  int agent_count() const { return static_cast<int>(agents.size()); }
  /// Number of lockstep steps: round(duration / step) + 1 samples t_0..t_K.
  uint32_t steps() const;
  /// Every link of the scenario, in canonical (sorted) order: a measurement
  /// link per agent that has a sensor, an estimate link per graph edge, an
  /// actuation link per declared actuation channel.
  std::vector<LinkId> links() const;
  /// Entries of agent `id`'s recorded vector (its kind's record_size).
  int record_size(int id) const;
  const AgentSpec& agent(int id) const;
};

/// Parses and validates a scenario file. `overrides` are "key.path=value"
/// strings (e.g. "duration=600", "agents[0].luenberger.K=[[1],[2]]";
/// list indices are 0-based positions, "agents.0" is accepted too), applied to
/// the YAML tree before validation, so they get the same checks.
/// Throws ScenarioError("file:line: key: reason") on any problem.
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});

/// The gains file the scenario names (`gains_file:`, resolved against the
/// file that names it), when it does not exist yet; nullopt otherwise.
/// Throws ScenarioError for an unreadable scenario.
std::optional<std::string> missing_gains_file(const std::string& path, const std::vector<std::string>& overrides = {});

/// Loads a scenario for an LMI design: `gains_file:` is ignored and the
/// designed gains that are absent are zero (or absent: each agent kind
/// says). Everything else is validated as by load_scenario().
Scenario load_scenario_for_design(const std::string& path, const std::vector<std::string>& overrides = {});

/// Writes the resolved scenario (overrides applied) as YAML.
/// The output is the canonical form of scenario_to_yaml() (every default
/// explicit, agent_defaults merged in, topology as adjacency, link selectors
/// expanded) preceded by a comment naming the source and the overrides.
/// Loading it again gives the same Scenario.
std::string resolved_scenario_yaml(const std::string& path, const std::vector<std::string>& overrides = {});

/// The scenario's YAML tree as load_scenario() validates it (`extends:`
/// resolved, the overrides applied), every node with its file and line: for
/// a command that refuses a valid scenario for its own reasons (`resbed
/// reference` and a kind without a continuous-time law) and must name where.
spec::Node scenario_tree(const std::string& path, const std::vector<std::string>& overrides = {});

/// Canonical YAML of a validated scenario (see resolved_scenario_yaml).
/// Doubles are written in shortest round-trip form, so reloading is exact.
std::string scenario_to_yaml(const Scenario& scenario);

/// The fields in which two loaded scenarios differ, one line each
/// ("agents[0].secure_kfilter.mu: 5 != 50"): every field a process reads,
/// the generic parts and each kind's spec (through its field list), the
/// plant descriptor and the record sizes; not where the scenario was read
/// from (source_file, design file and line) nor its warnings. Empty: the
/// same scenario. The round-trip test compares a scenario with its written
/// and reloaded form this way.
std::vector<std::string> scenario_differences(const Scenario& a, const Scenario& b);

}  // namespace resbed
