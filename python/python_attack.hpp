/// @file python_attack.hpp
/// Attack kind `python`: a middlebox attack written in Python, a function or
/// a class, called for every sample of its links while it is active (the
/// generic activation keys: intervals, from, random, periodic; always
/// without one). docs/extending.md ("A Python attack") is the user's page.
///
///   def my_attack(sample): ...              # function: form
///   class MyAttack:                         # class: form
///       def __init__(self, setup, params): ...
///       def apply(self, sample): ...
///
/// `sample`: step, t (the step's time [s]), link ("measurement:1",
/// "estimate:1->2", "actuation:3.0"), kind ("measurement", "estimate",
/// "actuation"), sender, receiver (agent ids; 0 for the plant), channel (-1
/// for agent messages), is_ack, values (numpy; empty for an ack). The result:
/// None (unchanged), resbed.DROP (dropped) or new values (the same number of
/// entries: altered, as a built-in fdi is while active, whatever the values). Its actions go to the
/// ground-truth attack log like the built-in kinds'. `setup` of a class:
/// name, step, duration, seed (its own: derive_seed(root, "attack.<name>")),
/// links (the resolved link names), windows (its activation windows [s]).
///
/// A Python exception ends the run (exit 1) naming the attack, the exception
/// and the file:line where it was raised.
#pragma once

#include <array>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "resbed/attack.hpp"
#include "python/embedded_python.hpp"
#include "python/python_attack_spec.hpp"

namespace resbed {

class PythonAttack final : public Attack {
 public:
  /// Imports the module and, for a class, constructs it; resbed::Error
  /// naming the attack and the Python error if that fails.
  PythonAttack(const PythonAttackSpec& spec, const AttackSetup& setup);
  ~PythonAttack() override;
  std::string kind() const override { return "python"; }
  Action apply(LinkSample& sample) override;
  std::vector<std::pair<double, double>> active_windows() const override;

 private:
  [[noreturn]] void fail(const std::string& what) const;

  DosSchedule windows_;
  double step_, duration_;
  std::string callable_name_;  ///< "module.function" or "module.Class.apply"
  python::py::object apply_;   ///< the function, or the instance's bound apply
  python::py::object sample_;  ///< the one sample object, its attributes replaced per call
  /// Per (link, is_ack): its link, kind, sender and receiver attributes, made once.
  std::map<std::pair<LinkId, bool>, std::array<python::py::object, 4>> link_attributes_;
};

/// The checks of a validated scenario's Python attack, by importing its
/// module without calling anything: exactly one of function and class, a
/// callable function(sample), a class C(setup, params) with apply(self,
/// sample). Returns "" or the problem, and which key it concerns in `key`.
std::string python_attack_problem(const PythonAttackSpec& spec, std::string& key);

}  // namespace resbed
