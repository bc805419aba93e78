/// @file node.cpp
/// yaml-cpp parser events -> origin-tracking Node tree (within the limits of
/// limits.hpp), input files, --set overrides, deep merge.
///
/// yaml-cpp's own YAML::Load resolves an alias to the very node of its
/// anchor, so the loaded graph is a DAG (or, for `a: &s [1, *s]`, a cycle):
/// walking it expands every alias, exponentially for a "billion laughs"
/// file, forever for a cycle. The tree is therefore built here from the
/// parser's events (YAML::Parser + EventHandler), where an alias is expanded
/// by copying its anchored subtree with the node budget checked before the
/// copy, and an alias to an anchor still being built is an error.
#include "resbed/spec/node.hpp"

#include <algorithm>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/anchor.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>
#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <memory>
#include <optional>
#include <sstream>
#include <unordered_map>

#include "resbed/errors.hpp"

namespace resbed::spec {

namespace {

constexpr const char* kSetFile = "--set";

int line_of(const YAML::Mark& m, int fallback, int line_offset) {
  return m.is_null() || m.line < 0 ? fallback : m.line + 1 + line_offset;
}

/// "!!str" for yaml-cpp's "tag:yaml.org,2002:str"; "" for no explicit tag.
std::string display_tag(const std::string& tag) {
  if (tag.empty() || tag == "?" || tag == "!") return "";
  static const std::string kCore = "tag:yaml.org,2002:";
  if (tag.rfind(kCore, 0) == 0) return "!!" + tag.substr(kCore.size());
  return tag;
}

std::size_t count_nodes(const Node& n) {
  std::size_t c = 1;
  for (const Node& i : n.items) c += count_nodes(i);
  for (const Node& v : n.values) c += 1 + count_nodes(v);  // the key and the value
  return c;
}

int depth_of(const Node& n) {
  int d = 0;
  for (const Node& i : n.items) d = std::max(d, depth_of(i));
  for (const Node& v : n.values) d = std::max(d, depth_of(v));
  return (n.is_seq() || n.is_map()) ? d + 1 : 0;
}

/// Builds the Node tree from yaml-cpp's parser events.
class TreeBuilder final : public YAML::EventHandler {
 public:
  TreeBuilder(std::string file, int line_offset) : file_(std::move(file)), line_offset_(line_offset) {}

  /// The document (null if the text held none).
  Node take_root() {
    if (root_) return std::move(*root_);
    Node n;
    n.file = file_;
    n.line = 1 + line_offset_;
    return n;
  }

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}

