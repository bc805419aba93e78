/// @file archives.hpp
/// The archives a field list (archive.hpp) runs on: reading a scenario
/// section, writing it, flattening it for a comparison, listing its schema.
/// The registry (registry.hpp) runs every kind's field list on them; a kind
/// itself only sees spec::Archive.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "resbed/spec/archive.hpp"
#include "resbed/spec/node.hpp"
#include "resbed/spec/writer.hpp"

namespace resbed::spec {

/// Where each field of a section was written, for the checks of a kind's
/// validate step after reading: fail("W", reason) reports at the node of W
/// if it was written, else at the nearest written map around it.
class FieldOrigins {
 public:
  FieldOrigins(const Node& section, std::string path) : section_(&section), path_(std::move(path)) {}
  /// Whether `key` (a key path relative to the section: "W", "sensors[1].agent") was written.
  bool has(const std::string& key) const { return nodes_.count(key) != 0; }
  [[noreturn]] void fail(const std::string& key, const std::string& reason) const;
  /// The full key path of `key` ("agents[0].event_resilient.varpi0").
  std::string path(const std::string& key) const;
  void add(const std::string& key, const Node& node) { nodes_[key] = &node; }
  /// The node written at `key`, or nullptr (its `file` resolves paths written relative to it).
  const Node* node(const std::string& key) const {
    auto it = nodes_.find(key);
    return it == nodes_.end() ? nullptr : it->second;
  }

 private:
  const Node* section_;
  std::string path_;
  std::map<std::string, const Node*> nodes_;
};

/// Reads the map `section` (key path `path`) with a field list whose schema
/// is `schema` (SchemaArchive). Unknown keys are rejected up front at every
/// level, with a suggestion (`extra_keys`: keys of the section the caller
/// reads itself, such as plant.model; listed first). `designing`: the
/// scenario is loaded for its design, designed gains may be absent.
class ReadArchive final : public Archive {
 public:
  ReadArchive(const Node& section, std::string path, const FieldInfo& schema, bool designing,
              const std::vector<std::string>& extra_keys = {});
  /// The archive keeps `section` and `schema`: they must outlive it.
  ReadArchive(const Node&&, std::string, const FieldInfo&, bool, const std::vector<std::string>& = {}) = delete;
  ReadArchive(const Node&, std::string, const FieldInfo&&, bool, const std::vector<std::string>& = {}) = delete;
  const FieldOrigins& origins() const { return origins_; }

  void check(bool ok, const std::string& key, const std::string& reason) override;
  bool present(const std::string& key) const override;
  std::string path(const std::string& key) const override;
  std::string origin_file(const std::string& key) const override;

 protected:
  void number(const std::string& key, double& v, const FieldOptions& o) override;
  void integer(const std::string& key, long long& v, const FieldOptions& o) override;
  void boolean(const std::string& key, bool& v, const FieldOptions& o) override;
  void text(const std::string& key, std::string& v, const FieldOptions& o) override;
  void choice(const std::string& key, std::string& name, const std::vector<std::string>& names,
              const std::string& what, const FieldOptions& o) override;
  void matrix(const std::string& key, Eigen::MatrixXd& v, const FieldOptions& o) override;
  void vector(const std::string& key, Eigen::VectorXd& v, const FieldOptions& o) override;
  void integers(const std::string& key, std::vector<int>& v, const FieldOptions& o) override;
  void tree(const std::string& key, Node& v, const FieldOptions& o) override;
  bool begin_map(const std::string& key, const FieldOptions& o) override;
  void end_map() override;
  bool begin_list(const std::string& key, std::size_t& count, const FieldOptions& o) override;
  void begin_item(std::size_t index) override;
  void end_item() override;
  void end_list() override;
  bool begin_keyed(const std::string& key, std::vector<long long>& ids, const FieldOptions& o) override;
  void begin_entry(long long id) override;
  void end_entry() override;
  void end_keyed() override;

