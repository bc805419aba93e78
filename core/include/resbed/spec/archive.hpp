/// @file archive.hpp
/// One field list per spec, after Drake's `Serialize(Archive*)`: a kind
/// lists the fields of its spec once, in a function that visits each member
/// with its scenario key and its options,
///
///   void fields(spec::Archive& a, TrackerSpec& s, const AgentParseContext& ctx) {
///     a.visit("gain", s.gain, spec::field("proportional gain").positive());
///     a.visit("K", s.K, spec::field("observer gain").designed().shape(n, m, "n x m_i"));
///   }
///
/// and every use of the spec's fields is an Archive that runs it
/// (archives.hpp): ReadArchive reads a scenario section into the spec (every
/// problem a ScenarioError `file:line: key: reason`, unknown keys with "did
/// you mean"), WriteArchive writes the canonical YAML with spec::Writer,
/// FieldListArchive flattens the spec into (key path, value) pairs for a
/// field-by-field comparison, and SchemaArchive lists the keys, their types,
/// defaults and documentation, and which ones a gains file may set.
///
/// Rules for a field list:
///  * A member's value before the visit is its default: an optional field
///    that is absent keeps it. A default that depends on other fields or on
///    the context is set before the visit when reading
///    (`if (a.reading()) s.z0 = Eigen::VectorXd::Zero(n);`).
///  * Options may be computed from fields visited before and from the
///    context (shapes, bounds); only ReadArchive uses them.
///  * The keys visited never depend on values or the context: the schema is
///    listed once, at registration, without a scenario (the context is then
///    a listing context: no plant, sizes 0). A key that is not written back
///    uses omit_if(); the comparison still covers it.
///  * `a.check(condition, key, reason)` rejects a value right after the
///    fields it concerns (reading only). Checks across fields that are not
///    visited in dependency order belong to the kind's validate step.
#pragma once

#include <Eigen/Dense>
#include <cstddef>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "resbed/integrator_spec.hpp"
#include "resbed/spec/choices.hpp"

namespace resbed::spec {

struct Node;

/// How the absence of a field reads.
enum class Presence {
  kOptional,  ///< absent: the member keeps its value (the default)
  kRequired,  ///< absent: "missing required key"
  /// A designed gain: required, except while a scenario is loaded for its
  /// design (`resbed design`), where absent reads as zeros of its shape.
  kDesigned,
};

/// The options of one field, built by chaining: field("doc").required().positive().
struct FieldOptions {
  std::string doc;  ///< what the field is (`resbed kinds`)
  Presence presence = Presence::kOptional;
  bool gain = false;           ///< a gains file (`resbed design` output) may set it
  bool omit = false;           ///< not written (its absence must read as its value)
  bool read_only = false;      ///< an alternative spelling: read, never written or compared
  bool null_is_absent = false; ///< `key: null` (e.g. --set key=null) reads as absent
  // Numbers: bounds, and why they hold (appended to the message; to an integer's range too).
  bool has_lower = false, lower_strict = false, has_upper = false, upper_strict = false;
  double lower = 0.0, upper = 0.0;
  std::string because;
  // Integers (and the entries of an integer list): [min, max]; `range` names
  // a range that depends on the scenario ("1..N") for the schema.
  long long min = std::numeric_limits<long long>::min(), max = std::numeric_limits<long long>::max();
  std::string range;
  // Matrices rows x cols, vectors and lists `size` entries (< 0: free); `what` names the shape.
  long long rows = -1, cols = -1, size = -1;
  std::string what;
  /// Lists: the message for a wrong number of entries (", got N" follows); "" for the generic one.
  std::string size_reason;
  // Strings.
  bool nonempty = false;
  bool expression = false;  ///< a muparser expression of t, checked to parse and evaluate

