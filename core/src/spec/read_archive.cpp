/// @file read_archive.cpp
/// ReadArchive (archives.hpp): a field list reads a scenario section, every
/// problem a ScenarioError at the offending node (reader.hpp's messages).
#include <algorithm>
#include <climits>

#include "resbed/errors.hpp"
#include "resbed/spec/archives.hpp"
#include "resbed/spec/reader.hpp"

namespace resbed::spec {

// ------------------------------------------------------------- origins

std::string FieldOrigins::path(const std::string& key) const { return key.empty() ? path_ : child(path_, key); }

void FieldOrigins::fail(const std::string& key, const std::string& reason) const {
  std::string k = key;
  for (;;) {
    if (auto it = nodes_.find(k); it != nodes_.end()) spec::fail(*it->second, path(key), reason);
    if (k.empty()) spec::fail(*section_, path(key), reason);
    const std::size_t cut = k.find_last_of(".[");
    k = cut == std::string::npos ? std::string() : k.substr(0, cut);
  }
}

// --------------------------------------------------------- the archive

ReadArchive::ReadArchive(const Node& section, std::string path, const FieldInfo& schema, bool designing,
                         const std::vector<std::string>& extra_keys)
    : Archive(Mode::kRead), origins_(section, path), designing_(designing) {
  push_map(section, std::move(path), "", schema, extra_keys);
}

void ReadArchive::push_map(const Node& n, std::string path, std::string rel, const FieldInfo& schema,
                           const std::vector<std::string>& extra_keys) {
  std::vector<std::string> allowed = extra_keys;
  for (const std::string& k : schema.keys()) allowed.push_back(k);
  const MapReader keys(n, path, allowed);  // rejects a non-map and unknown keys up front (null: empty)
  (void)keys;
  frames_.push_back({&n, std::move(path), std::move(rel), &schema, {}});
}

std::string ReadArchive::path(const std::string& key) const {
  const Frame& f = frames_.back();
  return key.empty() ? f.path : child(f.path, key);
}

std::string ReadArchive::rel(const std::string& key) const {
  const Frame& f = frames_.back();
  return key.empty() ? f.rel : child(f.rel, key);
}

const Node* ReadArchive::find(const std::string& key, const FieldOptions& o) const {
  const Frame& f = frames_.back();
  const Node* n = key.empty() ? f.node : (f.node->is_map() ? f.node->find(key) : nullptr);
  if (n != nullptr && o.null_is_absent && n->is_null()) return nullptr;
  return n;
}

const FieldInfo& ReadArchive::info(const std::string& key) const {
  const Frame& f = frames_.back();
  if (key.empty()) return *f.info;
  if (const FieldInfo* c = f.info->child(key)) return *c;
  throw Error("field list: '" + path(key) +
              "' is read but was not listed (a field list must visit the same keys whatever the values)");
}

const Node* ReadArchive::take(const std::string& key, const FieldOptions& o) {
  (void)info(key);
  if (const Node* n = find(key, o)) {
    origins_.add(rel(key), *n);
    return n;
  }
  if (o.presence == Presence::kRequired || (o.presence == Presence::kDesigned && !designing_))
    fail(*frames_.back().node, path(key), "missing required key '" + key + "'");
  return nullptr;
}

void ReadArchive::check(bool ok, const std::string& key, const std::string& reason) {
  if (ok) return;
  const Frame& f = frames_.back();
  const Node* n = key.empty() ? f.node : (f.node->is_map() ? f.node->find(key) : nullptr);
  fail(n ? *n : *f.node, path(key), reason);
}

bool ReadArchive::present(const std::string& key) const {
  const Node* n = find(key, FieldOptions{});
  return n != nullptr && !n->is_null();
}

// -------------------------------------------------------------- values

void ReadArchive::number(const std::string& key, double& v, const FieldOptions& o) {
  const Node* n = take(key, o);
  if (n == nullptr) return;
  const double x = spec::number(*n, path(key));
  const bool low = !o.has_lower || (o.lower_strict ? x > o.lower : x >= o.lower);
  const bool high = !o.has_upper || (o.upper_strict ? x < o.upper : x <= o.upper);
  if (!low || !high)
    fail(*n, path(key), "must be " + bounds_text(o) + (o.because.empty() ? "" : " " + o.because) + ", got " + fmt(x));
  v = x;
}

void ReadArchive::integer(const std::string& key, long long& v, const FieldOptions& o) {
  const Node* n = take(key, o);
  if (n == nullptr) return;
  const long long k = spec::integer(*n, path(key));
  if (k < o.min || k > o.max)
    fail(*n, path(key), "must be in " + std::to_string(o.min) + ".." + std::to_string(o.max) +
                            (o.because.empty() ? "" : " " + o.because) + ", got " + std::to_string(k));
  v = k;
}

void ReadArchive::boolean(const std::string& key, bool& v, const FieldOptions& o) {
  if (const Node* n = take(key, o)) v = spec::boolean(*n, path(key));
}

void ReadArchive::text(const std::string& key, std::string& v, const FieldOptions& o) {
  const Node* n = take(key, o);
  if (n == nullptr) return;
  std::string s = o.nonempty ? nonempty_text(*n, path(key)) : spec::text(*n, path(key));
  if (o.expression) check_expression(*n, path(key), s);
  v = std::move(s);
}

void ReadArchive::tree(const std::string& key, Node& v, const FieldOptions& o) {
  if (const Node* n = take(key, o)) v = *n;
}

std::string ReadArchive::origin_file(const std::string& key) const {
  const Node* n = find(key, FieldOptions{});
  return n != nullptr ? n->file : frames_.back().node->file;
}

void ReadArchive::choice(const std::string& key, std::string& name, const std::vector<std::string>& names,
                         const std::string& what, const FieldOptions& o) {
  const Node* n = take(key, o);
  if (n == nullptr) return;
  const std::string s = nonempty_text(*n, path(key));
  if (std::find(names.begin(), names.end(), s) == names.end())
    fail(*n, path(key), "unknown " + what + " '" + printable(s) + "' (supported: " + join(names) + ")" + suggestion(s, names));
  name = s;
}

void ReadArchive::matrix(const std::string& key, Eigen::MatrixXd& v, const FieldOptions& o) {
  const Node* n = take(key, o);
  if (n != nullptr) {
    v = spec::matrix(*n, path(key), o.rows, o.cols, o.what);
  } else if (o.presence == Presence::kDesigned) {
    v = Eigen::MatrixXd::Zero(std::max<long long>(o.rows, 0), std::max<long long>(o.cols, 0));
  }
}

void ReadArchive::vector(const std::string& key, Eigen::VectorXd& v, const FieldOptions& o) {
  const Node* n = take(key, o);
  if (n != nullptr) {
    v = spec::vector(*n, path(key), o.size, o.what);
  } else if (o.presence == Presence::kDesigned) {
    v = Eigen::VectorXd::Zero(std::max<long long>(o.size, 0));
  }
}

namespace {
/// A list's wrong number of entries.
void check_count(const Node& list, const std::string& path, const FieldOptions& o) {
  if (o.size < 0 || static_cast<long long>(list.items.size()) == o.size) return;
  const std::string expected = !o.size_reason.empty()
                                   ? o.size_reason
                                   : "expected " + std::to_string(o.size) + " entries" + (o.what.empty() ? "" : " (" + o.what + ")");
  fail(list, path, expected + ", got " + std::to_string(list.items.size()));
}
}  // namespace

void ReadArchive::integers(const std::string& key, std::vector<int>& v, const FieldOptions& o) {
  const Node* n = take(key, o);
  if (n == nullptr) return;
  const std::string p = path(key);
  const Node& list = seq(*n, p);
  check_count(list, p, o);
  const long long lo = std::max<long long>(o.min, INT_MIN), hi = std::min<long long>(o.max, INT_MAX);
  std::vector<int> out;
  for (std::size_t i = 0; i < list.items.size(); ++i) {
    const long long k = spec::integer(list.items[i], index(p, i));
    if (k < lo || k > hi)
      fail(list.items[i], index(p, i), "must be in " + std::to_string(lo) + ".." + std::to_string(hi) +
                                           (o.because.empty() ? "" : " " + o.because) + ", got " + std::to_string(k));
    out.push_back(static_cast<int>(k));
  }
  v = std::move(out);
}

// ----------------------------------------------------------- structure

bool ReadArchive::begin_map(const std::string& key, const FieldOptions& o) {
  const FieldInfo& schema = info(key);
  const Node* n = take(key, o);
  if (n == nullptr) return false;
  push_map(*n, path(key), rel(key), schema);
  return true;
}

void ReadArchive::end_map() { frames_.pop_back(); }

bool ReadArchive::begin_list(const std::string& key, std::size_t& count, const FieldOptions& o) {
  const FieldInfo& schema = info(key);
  const Node* n = take(key, o);
  if (n == nullptr) return false;
  const std::string p = path(key);
  const Node& list = seq(*n, p);
  check_count(list, p, o);
  count = list.items.size();
  frames_.push_back({&list, p, rel(key), &schema, {}});
  return true;
}

void ReadArchive::begin_item(std::size_t i) {
  const Frame& list = frames_.back();
  const Node& item = list.node->items[i];
  const FieldInfo& schema = list.info->children.at(0);
  std::string p = index(list.path, i), r = index(list.rel, i);
  origins_.add(r, item);
  if (schema.kind == FieldInfo::Kind::kMap) {
    if (item.is_null()) fail(item, p, "expected a map, got nothing (null)");
    push_map(item, std::move(p), std::move(r), schema);
  } else {
    frames_.push_back({&item, std::move(p), std::move(r), &schema, {}});
  }
}

void ReadArchive::end_item() { frames_.pop_back(); }
void ReadArchive::end_list() { frames_.pop_back(); }

bool ReadArchive::begin_keyed(const std::string& key, std::vector<long long>& ids, const FieldOptions& o) {
  const FieldInfo& schema = info(key);
  const Node* n = take(key, o);
  if (n == nullptr) return false;
  const std::string p = path(key);
  if (!n->is_map() && !n->is_null()) fail(*n, p, "expected a map {id: value}, got " + n->describe());
  Frame f{n, p, rel(key), &schema, {}};
  ids.clear();
  for (std::size_t i = 0; i < n->keys.size(); ++i) {
    const Node& value = n->values[i];
    Node key_node;  // the key as a scalar at its value's origin
    key_node.kind = Node::Kind::kScalar;
    key_node.scalar = n->keys[i];
    key_node.file = value.file;
    key_node.line = value.line;
    const std::string kp = child(p, printable(n->keys[i], 64));
    const long long id = spec::integer(key_node, kp);
    if (auto seen = f.entry_keys.find(id); seen != f.entry_keys.end())
      fail(value, kp, "duplicate key " + std::to_string(id) + " (also written as '" + printable(seen->second, 64) + "')");
    f.entry_keys[id] = n->keys[i];
    ids.push_back(id);
  }
  frames_.push_back(std::move(f));
  return true;
}

void ReadArchive::begin_entry(long long id) {
  const Frame& keyed = frames_.back();
  const std::string& written = keyed.entry_keys.at(id);
  const Node& value = *keyed.node->find(written);
  const FieldInfo& schema = keyed.info->children.at(0);
  std::string p = child(keyed.path, written), r = child(keyed.rel, written);
  origins_.add(r, value);
  if (schema.kind == FieldInfo::Kind::kMap) {
    push_map(value, std::move(p), std::move(r), schema);
  } else {
    frames_.push_back({&value, std::move(p), std::move(r), &schema, {}});
  }
}

void ReadArchive::end_entry() { frames_.pop_back(); }
void ReadArchive::end_keyed() { frames_.pop_back(); }

}  // namespace resbed::spec
