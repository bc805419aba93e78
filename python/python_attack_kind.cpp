/// @file python_attack_kind.cpp
/// Attack kind `python` (python_attack.hpp): its field list, the validation
/// that imports the user's module before anything starts, and its factory.
#include "python/python_attack.hpp"
#include "python/python_fields.hpp"
#include "python/register.hpp"
#include "resbed/registry.hpp"

namespace resbed {

namespace {

using spec::Archive;
using spec::field;

void python_attack_fields(Archive& a, PythonAttackSpec& s, const AttackParseContext&) {
  python::visit_module(a, s.module, s.python_path);
  a.visit("function", s.function, field("a function f(sample) called per sample (or class)").not_empty().omit_if(s.function.empty()));
  a.visit("class", s.class_name,
          field("a class C(setup, params) whose apply(self, sample) is called per sample (or function)")
              .not_empty()
              .omit_if(s.class_name.empty()));
  a.check(!(a.present("function") && a.present("class")), "class", "give either function or class, not both");
  a.check(a.present("function") || a.present("class"), "", "missing required key 'function' (or 'class')");
  python::visit_params(a, s.params, "given to the class as Python values (a function takes none)");
  a.check(!a.present("params") || !a.present("function"), "params", "params go to a class; a function takes none");
}

void python_attack_validate(PythonAttackSpec& s, const AttackParseContext&, const spec::FieldOrigins& at) {
  std::string key;
  if (const std::string problem = python_attack_problem(s, key); !problem.empty()) at.fail(key, problem);
}

}  // namespace

void register_python_attack(Registry& registry) {
  AttackKind<PythonAttackSpec> kind;
  kind.name = "python";
  kind.summary = "an attack written in Python (module, function or class), called for every sample of its links while active";
  kind.fields = python_attack_fields;
  kind.validate = python_attack_validate;
  kind.activations = {ActivationSpec::Mode::kIntervals, ActivationSpec::Mode::kFrom, ActivationSpec::Mode::kRandom,
                      ActivationSpec::Mode::kPeriodic};
  kind.make = [](const PythonAttackSpec& spec, const AttackSetup& setup) -> std::unique_ptr<Attack> {
    return std::make_unique<PythonAttack>(spec, setup);
  };
  registry.add_attack(std::move(kind));
}

}  // namespace resbed
