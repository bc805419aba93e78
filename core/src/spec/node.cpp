/// @file node.cpp
/// yaml-cpp -> origin-tracking Node tree, --set overrides, deep merge.
#include "resbed/spec/node.hpp"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <fstream>
#include <sstream>

#include "resbed/errors.hpp"

namespace resbed::spec {

namespace {

constexpr const char* kSetFile = "--set";

int line_of(const YAML::Node& n, int fallback, int line_offset) {
  const YAML::Mark m = n.Mark();
  return m.is_null() || m.line < 0 ? fallback : m.line + 1 + line_offset;
}

Node convert(const YAML::Node& y, const std::string& file, int line, int line_offset) {
  Node n;
  n.file = file;
  n.line = line;
  switch (y.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null:
      n.kind = Node::Kind::kNull;
      break;
    case YAML::NodeType::Scalar:
      n.kind = Node::Kind::kScalar;
      n.scalar = y.Scalar();
      n.quoted = y.Tag() == "!";
      break;
    case YAML::NodeType::Sequence:
      n.kind = Node::Kind::kSeq;
      for (const auto& item : y) {
        n.items.push_back(convert(item, file, line_of(item, line, line_offset), line_offset));
      }
      break;
    case YAML::NodeType::Map:
      n.kind = Node::Kind::kMap;
      for (const auto& kv : y) {
        const int key_line = line_of(kv.first, line, line_offset);
        if (!kv.first.IsScalar()) {
          throw ScenarioError(file, key_line, "yaml", "map keys must be plain scalars");
        }
        const std::string key = kv.first.Scalar();
        if (const Node* prev = n.find(key)) {
          throw ScenarioError(file, key_line, key,
                              "duplicate key (first defined at line " + std::to_string(prev->line) + ")");
        }
        n.keys.push_back(key);
        n.values.push_back(convert(kv.second, file, key_line, line_offset));
      }
      break;
  }
  return n;
}

void set_origin(Node& n, const std::string& file, int line) {
  n.file = file;
  n.line = line;
}

}  // namespace

const Node* Node::find(const std::string& key) const {
  for (size_t i = 0; i < keys.size(); ++i) {
    if (keys[i] == key) return &values[i];
  }
  return nullptr;
}

Node* Node::find(const std::string& key) {
  return const_cast<Node*>(static_cast<const Node*>(this)->find(key));
}

std::string Node::describe() const {
  switch (kind) {
    case Kind::kNull: return "nothing (null)";
    case Kind::kScalar: return quoted ? "the string \"" + scalar + "\"" : "'" + scalar + "'";
    case Kind::kSeq: return "a list";
    case Kind::kMap: return "a map";
  }
  return "?";
}

Node parse_yaml(const std::string& text, const std::string& file, int line_offset) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    const int line = e.mark.is_null() ? 1 : e.mark.line + 1 + line_offset;
    throw ScenarioError(file, line, "yaml", "syntax error: " + e.msg);
  }
  return convert(root, file, line_of(root, 1 + line_offset, line_offset), line_offset);
}

Node parse_yaml_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path, 0, "file", "cannot open scenario file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_yaml(ss.str(), path);
}

