/// @file field_list_archive.cpp
/// FieldListArchive and differences() (archives.hpp): a spec flattened into
/// (key path, value) pairs, and the fields in which two of them differ.
#include <map>
#include <set>

#include "resbed/spec/archives.hpp"
#include "resbed/spec/node.hpp"
#include "resbed/spec/reader.hpp"

namespace resbed::spec {

std::string value_text(double v) { return fmt(v); }

std::string value_text(const Eigen::VectorXd& v) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) out += (i ? ", " : "") + fmt(v(i));
  return out + "]";
}

std::string value_text(const Eigen::MatrixXd& M) {
  std::string out = shape(M.rows(), M.cols()) + " [";
  for (Eigen::Index i = 0; i < M.rows(); ++i) out += (i ? ", " : "") + value_text(Eigen::VectorXd(M.row(i).transpose()));
  return out + "]";
}

std::string value_text(const Node& n) {
  switch (n.kind) {
    case Node::Kind::kNull: return "null";
    case Node::Kind::kScalar: return n.is_plain_scalar() ? printable(n.scalar) : "\"" + printable(n.scalar) + "\"";
    case Node::Kind::kSeq: {
      std::string out = "[";
      for (std::size_t i = 0; i < n.items.size(); ++i) out += (i ? ", " : "") + value_text(n.items[i]);
      return out + "]";
    }
    case Node::Kind::kMap: {
      std::string out = "{";
      for (std::size_t i = 0; i < n.keys.size(); ++i)
        out += (i ? ", " : "") + printable(n.keys[i]) + ": " + value_text(n.values[i]);
      return out + "}";
    }
  }
  return "?";
}

std::string FieldListArchive::at(const std::string& key) const {
  return key.empty() ? paths_.back() : child(paths_.back(), key);
}

void FieldListArchive::add(const std::string& key, const FieldOptions& o, std::string value) {
  if (!o.read_only) values_.push_back({at(key), std::move(value)});
}

void FieldListArchive::number(const std::string& k, double& v, const FieldOptions& o) { add(k, o, value_text(v)); }
void FieldListArchive::integer(const std::string& k, long long& v, const FieldOptions& o) { add(k, o, std::to_string(v)); }
void FieldListArchive::boolean(const std::string& k, bool& v, const FieldOptions& o) { add(k, o, v ? "true" : "false"); }
void FieldListArchive::text(const std::string& k, std::string& v, const FieldOptions& o) {
  add(k, o, "\"" + printable(v) + "\"");
}
void FieldListArchive::choice(const std::string& k, std::string& name, const std::vector<std::string>&,
                              const std::string&, const FieldOptions& o) {
  add(k, o, name);
}
void FieldListArchive::matrix(const std::string& k, Eigen::MatrixXd& v, const FieldOptions& o) { add(k, o, value_text(v)); }
void FieldListArchive::vector(const std::string& k, Eigen::VectorXd& v, const FieldOptions& o) { add(k, o, value_text(v)); }
void FieldListArchive::integers(const std::string& k, std::vector<int>& v, const FieldOptions& o) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + std::to_string(v[i]);
  add(k, o, out + "]");
}

void FieldListArchive::tree(const std::string& k, Node& v, const FieldOptions& o) { add(k, o, value_text(v)); }

bool FieldListArchive::begin_map(const std::string& k, const FieldOptions& o) {
  if (o.read_only) return false;
  paths_.push_back(at(k));
  return true;
}
void FieldListArchive::end_map() { paths_.pop_back(); }

bool FieldListArchive::begin_list(const std::string& k, std::size_t& count, const FieldOptions& o) {
  if (o.read_only) return false;
  add(k, o, std::to_string(count) + " entries");
  paths_.push_back(at(k));
  return true;
}
void FieldListArchive::begin_item(std::size_t i) { paths_.push_back(index(paths_.back(), i)); }
void FieldListArchive::end_item() { paths_.pop_back(); }
void FieldListArchive::end_list() { paths_.pop_back(); }

bool FieldListArchive::begin_keyed(const std::string& k, std::vector<long long>& ids, const FieldOptions& o) {
  if (o.read_only) return false;
  std::string keys = "keys [";
  for (std::size_t i = 0; i < ids.size(); ++i) keys += (i ? ", " : "") + std::to_string(ids[i]);
  add(k, o, keys + "]");
  paths_.push_back(at(k));
  return true;
}
void FieldListArchive::begin_entry(long long id) { paths_.push_back(child(paths_.back(), std::to_string(id))); }
void FieldListArchive::end_entry() { paths_.pop_back(); }
void FieldListArchive::end_keyed() { paths_.pop_back(); }

std::vector<std::string> differences(const std::vector<FieldValue>& a, const std::vector<FieldValue>& b) {
  std::map<std::string, const FieldValue*> in_b;
  for (const FieldValue& f : b) in_b.emplace(f.path, &f);
  std::set<std::string> in_a;
  std::vector<std::string> out;
  for (const FieldValue& f : a) {
    in_a.insert(f.path);
    const auto it = in_b.find(f.path);
    if (it == in_b.end()) {
      out.push_back(f.path + ": " + f.value + " != absent");
    } else if (it->second->value != f.value) {
      out.push_back(f.path + ": " + f.value + " != " + it->second->value);
    }
  }
  for (const FieldValue& f : b)
    if (!in_a.count(f.path)) out.push_back(f.path + ": absent != " + f.value);
  return out;
}

}  // namespace resbed::spec