  void OnAnchor(const YAML::Mark&, const std::string& name) override { anchor_name_ = name; }

  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    Node n = fresh(mark, Node::Kind::kNull);
    place(std::move(n), anchor, mark);
  }

  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                const std::string& value) override {
    Node n = fresh(mark, Node::Kind::kScalar);
    n.scalar = value;
    n.quoted = tag == "!";
    n.tag = display_tag(tag);
    place(std::move(n), anchor, mark);
  }

  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    auto it = anchors_.find(anchor);
    if (it == anchors_.end()) fail(mark, "alias to an unknown anchor");
    const Anchor& a = it->second;
    if (a.open) fail(mark, "alias *" + printable(a.name) + " refers to its own anchor");
    if (nodes_ + a.size > limits::kNodes)
      fail(mark, "alias expansion exceeds " + std::to_string(limits::kNodes) + " nodes (alias *" + printable(a.name) +
                     " of " + std::to_string(a.size) + " nodes)");
    if (static_cast<int>(stack_.size()) + a.depth > limits::kDepth)
      fail(mark, "nested deeper than " + std::to_string(limits::kDepth) + " levels (through alias *" +
                     printable(a.name) + ")");
    nodes_ += a.size;
    Node copy = *a.node;
    copy.line = line_here(mark);
    place(std::move(copy), YAML::NullAnchor, mark);
  }

  void OnSequenceStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(mark, Node::Kind::kSeq, tag, anchor);
  }
  void OnSequenceEnd() override { close(); }

  void OnMapStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    open(mark, Node::Kind::kMap, tag, anchor);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Frame {
    Node node;
    YAML::anchor_t anchor = YAML::NullAnchor;
    YAML::Mark mark;
    std::string segment;      ///< this collection's place in its parent: ".key" or "[i]"
    bool have_key = false;    ///< map: a key was read, its value comes next
    std::string key;
    int key_line = 0;
    std::unordered_map<std::string, int> key_lines;  ///< map: key -> line (duplicates)
  };
  struct Anchor {
    std::string name;
    bool open = true;  ///< its collection is still being built
    std::shared_ptr<const Node> node;
    std::size_t size = 0;
    int depth = 0;
  };

  /// The line a new node at `mark` gets: a map value its key's line.
  int line_here(const YAML::Mark& mark) const {
    if (!stack_.empty() && stack_.back().node.is_map() && stack_.back().have_key) return stack_.back().key_line;
    return line_of(mark, stack_.empty() ? 1 + line_offset_ : stack_.back().node.line, line_offset_);
  }

  /// The path segment of the next node placed into the top frame.
  std::string next_segment() const {
    if (stack_.empty()) return "";
    const Frame& f = stack_.back();
    if (f.node.is_seq()) return "[" + std::to_string(f.node.items.size()) + "]";
    return f.have_key ? "." + f.key : "";
  }

  /// The key path of the current position, up to its first list index (the
  /// key that holds the offending value: "plant.A", not "plant.A[0][0][0]").
  std::string path_here() const {
    std::string path;
    auto add = [&](const std::string& seg) {
      if (seg.empty() || seg[0] == '[') return false;
      path += path.empty() ? seg.substr(1) : seg;
      return true;
    };
    bool go = true;
    for (std::size_t i = 1; i < stack_.size() && go; ++i) go = add(stack_[i].segment);
    if (go) add(next_segment());
    return path.empty() ? "(root)" : path;
  }

  [[noreturn]] void fail(const YAML::Mark& mark, const std::string& reason) const {
    throw ScenarioError(file_, line_here(mark), path_here(), reason);
  }

  void count(const YAML::Mark& mark) {
    if (++nodes_ > limits::kNodes)
      fail(mark, "more than " + std::to_string(limits::kNodes) + " YAML nodes in one document");
  }

  Node fresh(const YAML::Mark& mark, Node::Kind kind) {
    count(mark);
    Node n;
    n.kind = kind;
    n.file = file_;
    n.line = line_here(mark);
    return n;
  }

  void register_anchor(YAML::anchor_t anchor) {
    if (anchor == YAML::NullAnchor) return;
    Anchor& a = anchors_[anchor];
    a = Anchor{};
    a.name = anchor_name_;
    anchor_name_.clear();
  }

  void open(const YAML::Mark& mark, Node::Kind kind, const std::string& tag, YAML::anchor_t anchor) {
    Frame f;
    f.node = fresh(mark, kind);
    f.node.tag = display_tag(tag);
    f.anchor = anchor;
    f.mark = mark;
    f.segment = next_segment();
    register_anchor(anchor);
    stack_.push_back(std::move(f));
    if (static_cast<int>(stack_.size()) > limits::kDepth)
      fail(mark, "nested deeper than " + std::to_string(limits::kDepth) + " levels");
  }

  void close() {
    Frame f = std::move(stack_.back());
    stack_.pop_back();
    if (f.node.is_map() && f.have_key) fail(f.mark, "map key without a value");  // not produced by yaml-cpp
    place(std::move(f.node), f.anchor, f.mark);
  }

  /// Puts a finished node into its parent (or makes it the root).
  void place(Node n, YAML::anchor_t anchor, const YAML::Mark& mark) {
    if (anchor != YAML::NullAnchor) {
      if (!n.is_seq() && !n.is_map()) register_anchor(anchor);  // scalars: registered on completion
      Anchor& a = anchors_[anchor];
      a.open = false;
      a.size = count_nodes(n);
      a.depth = depth_of(n);
      a.node = std::make_shared<const Node>(n);
    }
    if (stack_.empty()) {
      root_ = std::move(n);
      return;
    }
    Frame& parent = stack_.back();
    if (parent.node.is_seq()) {
      parent.node.items.push_back(std::move(n));
      return;
    }
    if (!parent.have_key) {
      const int key_line = line_of(mark, parent.node.line, line_offset_);
      if (!n.is_scalar())
        throw ScenarioError(file_, key_line, path_here() == "(root)" ? "yaml" : path_here(),
                            "map keys must be plain scalars");
      if (auto prev = parent.key_lines.find(n.scalar); prev != parent.key_lines.end())
        throw ScenarioError(file_, key_line, key_path(n.scalar),
                            "duplicate key (first defined at line " + std::to_string(prev->second) + ")");
      parent.key_lines.emplace(n.scalar, key_line);
      parent.have_key = true;
      parent.key = n.scalar;
      parent.key_line = key_line;
      return;
    }
    parent.node.keys.push_back(std::move(parent.key));
    parent.node.values.push_back(std::move(n));
    parent.have_key = false;
    parent.key.clear();
  }

  /// The full key path of `key` in the top frame ("a.b[2].key").
  std::string key_path(const std::string& key) const {
    std::string path;
    for (std::size_t i = 1; i < stack_.size(); ++i) {
      const std::string& seg = stack_[i].segment;
      path += (path.empty() && !seg.empty() && seg[0] == '.') ? seg.substr(1) : seg;
    }
    return path.empty() ? key : path + "." + key;
  }

  std::string file_;
  int line_offset_;
  std::vector<Frame> stack_;
  std::optional<Node> root_;
  std::unordered_map<YAML::anchor_t, Anchor> anchors_;
  std::string anchor_name_;
  std::size_t nodes_ = 0;
};