void apply_override(Node& root, const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ScenarioError(kSetFile, 1, text, "override must read key.path=value (e.g. duration=600)");
  }
  const std::string key = text.substr(0, eq);
  const std::string value_text = text.substr(eq + 1);

  // Tokenise the key path: names separated by '.', list indices as [n] or .n
  struct Seg {
    std::string name;
    bool index = false;  // written as [n]: must address a list
  };
  std::vector<Seg> segs;
  {
    size_t i = 0;
    auto bad = [&](const std::string& why) {
      throw ScenarioError(kSetFile, 1, key, "malformed key path: " + why);
    };
    while (i < key.size()) {
      if (key[i] == '[') {
        const auto close = key.find(']', i);
        if (close == std::string::npos) bad("missing ']'");
        const std::string idx = key.substr(i + 1, close - i - 1);
        if (idx.empty() || idx.find_first_not_of("0123456789") != std::string::npos) {
          bad("list index '" + idx + "' is not a non-negative integer");
        }
        segs.push_back({idx, true});
        i = close + 1;
        if (i < key.size() && key[i] != '.' && key[i] != '[') bad("expected '.' or '[' after ']'");
        if (i < key.size() && key[i] == '.') {
          ++i;
          if (i == key.size()) bad("trailing '.'");
        }
      } else {
        size_t j = i;
        while (j < key.size() && key[j] != '.' && key[j] != '[') ++j;
        const std::string name = key.substr(i, j - i);
        if (name.empty()) bad("empty component");
        for (char c : name) {
          if (std::isspace(static_cast<unsigned char>(c))) bad("whitespace in '" + name + "'");
        }
        segs.push_back({name, false});
        i = j;
        if (i < key.size() && key[i] == '.') {
          ++i;
          if (i == key.size()) bad("trailing '.'");
        }
      }
    }
    if (segs.empty()) bad("empty");
  }

  // Every node of the value reports "--set"; lines are those inside the value.
  Node value;
  try {
    value = parse_yaml(value_text, kSetFile);
  } catch (const ScenarioError& e) {
    throw ScenarioError(kSetFile, e.line(), key, "invalid YAML value: " + e.reason());
  }

  Node* cur = &root;
  std::string path;
  for (size_t s = 0; s < segs.size(); ++s) {
    const Seg& seg = segs[s];
    const bool digits = seg.name.find_first_not_of("0123456789") == std::string::npos;
    const bool as_index = seg.index || (digits && cur->is_seq());
    const std::string here = path;
    path += as_index ? "[" + seg.name + "]" : (path.empty() ? "" : ".") + seg.name;
    const bool last = s + 1 == segs.size();
    Node* next = nullptr;
    if (as_index) {
      if (cur->is_null()) {
        cur->kind = Node::Kind::kSeq;
        set_origin(*cur, kSetFile, 1);
      }
      if (!cur->is_seq()) {
        throw ScenarioError(kSetFile, 1, here.empty() ? key : here,
                            "cannot index [" + seg.name + "]: the value is " + cur->describe() + ", not a list");
      }
      const size_t idx = std::stoul(seg.name);
      if (idx > cur->items.size()) {
        throw ScenarioError(kSetFile, 1, path,
                            "list index out of range (the list has " + std::to_string(cur->items.size()) +
                                " entries; use [" + std::to_string(cur->items.size()) + "] to append)");
      }
      if (idx == cur->items.size()) {
        Node fresh;
        set_origin(fresh, kSetFile, 1);
        cur->items.push_back(fresh);
      }
      next = &cur->items[idx];
    } else {
      if (cur->is_null()) {
        cur->kind = Node::Kind::kMap;
        set_origin(*cur, kSetFile, 1);
      }
      if (!cur->is_map()) {
        throw ScenarioError(kSetFile, 1, here.empty() ? key : here,
                            "cannot set key '" + seg.name + "': the value is " + cur->describe() + ", not a map");
      }
      next = cur->find(seg.name);
      if (next == nullptr) {
        Node fresh;
        set_origin(fresh, kSetFile, 1);
        cur->keys.push_back(seg.name);
        cur->values.push_back(fresh);
        next = &cur->values.back();
      }
    }
    if (last) {
      *next = value;
    }
    cur = next;
  }
}

Node deep_merge(const Node& base, const Node& over) {
  if (!base.is_map() || !over.is_map()) return over;
  Node out = over;
  for (size_t i = 0; i < base.keys.size(); ++i) {
    Node* mine = out.find(base.keys[i]);
    if (mine == nullptr) {
      out.keys.push_back(base.keys[i]);
      out.values.push_back(base.values[i]);
    } else {
      *mine = deep_merge(base.values[i], *mine);
    }
  }
  return out;
}

}  // namespace resbed::spec