 private:
  struct Frame {
    const Node* node;       ///< the map, list, item or entry being read (never nullptr)
    std::string path;       ///< its full key path
    std::string rel;        ///< its key path relative to the section
    const FieldInfo* info;  ///< its schema
    std::map<long long, std::string> entry_keys;  ///< a keyed map: id -> the key as written
  };
  /// The node of `key` in the current frame (nullptr: absent; null values too with null_is_absent).
  const Node* find(const std::string& key, const FieldOptions& o) const;
  /// The schema of `key` in the current frame; resbed::Error if the field list did not list it.
  const FieldInfo& info(const std::string& key) const;
  /// The node of `key`, recorded as its origin; nullptr if absent and optional (or
  /// designed while designing); "missing required key" otherwise.
  const Node* take(const std::string& key, const FieldOptions& o);
  std::string rel(const std::string& key) const;
  /// Opens a frame on a map node, checking its keys against `schema`.
  void push_map(const Node& n, std::string path, std::string rel, const FieldInfo& schema,
                const std::vector<std::string>& extra_keys = {});

  std::vector<Frame> frames_;
  FieldOrigins origins_;
  bool designing_;
};

/// Writes a field list into the map `writer` has open (canonical YAML).
class WriteArchive final : public Archive {
 public:
  explicit WriteArchive(Writer& writer) : Archive(Mode::kWrite), w_(writer) { frames_.push_back({false, false}); }

  void check(bool, const std::string&, const std::string&) override {}
  bool present(const std::string&) const override { return false; }
  std::string path(const std::string& key) const override { return key; }

 protected:
  void number(const std::string& key, double& v, const FieldOptions& o) override;
  void integer(const std::string& key, long long& v, const FieldOptions& o) override;
  void boolean(const std::string& key, bool& v, const FieldOptions& o) override;
  void text(const std::string& key, std::string& v, const FieldOptions& o) override;
  void choice(const std::string& key, std::string& name, const std::vector<std::string>& names,
              const std::string& what, const FieldOptions& o) override;
  void matrix(const std::string& key, Eigen::MatrixXd& v, const FieldOptions& o) override;
  void vector(const std::string& key, Eigen::VectorXd& v, const FieldOptions& o) override;
  void integers(const std::string& key, std::vector<int>& v, const FieldOptions& o) override;
  void tree(const std::string& key, Node& v, const FieldOptions& o) override;
  bool begin_map(const std::string& key, const FieldOptions& o) override;
  void end_map() override;
  bool begin_list(const std::string& key, std::size_t& count, const FieldOptions& o) override;
  void begin_item(std::size_t index) override;
  void end_item() override;
  void end_list() override;
  bool begin_keyed(const std::string& key, std::vector<long long>& ids, const FieldOptions& o) override;
  void begin_entry(long long id) override;
  void end_entry() override;
  void end_keyed() override;

 private:
  struct Frame {
    bool item = false;      ///< a list item or keyed entry: its map opens with its first named field
    bool map_open = false;  ///< such an item's map was opened
  };
  /// Whether the field is written; if so, emits its key (opening an item's map first).
  bool key(const std::string& key, const FieldOptions& o);

  Writer& w_;
  std::vector<Frame> frames_;
};

/// One field of a flattened spec: its key path and its value as canonical text.
struct FieldValue {
  std::string path;   ///< "sensors[0].C", "L_per_neighbour.2"
  std::string value;  ///< "5", "true", "\"tanh(0.2*t)\"", "2x1 [[1], [0]]", "2 entries"
};

/// Flattens a field list into FieldValues, every field included (omitted
/// ones too; alternative spellings not), for a field-by-field comparison.
class FieldListArchive final : public Archive {
 public:
  explicit FieldListArchive(std::string prefix = "") : Archive(Mode::kList) { paths_.push_back(std::move(prefix)); }
  const std::vector<FieldValue>& values() const { return values_; }

  void check(bool, const std::string&, const std::string&) override {}
  bool present(const std::string&) const override { return false; }
  std::string path(const std::string& key) const override { return key; }

