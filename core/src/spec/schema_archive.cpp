/// @file schema_archive.cpp
/// SchemaArchive (archives.hpp): the keys of a field list, their types,
/// defaults and documentation, listed without a scenario.
#include "resbed/errors.hpp"
#include "resbed/spec/archives.hpp"
#include "resbed/spec/node.hpp"
#include "resbed/spec/reader.hpp"

namespace resbed::spec {

FieldInfo& SchemaArchive::add(const std::string& key, FieldInfo::Kind kind, std::string type, const FieldOptions& o) {
  FieldInfo& parent = *stack_.back();
  FieldInfo* f = &parent;
  if (key.empty()) {
    if (parent.kind != FieldInfo::Kind::kValue || !parent.key.empty())
      throw Error("field list: key \"\" outside a list item or keyed entry");
  } else {
    if (parent.kind == FieldInfo::Kind::kValue) parent.kind = FieldInfo::Kind::kMap;  // an item with fields
    if (parent.child(key)) throw Error("field list: key '" + key + "' is listed twice");
    parent.children.emplace_back();
    f = &parent.children.back();
    f->key = key;
  }
  f->kind = kind;
  f->type = std::move(type);
  if (!o.doc.empty()) f->doc = o.doc;
  f->presence = o.presence;
  f->gain = o.gain;
  f->read_only = o.read_only;
  return *f;
}

namespace {
std::string with_bounds(std::string type, const FieldOptions& o) {
  const std::string b = bounds_text(o);
  return b.empty() ? type : type + " " + b;
}
bool optional(const FieldOptions& o) { return o.presence == Presence::kOptional; }
}  // namespace

void SchemaArchive::number(const std::string& k, double& v, const FieldOptions& o) {
  FieldInfo& f = add(k, FieldInfo::Kind::kValue, with_bounds("number", o), o);
  if (optional(o)) f.default_text = value_text(v);
}
void SchemaArchive::integer(const std::string& k, long long& v, const FieldOptions& o) {
  const bool ranged = o.min > std::numeric_limits<int>::min() || o.max < std::numeric_limits<int>::max();
  const std::string range = !o.range.empty() ? o.range : std::to_string(o.min) + ".." + std::to_string(o.max);
  FieldInfo& f = add(k, FieldInfo::Kind::kValue, ranged ? "integer in " + range : "integer", o);
  if (optional(o)) f.default_text = std::to_string(v);
}
void SchemaArchive::boolean(const std::string& k, bool& v, const FieldOptions& o) {
  FieldInfo& f = add(k, FieldInfo::Kind::kValue, "bool", o);
  if (optional(o)) f.default_text = v ? "true" : "false";
}
void SchemaArchive::text(const std::string& k, std::string& v, const FieldOptions& o) {
  FieldInfo& f = add(k, FieldInfo::Kind::kValue, o.expression ? "expression of t" : "string", o);
  if (optional(o) && !v.empty()) f.default_text = "\"" + printable(v) + "\"";
}
void SchemaArchive::choice(const std::string& k, std::string& name, const std::vector<std::string>& names,
                           const std::string&, const FieldOptions& o) {
  FieldInfo& f = add(k, FieldInfo::Kind::kValue, "one of " + join(names, " | "), o);
  if (optional(o)) f.default_text = name;
}
void SchemaArchive::matrix(const std::string& k, Eigen::MatrixXd& v, const FieldOptions& o) {
  FieldInfo& f = add(k, FieldInfo::Kind::kValue, "matrix", o);
  if (optional(o) && v.size() > 0) f.default_text = v.size() <= 4 ? value_text(v) : "a " + shape(v.rows(), v.cols()) + " matrix";
}
void SchemaArchive::vector(const std::string& k, Eigen::VectorXd& v, const FieldOptions& o) {
  FieldInfo& f = add(k, FieldInfo::Kind::kValue, "vector", o);
  if (optional(o) && v.size() > 0) f.default_text = value_text(v);
}
void SchemaArchive::integers(const std::string& k, std::vector<int>&, const FieldOptions& o) {
  const bool ranged = o.min > std::numeric_limits<int>::min() || o.max < std::numeric_limits<int>::max();
  const std::string range = !o.range.empty() ? o.range : std::to_string(o.min) + ".." + std::to_string(o.max);
  add(k, FieldInfo::Kind::kValue, ranged ? "list of integers in " + range : "list of integers", o);
}

void SchemaArchive::tree(const std::string& k, Node&, const FieldOptions& o) {
  add(k, FieldInfo::Kind::kValue, "any YAML value", o);
}

bool SchemaArchive::begin_map(const std::string& k, const FieldOptions& o) {
  stack_.push_back(&add(k, FieldInfo::Kind::kMap, "map", o));
  return true;
}
void SchemaArchive::end_map() { stack_.pop_back(); }

bool SchemaArchive::begin_list(const std::string& k, std::size_t& count, const FieldOptions& o) {
  FieldInfo& list = add(k, FieldInfo::Kind::kList, "list", o);
  list.children.emplace_back();  // the item, described by what the field list visits in it
  stack_.push_back(&list);
  count = 1;
  return true;
}
void SchemaArchive::begin_item(std::size_t) { stack_.push_back(&stack_.back()->children.front()); }
void SchemaArchive::end_item() { stack_.pop_back(); }
void SchemaArchive::end_list() { stack_.pop_back(); }

bool SchemaArchive::begin_keyed(const std::string& k, std::vector<long long>& ids, const FieldOptions& o) {
  FieldInfo& map = add(k, FieldInfo::Kind::kKeyedMap, "map {integer: value}", o);
  map.children.emplace_back();
  stack_.push_back(&map);
  ids = {0};
  return true;
}
void SchemaArchive::begin_entry(long long) { stack_.push_back(&stack_.back()->children.front()); }
void SchemaArchive::end_entry() { stack_.pop_back(); }
void SchemaArchive::end_keyed() { stack_.pop_back(); }

std::string describe_fields(const FieldInfo& schema, const std::string& indent) {
  std::string out;
  for (const FieldInfo& f : schema.children) {
    std::string line = indent + f.key + ": " + f.type;
    const bool has_item = f.kind == FieldInfo::Kind::kList || f.kind == FieldInfo::Kind::kKeyedMap;
    const FieldInfo* item = has_item && !f.children.empty() ? &f.children.front() : nullptr;
    if (item != nullptr && item->kind == FieldInfo::Kind::kValue && !item->type.empty()) line += " of " + item->type;
    if (f.presence == Presence::kRequired) line += ", required";
    if (f.presence == Presence::kDesigned) line += ", designed";
    if (f.presence == Presence::kOptional && !f.default_text.empty()) line += ", default " + f.default_text;
    if (f.gain) line += " (a gains file may set it)";
    if (f.read_only) line += " (read only)";
    if (!f.doc.empty()) line += ": " + f.doc;
    out += line + "\n";
    if (f.kind == FieldInfo::Kind::kMap) out += describe_fields(f, indent + "  ");
    if (item != nullptr && item->kind == FieldInfo::Kind::kMap) out += describe_fields(*item, indent + "  ");
  }
  return out;
}

}  // namespace resbed::spec