void set_origin(Node& n, const std::string& file, int line) {
  n.file = file;
  n.line = line;
}

const char* file_type(mode_t mode) {
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISDIR(mode)) return "a directory";
  return "not a file";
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
    case Kind::kScalar:
      if (!tag.empty()) return "a tagged scalar (" + printable(tag, 64) + " '" + printable(scalar) + "')";
      return quoted ? "the string \"" + printable(scalar) + "\"" : "'" + printable(scalar) + "'";
    case Kind::kSeq: return "a list";
    case Kind::kMap: return "a map";
  }
  return "?";
}

bool valid_utf8(const std::string& s) {
  std::size_t i = 0;
  const std::size_t n = s.size();
  while (i < n) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      ++i;
      continue;
    }
    int len = 0;
    unsigned cp = 0;
    if (c >= 0xC2 && c <= 0xDF) len = 2, cp = c & 0x1F;
    else if (c >= 0xE0 && c <= 0xEF) len = 3, cp = c & 0x0F;
    else if (c >= 0xF0 && c <= 0xF4) len = 4, cp = c & 0x07;
    else return false;
    if (i + static_cast<std::size_t>(len) > n) return false;
    for (int k = 1; k < len; ++k) {
      const unsigned char cc = static_cast<unsigned char>(s[i + static_cast<std::size_t>(k)]);
      if ((cc & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (cc & 0x3F);
    }
    if ((len == 3 && cp < 0x800) || (len == 4 && (cp < 0x10000 || cp > 0x10FFFF)) || (cp >= 0xD800 && cp <= 0xDFFF))
      return false;
    i += static_cast<std::size_t>(len);
  }
  return true;
}

std::string printable(const std::string& s, std::size_t max_bytes) {
  std::string out;
  const std::size_t n = s.size();
  std::size_t i = 0;
  auto hex = [&](unsigned char c) {
    static const char* digits = "0123456789abcdef";
    out += "\\x";
    out += digits[c >> 4];
    out += digits[c & 15];
  };
  while (i < n && i < max_bytes) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c == '\0') out += "\\0", ++i;
    else if (c == '\n') out += "\\n", ++i;
    else if (c == '\t') out += "\\t", ++i;
    else if (c == '\r') out += "\\r", ++i;
    else if (c < 0x20 || c == 0x7F) hex(c), ++i;
    else if (c < 0x80) out += static_cast<char>(c), ++i;
    else {
      // A multi-byte sequence is kept if it is valid UTF-8, else escaped byte by byte.
      std::size_t len = c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : c >= 0xC0 ? 2 : 1;
      if (len > 1 && i + len <= n && valid_utf8(s.substr(i, len))) {
        out.append(s, i, len);
        i += len;
      } else {
        hex(c);
        ++i;
      }
    }
  }
  if (i < n) out += "... (" + std::to_string(n) + " bytes)";
  return out;
}

std::string read_input_file(const std::string& path) {
  using P = InputFileError::Problem;
  if (const std::string why = path_problem(path); !why.empty()) throw InputFileError(P::kUnreadable, why);
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int err = errno;
    if (err == ENOENT || err == ENOTDIR) throw InputFileError(P::kMissing, "does not exist");
    throw InputFileError(P::kUnreadable, std::string("cannot be read: ") + std::strerror(err));
  }
  if (S_ISDIR(st.st_mode)) throw InputFileError(P::kDirectory, "is a directory");
  if (!S_ISREG(st.st_mode))
    throw InputFileError(P::kNotRegular, std::string("is not a regular file (") + file_type(st.st_mode) + ")");
  auto too_large = [](long long bytes) {
    throw InputFileError(P::kTooLarge, "has " + std::to_string(bytes) + " bytes, more than the limit of " +
                                           std::to_string(limits::kFileBytes));
  };
  if (static_cast<unsigned long long>(st.st_size) > limits::kFileBytes) too_large(st.st_size);
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) throw InputFileError(P::kUnreadable, std::string("cannot be read: ") + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  // The file may have been replaced between stat() and open(): look again.
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode))
    throw InputFileError(P::kNotRegular, std::string("is not a regular file (") + file_type(st.st_mode) + ")");
  std::string text;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t got = ::read(fd, buffer, sizeof buffer);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw InputFileError(P::kUnreadable, std::string("cannot be read: ") + std::strerror(errno));
    }
    if (got == 0) break;
    if (text.size() + static_cast<std::size_t>(got) > limits::kFileBytes)
      too_large(static_cast<long long>(text.size()) + got);  // it grew while being read
    text.append(buffer, static_cast<std::size_t>(got));
  }
  return text;
}

