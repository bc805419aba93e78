/// @file archive.cpp
/// The Archive's conversions (archive.hpp) and the field list of IntegratorSpec.
#include "resbed/spec/archive.hpp"

#include <climits>

#include "resbed/spec/archives.hpp"
#include "resbed/spec/reader.hpp"
#include "resbed/spec/writer.hpp"

namespace resbed::spec {

void Archive::visit(const std::string& key, int& v, FieldOptions o) {
  o.min = std::max<long long>(o.min, INT_MIN);
  o.max = std::min<long long>(o.max, INT_MAX);
  long long wide = v;
  integer(key, wide, o);
  if (reading()) v = static_cast<int>(wide);
}

void Archive::visit(const std::string& key, std::vector<double>& v, const FieldOptions& o) {
  Eigen::VectorXd d = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  vector(key, d, o);
  if (reading()) v.assign(d.data(), d.data() + d.size());
}

void Archive::visit(const std::string& key, IntegratorSpec& v, const FieldOptions& o) {
  visit_map(key, v, integrator_fields, o);
}

void integrator_fields(Archive& a, IntegratorSpec& s) {
  a.visit("rtol", s.rtol, field("CVODE's scalar relative tolerance").positive());
  a.visit("atol", s.atol, field("CVODE's scalar absolute tolerance").positive());
  a.visit("max_internal_step", s.max_internal_step,
          field("the largest internal step [s]; 0: CVODE's default (unbounded)").non_negative());
  a.visit("max_num_steps", s.max_num_steps, field("internal steps per sample interval").in_range(1, INT_MAX));
}

namespace {
const FieldInfo& integrator_schema() {
  static const FieldInfo schema = [] {
    SchemaArchive a;
    IntegratorSpec s;
    integrator_fields(a, s);
    return a.schema();
  }();
  return schema;
}
}  // namespace

void parse_integrator(const Node& n, const std::string& path, IntegratorSpec& spec) {
  ReadArchive a(n, path, integrator_schema(), false);
  integrator_fields(a, spec);
}

void Writer::integrator(const std::string& k, const IntegratorSpec& spec) {
  key(k);
  begin_map();
  WriteArchive a(*this);
  IntegratorSpec copy = spec;
  integrator_fields(a, copy);
  end_map();
}

std::string bounds_text(const FieldOptions& o) {
  if (o.has_lower && o.has_upper)
    return "in " + std::string(o.lower_strict ? "(" : "[") + fmt(o.lower) + ", " + fmt(o.upper) +
           (o.upper_strict ? ")" : "]");
  if (o.has_lower) return (o.lower_strict ? "> " : ">= ") + fmt(o.lower);
  if (o.has_upper) return (o.upper_strict ? "< " : "<= ") + fmt(o.upper);
  return "";
}

}  // namespace resbed::spec