  FieldOptions& required() { return presence = Presence::kRequired, *this; }
  FieldOptions& designed() { return presence = Presence::kDesigned, gain = true, *this; }
  FieldOptions& gain_key() { return gain = true, *this; }
  FieldOptions& omit_if(bool condition) { return omit = condition, *this; }
  FieldOptions& alternative_spelling() { return read_only = true, *this; }
  FieldOptions& null_reads_absent() { return null_is_absent = true, *this; }
  FieldOptions& greater_than(double v) { return has_lower = true, lower_strict = true, lower = v, *this; }
  FieldOptions& at_least(double v) { return has_lower = true, lower_strict = false, lower = v, *this; }
  FieldOptions& less_than(double v) { return has_upper = true, upper_strict = true, upper = v, *this; }
  FieldOptions& at_most(double v) { return has_upper = true, upper_strict = false, upper = v, *this; }
  FieldOptions& positive() { return greater_than(0.0); }
  FieldOptions& non_negative() { return at_least(0.0); }
  FieldOptions& why(std::string text) { return because = std::move(text), *this; }
  FieldOptions& in_range(long long lo, long long hi) { return min = lo, max = hi, *this; }
  FieldOptions& in_range(long long lo, long long hi, std::string symbolic) {
    return min = lo, max = hi, range = std::move(symbolic), *this;
  }
  FieldOptions& shape(long long r, long long c, std::string w) { return rows = r, cols = c, what = std::move(w), *this; }
  FieldOptions& entries(long long n, std::string w) { return size = n, what = std::move(w), *this; }
  FieldOptions& entries(long long n, std::string w, std::string reason) {
    return size = n, what = std::move(w), size_reason = std::move(reason), *this;
  }
  FieldOptions& not_empty() { return nonempty = true, *this; }
  FieldOptions& muparser_expression() { return nonempty = expression = true, *this; }
};

/// The options of a field documented by `doc`.
inline FieldOptions field(std::string doc = "") {
  FieldOptions o;
  o.doc = std::move(doc);
  return o;
}

/// One key of a schema (SchemaArchive): what `resbed kinds` prints and what
/// ReadArchive checks keys against.
struct FieldInfo {
  enum class Kind {
    kValue,     ///< a scalar, vector, matrix or list of integers
    kMap,       ///< a map of named fields (`children`)
    kList,      ///< a list; children[0] is the item (key "")
    kKeyedMap,  ///< a map {integer: value}; children[0] is the value (key "")
  };
  std::string key;
  Kind kind = Kind::kValue;
  std::string type;          ///< "number", "integer", "bool", "string", "one of: a, b", "matrix", ...
  std::string doc;
  std::string default_text;  ///< the default of an optional scalar ("" if none)
  Presence presence = Presence::kOptional;
  bool gain = false;
  bool read_only = false;
  std::vector<FieldInfo> children;

  /// The child with key `k`, or nullptr.
  const FieldInfo* child(const std::string& k) const {
    for (const FieldInfo& c : children)
      if (c.key == k) return &c;
    return nullptr;
  }
  /// The keys of a map's fields, in listing order.
  std::vector<std::string> keys() const {
    std::vector<std::string> out;
    for (const FieldInfo& c : children) out.push_back(c.key);
    return out;
  }
  /// The keys of a map's fields that a gains file may set.
  std::vector<std::string> gain_keys() const {
    std::vector<std::string> out;
    for (const FieldInfo& c : children)
      if (c.gain) out.push_back(c.key);
    return out;
  }
};

/// The visitor a field list runs on. Key "" inside a list item or a keyed
/// map's entry is the item itself; any other key is a field of the current
/// map.
class Archive {
 public:
  enum class Mode {
    kRead,    ///< ReadArchive: YAML -> spec
    kWrite,   ///< WriteArchive: spec -> YAML
    kList,    ///< FieldListArchive: spec -> (key path, value)
    kSchema,  ///< SchemaArchive: the keys, without a scenario
  };
  explicit Archive(Mode mode) : mode_(mode) {}
  virtual ~Archive() = default;
  Archive(const Archive&) = delete;
  Archive& operator=(const Archive&) = delete;