std::string path_problem(const std::string& path) {
  if (path.find('\0') != std::string::npos) return "path contains a NUL byte";
  if (path.size() > limits::kPathBytes)
    return "path too long (" + std::to_string(path.size()) + " bytes, at most " + std::to_string(limits::kPathBytes) + ")";
  std::size_t start = 0;
  while (start <= path.size()) {
    std::size_t end = path.find('/', start);
    if (end == std::string::npos) end = path.size();
    if (end - start > limits::kPathComponentBytes)
      return "file name too long (" + std::to_string(end - start) + " bytes, at most " +
             std::to_string(limits::kPathComponentBytes) + ")";
    start = end + 1;
  }
  return "";
}

Node parse_yaml(const std::string& text, const std::string& file, int line_offset) {
  if (text.size() > limits::kFileBytes)
    throw ScenarioError(file, 0, "file", "has " + std::to_string(text.size()) + " bytes, more than the limit of " +
                                             std::to_string(limits::kFileBytes));
  // YAML text cannot hold a raw NUL byte (yaml-cpp would read it as
  // something else and report a garbled value); "\0" in a double-quoted
  // string is the way to write one.
  if (const auto nul = text.find('\0'); nul != std::string::npos) {
    const auto line = static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(nul), '\n'));
    const auto line_start = text.rfind('\n', nul == 0 ? 0 : nul - 1);
    const std::size_t column = nul - (line_start == std::string::npos || nul == 0 ? 0 : line_start + 1) + 1;
    throw ScenarioError(file, line + 1 + line_offset, "yaml",
                        "a NUL byte at column " + std::to_string(column) +
                            ": YAML text cannot hold one (write \\0 inside a double-quoted string)");
  }
  std::istringstream in(text);
  TreeBuilder builder(file, line_offset);
  try {
    YAML::Parser parser(in);
    parser.HandleNextDocument(builder);
  } catch (const YAML::Exception& e) {
    const int line = e.mark.is_null() ? 1 + line_offset : e.mark.line + 1 + line_offset;
    throw ScenarioError(file, line, "yaml", "syntax error: " + e.msg);
  }
  return builder.take_root();
}

Node parse_yaml_file(const std::string& path) {
  std::string text;
  try {
    text = read_input_file(path);
  } catch (const InputFileError& e) {
    using P = InputFileError::Problem;
    const std::string reason = e.problem() == P::kDirectory ? "is a directory, not a scenario file"
                               : e.problem() == P::kMissing ? "cannot open scenario file: it does not exist"
                                                            : e.detail();
    throw ScenarioError(path, 0, "file", reason);
  }
  return parse_yaml(text, path);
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
          bad("list index '" + printable(idx) + "' is not a non-negative integer");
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
          if (std::isspace(static_cast<unsigned char>(c))) bad("whitespace in '" + printable(name) + "'");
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
    throw ScenarioError(kSetFile, e.line(), e.key() == "yaml" || e.key() == "(root)" || e.key() == "file"
                                                ? key
                                                : key + "." + e.key(),
                        (e.key() == "yaml" ? "invalid YAML value: " : "") + e.reason());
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
      // Digits only (checked above); an index beyond size_t is out of range like any other.
      size_t idx = 0;
      const auto res = std::from_chars(seg.name.data(), seg.name.data() + seg.name.size(), idx);
      const bool overflow = res.ec != std::errc() || res.ptr != seg.name.data() + seg.name.size();
      if (overflow || idx > cur->items.size()) {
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
                            "cannot set key '" + printable(seg.name) + "': the value is " + cur->describe() +
                                ", not a map");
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
  // An index of the keys, so that merging two maps of n keys is O(n), not O(n^2).
  std::unordered_map<std::string, std::size_t> position;
  position.reserve(out.keys.size());
  for (std::size_t i = 0; i < out.keys.size(); ++i) position.emplace(out.keys[i], i);
  for (size_t i = 0; i < base.keys.size(); ++i) {
    auto mine = position.find(base.keys[i]);
    if (mine == position.end()) {
      out.keys.push_back(base.keys[i]);
      out.values.push_back(base.values[i]);
    } else {
      out.values[mine->second] = deep_merge(base.values[i], out.values[mine->second]);
    }
  }
  return out;
}

}  // namespace resbed::spec