 protected:
  void number(const std::string& key, double& v, const FieldOptions& o) override;
  void integer(const std::string& key, long long& v, const FieldOptions& o) override;
  void boolean(const std::string& key, bool& v, const FieldOptions& o) override;
  void text(const std::string& key, std::string& v, const FieldOptions& o) override;
  void choice(const std::string& key, std::string& name, const std::vector<std::string>& names,
              const std::string& what, const FieldOptions& o) override;
  void matrix(const std::string& key, Eigen::MatrixXd& v, const FieldOptions& o) override;
  void vector(const std::string& key, Eigen::VectorXd& v, const FieldOptions& o) override;
  void integers(const std::string& key, std::vector<int>& v, const FieldOptions& o) override;
  void tree(const std::string& key, Node& v, const FieldOptions& o) override;
  bool begin_map(const std::string& key, const FieldOptions& o) override;
  void end_map() override;
  bool begin_list(const std::string& key, std::size_t& count, const FieldOptions& o) override;
  void begin_item(std::size_t index) override;
  void end_item() override;
  void end_list() override;
  bool begin_keyed(const std::string& key, std::vector<long long>& ids, const FieldOptions& o) override;
  void begin_entry(long long id) override;
  void end_entry() override;
  void end_keyed() override;

 private:
  std::string at(const std::string& key) const;
  void add(const std::string& key, const FieldOptions& o, std::string value);

  std::vector<std::string> paths_;
  std::vector<FieldValue> values_;
};

/// The differences of two flattened specs, one line per field:
/// "mu: 5 != 50", "sensors[2].C: absent != 1x2 [[1, 0]]".
std::vector<std::string> differences(const std::vector<FieldValue>& a, const std::vector<FieldValue>& b);

/// "5", "true", "2x1 [[1], [0]]", "[1, 2]": canonical text of a value (FieldListArchive, defaults in schemas).
std::string value_text(double v);
std::string value_text(const Eigen::MatrixXd& M);
std::string value_text(const Eigen::VectorXd& v);
/// A free-form tree in one line: `{gain: 2, names: ["a", b]}` (quoted scalars quoted).
std::string value_text(const Node& tree);
/// "> 0", ">= 1", "in (0, 1]": a number's bounds as options give them ("" without any).
std::string bounds_text(const FieldOptions& o);

/// Lists a field list's schema: run the field list on a default spec with a
/// listing context (no scenario). A key listed twice is a resbed::Error.
class SchemaArchive final : public Archive {
 public:
  SchemaArchive() : Archive(Mode::kSchema) { root_.kind = FieldInfo::Kind::kMap; stack_.push_back(&root_); }
  /// The schema: a map whose children are the fields.
  const FieldInfo& schema() const { return root_; }

  void check(bool, const std::string&, const std::string&) override {}
  bool present(const std::string&) const override { return false; }
  std::string path(const std::string& key) const override { return key; }

 protected:
  void number(const std::string& key, double& v, const FieldOptions& o) override;
  void integer(const std::string& key, long long& v, const FieldOptions& o) override;
  void boolean(const std::string& key, bool& v, const FieldOptions& o) override;
  void text(const std::string& key, std::string& v, const FieldOptions& o) override;
  void choice(const std::string& key, std::string& name, const std::vector<std::string>& names,
              const std::string& what, const FieldOptions& o) override;
  void matrix(const std::string& key, Eigen::MatrixXd& v, const FieldOptions& o) override;
  void vector(const std::string& key, Eigen::VectorXd& v, const FieldOptions& o) override;
  void integers(const std::string& key, std::vector<int>& v, const FieldOptions& o) override;
  void tree(const std::string& key, Node& v, const FieldOptions& o) override;
  bool begin_map(const std::string& key, const FieldOptions& o) override;
  void end_map() override;
  bool begin_list(const std::string& key, std::size_t& count, const FieldOptions& o) override;
  void begin_item(std::size_t index) override;
  void end_item() override;
  void end_list() override;
  bool begin_keyed(const std::string& key, std::vector<long long>& ids, const FieldOptions& o) override;
  void begin_entry(long long id) override;
  void end_entry() override;
  void end_keyed() override;

 private:
  /// Adds `key` to the current map (or describes the current item for key ""), returning it.
  FieldInfo& add(const std::string& key, FieldInfo::Kind kind, std::string type, const FieldOptions& o);

  FieldInfo root_;
  std::vector<FieldInfo*> stack_;
};

/// The fields of a schema as text, one key a line (nested ones indented):
///   "mu: number > 0, default 50: the high gain mu of the K-filters"
///   "K: matrix, designed (a gains file may set it): K_i, the gain on the own measurement"
std::string describe_fields(const FieldInfo& schema, const std::string& indent = "");

}  // namespace resbed::spec
