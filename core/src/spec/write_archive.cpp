/// @file write_archive.cpp
/// WriteArchive (archives.hpp): a field list writes its canonical YAML.
#include <algorithm>

#include "resbed/spec/archives.hpp"
#include "resbed/spec/node.hpp"

#include <cmath>

namespace resbed::spec {

bool WriteArchive::key(const std::string& k, const FieldOptions& o) {
  if (o.omit || o.read_only) return false;
  if (k.empty()) return true;  // the item itself
  Frame& f = frames_.back();
  if (f.item && !f.map_open) {
    w_.begin_map();
    f.map_open = true;
  }
  w_.key(k);
  return true;
}

void WriteArchive::number(const std::string& k, double& v, const FieldOptions& o) {
  if (key(k, o)) w_.number(v);
}
void WriteArchive::integer(const std::string& k, long long& v, const FieldOptions& o) {
  if (key(k, o)) w_.integer(v);
}
void WriteArchive::boolean(const std::string& k, bool& v, const FieldOptions& o) {
  if (key(k, o)) w_.boolean(v);
}
void WriteArchive::text(const std::string& k, std::string& v, const FieldOptions& o) {
  if (key(k, o)) w_.text(v);
}
void WriteArchive::choice(const std::string& k, std::string& name, const std::vector<std::string>&, const std::string&,
                          const FieldOptions& o) {
  if (key(k, o)) w_.text(name);
}
void WriteArchive::matrix(const std::string& k, Eigen::MatrixXd& v, const FieldOptions& o) {
  if (key(k, o)) w_.matrix(v);
}
void WriteArchive::vector(const std::string& k, Eigen::VectorXd& v, const FieldOptions& o) {
  if (!key(k, o)) return;
  // A long constant vector of a known size as its one number ("all entries
  // equal", reader.cpp vector()), as Writer::matrix() writes large
  // structured matrices: the resolved scenario of many agents stays within
  // the loader's node limit.
  constexpr Eigen::Index kShorthandAbove = 100;
  bool constant = o.size >= 0 && v.size() == o.size && v.size() > kShorthandAbove;
  for (Eigen::Index i = 1; constant && i < v.size(); ++i)
    constant = v(i) == v(0) && std::signbit(v(i)) == std::signbit(v(0));
  if (constant)
    w_.number(v(0));
  else
    w_.vector(v);
}
void WriteArchive::integers(const std::string& k, std::vector<int>& v, const FieldOptions& o) {
  if (!key(k, o)) return;
  w_.begin_seq(true);
  for (int i : v) w_.integer(i);
  w_.end_seq();
}

namespace {
void write_tree(Writer& w, const Node& n) {
  switch (n.kind) {
    case Node::Kind::kNull: w.null(); return;
    case Node::Kind::kScalar: n.is_plain_scalar() ? w.text(n.scalar) : w.quoted(n.scalar); return;
    case Node::Kind::kSeq: {
      const bool flat = std::all_of(n.items.begin(), n.items.end(), [](const Node& i) { return i.is_scalar(); });
      w.begin_seq(flat);
      for (const Node& item : n.items) write_tree(w, item);
      w.end_seq();
      return;
    }
    case Node::Kind::kMap:
      w.begin_map(n.keys.empty());
      for (std::size_t i = 0; i < n.keys.size(); ++i) {
        w.key(n.keys[i]);
        write_tree(w, n.values[i]);
      }
      w.end_map();
      return;
  }
}
}  // namespace

void WriteArchive::tree(const std::string& k, Node& v, const FieldOptions& o) {
  if (key(k, o)) write_tree(w_, v);
}

bool WriteArchive::begin_map(const std::string& k, const FieldOptions& o) {
  if (!key(k, o)) return false;
  w_.begin_map();
  frames_.push_back({false, false});
  return true;
}
void WriteArchive::end_map() {
  w_.end_map();
  frames_.pop_back();
}

bool WriteArchive::begin_list(const std::string& k, std::size_t& count, const FieldOptions& o) {
  if (!key(k, o)) return false;
  w_.begin_seq(count == 0);
  frames_.push_back({false, false});
  return true;
}
void WriteArchive::begin_item(std::size_t) { frames_.push_back({true, false}); }
void WriteArchive::end_item() {
  if (frames_.back().map_open) w_.end_map();
  frames_.pop_back();
}
void WriteArchive::end_list() {
  w_.end_seq();
  frames_.pop_back();
}

bool WriteArchive::begin_keyed(const std::string& k, std::vector<long long>& ids, const FieldOptions& o) {
  if (!key(k, o)) return false;
  w_.begin_map(ids.empty());
  frames_.push_back({false, false});
  return true;
}
void WriteArchive::begin_entry(long long id) {
  w_.key(std::to_string(id));
  frames_.push_back({true, false});
}
void WriteArchive::end_entry() { end_item(); }
void WriteArchive::end_keyed() {
  w_.end_map();
  frames_.pop_back();
}

}  // namespace resbed::spec