  Mode mode() const { return mode_; }
  bool reading() const { return mode_ == Mode::kRead; }

  // ------------------------------------------------------------ values
  void visit(const std::string& key, double& v, const FieldOptions& o = {}) { number(key, v, o); }
  void visit(const std::string& key, long long& v, const FieldOptions& o = {}) { integer(key, v, o); }
  /// An int: the range defaults to that of int.
  void visit(const std::string& key, int& v, FieldOptions o = {});
  void visit(const std::string& key, bool& v, const FieldOptions& o = {}) { boolean(key, v, o); }
  void visit(const std::string& key, std::string& v, const FieldOptions& o = {}) { text(key, v, o); }
  void visit(const std::string& key, Eigen::MatrixXd& v, const FieldOptions& o = {}) { matrix(key, v, o); }
  /// A vector: a list of numbers, or one number for every entry (when `entries` gives the size).
  void visit(const std::string& key, Eigen::VectorXd& v, const FieldOptions& o = {}) { vector(key, v, o); }
  void visit(const std::string& key, std::vector<double>& v, const FieldOptions& o = {});
  /// A fixed-size vector (Eigen::Vector2d, ...): `entries` is its size.
  template <int N>
    requires(N > 0)
  void visit(const std::string& key, Eigen::Matrix<double, N, 1>& v, FieldOptions o = {}) {
    if (o.size < 0) o.size = N;
    Eigen::VectorXd d = v;
    vector(key, d, o);
    if (reading()) v = d;
  }
  /// A list of integers, each in [min, max]; `entries` gives the count.
  void visit(const std::string& key, std::vector<int>& v, const FieldOptions& o = {}) { integers(key, v, o); }
  /// `integrator: {rtol, atol, max_internal_step, max_num_steps}` (CVODE settings).
  void visit(const std::string& key, IntegratorSpec& v, const FieldOptions& o = {});
  /// A free-form YAML value kept as its tree (the `params:` a user's Python
  /// class receives): read as written (file and line kept), written back
  /// as it was, compared as its canonical text. Its contents are the
  /// consumer's to check.
  void visit(const std::string& key, Node& v, const FieldOptions& o = {}) { tree(key, v, o); }
  /// An enum, written as its name in `choices`.
  template <class E>
  void visit(const std::string& key, E& value, const Choices<E>& choices, const FieldOptions& o = {}) {
    std::string name = reading() ? std::string() : choices.name(value);
    choice(key, name, choices.names(), choices.what, o);
    if (reading() && !name.empty()) value = choices.value(name);
  }

  // --------------------------------------------------------- structure
  /// A nested map with its own field list: fields(Archive&, T&).
  template <class T, class F>
  void visit_map(const std::string& key, T& value, F&& fields, const FieldOptions& o = {}) {
    if (!begin_map(key, o)) return;
    fields(*this, value);
    end_map();
  }
  /// A list: fields(Archive&, T& item, std::size_t index) visits one item
  /// (key "" for the item itself, other keys for the fields of a map item).
  /// Reading replaces the list; `entries` gives the count.
  template <class T, class F>
  void visit_list(const std::string& key, std::vector<T>& items, F&& fields, const FieldOptions& o = {}) {
    std::size_t count = items.size();
    if (!begin_list(key, count, o)) return;
    if (mode_ == Mode::kSchema) {
      T probe{};
      begin_item(0);
      fields(*this, probe, std::size_t{0});
      end_item();
    } else {
      if (reading()) items.assign(count, T{});
      for (std::size_t i = 0; i < count; ++i) {
        begin_item(i);
        fields(*this, items[i], i);
        end_item();
      }
    }
    end_list();
  }
  /// A map {integer id: value}: fields(Archive&, V& value, int id) visits one
  /// value (key "" for the value itself). Reading replaces the map.
  template <class V, class F>
  void visit_keyed(const std::string& key, std::map<int, V>& entries, F&& fields, const FieldOptions& o = {}) {
    std::vector<long long> ids;
    for (const auto& entry : entries) ids.push_back(entry.first);
    if (!begin_keyed(key, ids, o)) return;
    if (mode_ == Mode::kSchema) {
      V probe{};
      begin_entry(0);
      fields(*this, probe, 0);
      end_entry();
    } else {
      if (reading()) entries.clear();
      for (long long id : ids) {
        begin_entry(id);
        V& v = reading() ? entries[static_cast<int>(id)] : entries.at(static_cast<int>(id));
        fields(*this, v, static_cast<int>(id));
        end_entry();
      }
    }
    end_keyed();
  }
  /// A field whose scenario form is not the member itself: get() gives the
  /// value to write and compare, set(v) stores what was read (set(get())
  /// must change nothing).
  template <class T, class Get, class Set>
  void visit_as(const std::string& key, Get&& get, Set&& set, const FieldOptions& o = {}) {
    T v = get();
    visit(key, v, o);
    if (reading()) set(std::move(v));
  }

  // -------------------------------------------------- reading only
  /// Reading: rejects the value of `key` ("" the current map or item) with
  /// `reason` unless `ok` (`file:line: key: reason` at the key if written,
  /// else at its map). Other modes: nothing.
  virtual void check(bool ok, const std::string& key, const std::string& reason) = 0;
  /// Reading: whether `key` is written (and not null) in the current map. Other modes: false.
  virtual bool present(const std::string& key) const = 0;
  /// Reading: the key path of `key` in the current map ("plant.sensors"). Other modes: `key`.
  virtual std::string path(const std::string& key) const = 0;
  /// Reading: the file in which `key` of the current map is written (the
  /// map's own file if absent), to resolve a path it names against. Other modes: "".
  virtual std::string origin_file(const std::string& key) const {
    (void)key;
    return "";
  }

 protected:
  virtual void number(const std::string& key, double& v, const FieldOptions& o) = 0;
  virtual void integer(const std::string& key, long long& v, const FieldOptions& o) = 0;
  virtual void boolean(const std::string& key, bool& v, const FieldOptions& o) = 0;
  virtual void text(const std::string& key, std::string& v, const FieldOptions& o) = 0;
  /// `name`: the value's name (reading: "" stays "" when absent).
  virtual void choice(const std::string& key, std::string& name, const std::vector<std::string>& names,
                      const std::string& what, const FieldOptions& o) = 0;
  virtual void matrix(const std::string& key, Eigen::MatrixXd& v, const FieldOptions& o) = 0;
  virtual void vector(const std::string& key, Eigen::VectorXd& v, const FieldOptions& o) = 0;
  virtual void integers(const std::string& key, std::vector<int>& v, const FieldOptions& o) = 0;
  virtual void tree(const std::string& key, Node& v, const FieldOptions& o) = 0;
  /// false: skip the map (absent and optional, or omitted).
  virtual bool begin_map(const std::string& key, const FieldOptions& o) = 0;
  virtual void end_map() = 0;
  /// `count`: in, the items of the member; out, the items to visit. false: skip the list.
  virtual bool begin_list(const std::string& key, std::size_t& count, const FieldOptions& o) = 0;
  virtual void begin_item(std::size_t index) = 0;
  virtual void end_item() = 0;
  virtual void end_list() = 0;
  /// `ids`: in, the member's keys; out, the keys to visit. false: skip the map.
  virtual bool begin_keyed(const std::string& key, std::vector<long long>& ids, const FieldOptions& o) = 0;
  virtual void begin_entry(long long id) = 0;
  virtual void end_entry() = 0;
  virtual void end_keyed() = 0;

 private:
  Mode mode_;
};

/// The field list of IntegratorSpec (`integrator:` of a plant or an agent kind).
void integrator_fields(Archive& a, IntegratorSpec& s);

}  // namespace resbed::spec
