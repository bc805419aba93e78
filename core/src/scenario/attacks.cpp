/// @file attacks.cpp
/// `attacks:`: link selectors, activation windows and per-kind parameters
/// (docs/attacks.md), and their canonical YAML.
#include <algorithm>
#include <charconv>
#include <limits>
#include <map>
#include <set>

#include "loader_parts.hpp"
#include "resbed/messages.hpp"
#include "resbed/registry.hpp"
#include "resbed/spec/limits.hpp"
#include "resbed/spec/reader.hpp"

namespace resbed::loader {

using namespace spec;

namespace {

constexpr int node_id_plant = node_id::kPlant;

/// A link selector taken apart by hand (no std::regex: its backtracking
/// recurses once per character and overflows the stack on long input).
/// Grammar, with optional whitespace around every token:
///   KIND ':' ( '*' | J '->' I | 'plant' '->' I | I '->' 'plant' '#' C ),  KIND in measurement|estimate|actuation
class SelectorText {
 public:
  explicit SelectorText(const std::string& s) : s_(s) {}
  void skip_space() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\v' ||
                              s_[i_] == '\f' || s_[i_] == '\r'))
      ++i_;
  }
  bool literal(const char* text) {
    skip_space();
    const std::size_t n = std::char_traits<char>::length(text);
    if (s_.compare(i_, n, text) != 0) return false;
    i_ += n;
    return true;
  }
  /// Digits as text ("" if none).
  std::string digits() {
    skip_space();
    const std::size_t start = i_;
    while (i_ < s_.size() && s_[i_] >= '0' && s_[i_] <= '9') ++i_;
    return s_.substr(start, i_ - start);
  }
  bool at_end() {
    skip_space();
    return i_ == s_.size();
  }

 private:
  const std::string& s_;
  std::size_t i_ = 0;
};

/// The value of a digit string, or -1 if it does not fit in 63 bits.
long long count_of(const std::string& digits) {
  long long v = 0;
  const auto res = std::from_chars(digits.data(), digits.data() + digits.size(), v);
  return res.ec == std::errc() && res.ptr == digits.data() + digits.size() ? v : -1;
}

/// Resolves one link selector against the scenario's links.
std::vector<LinkId> resolve_selector(const Node& n, const std::string& path, const Scenario& sc,
                                     const std::vector<LinkId>& all) {
  if (n.is_scalar() && n.scalar.size() > limits::kSelectorBytes)
    fail(n, path, "link selector longer than " + std::to_string(limits::kSelectorBytes) + " characters (" +
                      std::to_string(n.scalar.size()) + ")");
  const std::string s = text(n, path);
  const std::string shown = "'" + printable(s) + "'";
  const std::string usage =
      " (expected estimate:J->I, measurement:plant->I, actuation:I->plant#C, or estimate:*, measurement:*, actuation:*)";
  auto unknown = [&]() { fail(n, path, "unknown link selector " + shown + usage); };
  SelectorText in(s);
  std::string kind;
  for (const char* k : {"measurement", "estimate", "actuation"})
    if (kind.empty() && in.literal(k)) kind = k;
  if (kind.empty() || !in.literal(":")) unknown();
  const int N = sc.agent_count();
  const LinkKind lk = kind == "measurement" ? LinkKind::kMeasurement : kind == "estimate" ? LinkKind::kEstimate : LinkKind::kActuation;
  if (in.literal("*")) {
    if (!in.at_end()) unknown();
    std::vector<LinkId> out;
    for (const auto& l : all) {
      if (l.kind == lk) out.push_back(l);
    }
    if (out.empty()) fail(n, path, shown + " selects no link (the scenario has no " + kind + " links)");
    return out;
  }
  auto agent_id = [&](const std::string& t) {
    const long long v = count_of(t);
    if (v < 1 || v > N)
      fail(n, path, shown + ": agent " + printable(t, 24) + " does not exist (agents are 1.." + std::to_string(N) + ")");
    return static_cast<int>(v);
  };
  LinkId link;
  link.kind = lk;
  if (lk == LinkKind::kEstimate) {
    const std::string from = in.digits();
    if (from.empty() || !in.literal("->")) unknown();
    const std::string to = in.digits();
    if (to.empty() || !in.at_end()) unknown();
    link.from = agent_id(from);
    link.to = agent_id(to);
    if (link.from == link.to || !(sc.topology.adjacency(link.to - 1, link.from - 1) > 0.0)) {
      fail(n, path, shown + " is not a link: agent " + std::to_string(link.to) + " does not receive from agent " +
                        std::to_string(link.from) + " (a_" + std::to_string(link.to) + std::to_string(link.from) + " = 0)");
    }
  } else if (lk == LinkKind::kMeasurement) {
    if (!in.literal("plant") || !in.literal("->")) unknown();
    const std::string to = in.digits();
    if (to.empty() || !in.at_end()) unknown();
    link.from = node_id_plant;
    link.to = agent_id(to);
  } else {
    const std::string from = in.digits();
    if (from.empty() || !in.literal("->") || !in.literal("plant") || !in.literal("#")) unknown();
    const std::string channel = in.digits();
    if (channel.empty() || !in.at_end()) unknown();
    link.from = agent_id(from);
    link.to = node_id_plant;
    const long long inputs = static_cast<long long>(sc.plant.descriptor.input_channel_sizes.size());
    const long long c = count_of(channel);
    if (c < 0 || c > std::numeric_limits<int>::max())
      fail(n, path, shown + ": channel " + printable(channel, 24) + " out of range (the plant has " +
                        std::to_string(inputs) + " input channel" + (inputs == 1 ? "" : "s") + ")");
    link.channel = static_cast<int>(c);
    if (std::find(all.begin(), all.end(), link) == all.end()) {
      fail(n, path, shown + " is not a link: agent " + std::to_string(link.from) + " declares no actuation of input channel " +
                        std::to_string(link.channel));
    }
  }
  return {link};
}

}  // namespace

void parse_attacks(const Node* n, Scenario& sc) {
  if (n == nullptr) return;
  const Node& list = seq(*n, "attacks", true);
  if (list.items.size() > limits::kAttacks)
    fail(list, "attacks", std::to_string(list.items.size()) + " attacks, more than the limit of " +
                              std::to_string(limits::kAttacks));
  const std::vector<LinkId> all = sc.links();
  std::map<std::string, size_t> names;
  const Registry& reg = registry();
  const std::vector<std::string> kind_names = reg.attack_kinds();
  for (size_t k = 0; k < list.items.size(); ++k) {
    const std::string ap = index("attacks", k);
    const Node& item = list.items[k];
    if (!item.is_map()) fail(item, ap, "expected a map, got " + item.describe());
    // The kind decides which keys are allowed, so read it first.
    const Node* kind_node = item.find("kind");
    if (kind_node == nullptr) fail(item, child(ap, "kind"), "missing required key 'kind'");
    const std::string kind = nonempty_text(*kind_node, child(ap, "kind"));
    const AttackKindEntry* entry = reg.attack(kind);
    if (entry == nullptr)
      fail(*kind_node, child(ap, "kind"),
           "unknown attack kind '" + printable(kind) + "' (supported: " + join(kind_names) + ")" + suggestion(kind, kind_names));
    // The shared keys, the activation keys the kind takes, then its own.
    std::vector<std::string> shared{"name", "kind", "links", "channels"};
    for (ActivationSpec::Mode m : entry->activations) shared.push_back(activation_key(m));
    std::vector<std::string> allowed = shared;
    allowed.insert(allowed.end(), entry->fields.keys.begin(), entry->fields.keys.end());
    MapReader ar(item, ap, allowed);
    AttackSpec at;
    at.kind = kind;
    at.name = identifier(ar.req("name"), ar.path("name"));
    if (auto it = names.find(at.name); it != names.end()) {
      fail(ar.req("name"), ar.path("name"), "duplicate attack name '" + printable(at.name) + "' (also attacks[" + std::to_string(it->second) + "])");
    }
    names[at.name] = k;

    // Links, and which kinds of link this attack may target.
    const Node& ln = seq(ar.req("links"), ar.path("links"));
    if (ln.items.empty()) fail(ln, ar.path("links"), "an attack needs at least one link selector");
    std::set<LinkId> links;
    for (size_t i = 0; i < ln.items.size(); ++i) {
      const std::string lp = index(ar.path("links"), i);
      for (const auto& l : resolve_selector(ln.items[i], lp, sc, all)) {
        if (!entry->link_kinds.empty() &&
            std::find(entry->link_kinds.begin(), entry->link_kinds.end(), l.kind) == entry->link_kinds.end())
          fail(ln.items[i], lp, entry->link_kinds_reason + ", got '" + to_string(l) + "'");
        links.insert(l);
      }
    }
    at.links.assign(links.begin(), links.end());

    // Channels of the measurement links.
    if (const Node* cn = ar.opt("channels")) {
      const Node& cl = seq(*cn, ar.path("channels"));
      if (cl.items.empty()) fail(cl, ar.path("channels"), "give at least one channel, or leave 'channels' out for all");
      std::vector<const LinkId*> meas;
      for (const auto& l : at.links)
        if (l.kind == LinkKind::kMeasurement) meas.push_back(&l);
      if (meas.empty())
        fail(*cn, ar.path("channels"), "'channels' selects sensor channels, but the attack targets no measurement link");
      std::set<int> chans;
      for (size_t i = 0; i < cl.items.size(); ++i) {
        const std::string cp = index(ar.path("channels"), i);
        const long long c = integer(cl.items[i], cp);
        for (const LinkId* l : meas) {
          const SensorDescriptor* sensor = sc.plant.descriptor.sensor_of(l->to);
          const int count = sensor ? static_cast<int>(sensor->channel_sizes.size()) : 0;
          if (c < 0 || c >= count)
            fail(cl.items[i], cp, "channel " + std::to_string(c) + " out of range: the sensor of agent " +
                                      std::to_string(l->to) + " has channels 0.." + std::to_string(count - 1));
        }
        if (!chans.insert(static_cast<int>(c)).second) fail(cl.items[i], cp, "duplicate channel " + std::to_string(c));
      }
      at.channels.assign(chans.begin(), chans.end());
    } else if (!entry->channels_required.empty()) {
      fail(item, ar.path("channels"), "missing required key 'channels' (" + entry->channels_required + ")");
    }

    // Activation.
    std::vector<std::string> modes;
    for (ActivationSpec::Mode m : entry->activations) modes.push_back(activation_key(m));
    int given = 0;
    for (const std::string& m : modes) given += ar.has(m) ? 1 : 0;
    if (given > 1) fail(item, ap, "give at most one of " + join(modes) + " (got " + std::to_string(given) + ")");
    if (const Node* v = ar.opt("intervals")) {
      at.activation.mode = ActivationSpec::Mode::kIntervals;
      at.activation.intervals = interval_list(*v, ar.path("intervals"));
    } else if (const Node* v = ar.opt("from")) {
      at.activation.mode = ActivationSpec::Mode::kFrom;
      at.activation.from = non_negative(*v, ar.path("from"));
    } else if (const Node* v = ar.opt("random")) {
      at.activation.mode = ActivationSpec::Mode::kRandom;
      const std::string rp = ar.path("random");
      MapReader rr(*v, rp, {"min_duration", "max_duration", "min_gap", "max_gap", "start", "end"});
      if (!v->is_map()) fail(*v, rp, "expected a map {min_duration, max_duration, min_gap, max_gap[, start, end]}");
      ActivationSpec& a = at.activation;
      a.min_duration = positive(rr.req("min_duration"), rr.path("min_duration"));
      a.max_duration = positive(rr.req("max_duration"), rr.path("max_duration"));
      if (a.max_duration < a.min_duration)
        fail(rr.req("max_duration"), rr.path("max_duration"), "must be >= min_duration " + fmt(a.min_duration));
      a.min_gap = positive(rr.req("min_gap"), rr.path("min_gap"));
      a.max_gap = positive(rr.req("max_gap"), rr.path("max_gap"));
      if (a.max_gap < a.min_gap) fail(rr.req("max_gap"), rr.path("max_gap"), "must be >= min_gap " + fmt(a.min_gap));
      if (const Node* s = rr.opt("start")) a.start = non_negative(*s, rr.path("start"));
      if (const Node* e = rr.opt("end")) {
        a.end = positive(*e, rr.path("end"));
        if (!(a.end > a.start)) fail(*e, rr.path("end"), "must be > start " + fmt(a.start));
      }
    } else if (const Node* v = ar.opt("periodic")) {
      at.activation.mode = ActivationSpec::Mode::kPeriodic;
      const std::string pp = ar.path("periodic");
      MapReader pr(*v, pp, {"period", "on_time", "phase", "start", "end"});
      if (!v->is_map()) fail(*v, pp, "expected a map {period, on_time[, phase, start, end]}");
      ActivationSpec& a = at.activation;
      a.period = positive(pr.req("period"), pr.path("period"));
      a.on = positive(pr.req("on_time"), pr.path("on_time"));
      if (!(a.on < a.period))
        fail(pr.req("on_time"), pr.path("on_time"), "must be < period " + fmt(a.period) + " (else the windows overlap)");
      if (const Node* s = pr.opt("phase")) {
        a.phase = non_negative(*s, pr.path("phase"));
        if (!(a.phase < a.period)) fail(*s, pr.path("phase"), "must be < period " + fmt(a.period));
      }
      if (const Node* s = pr.opt("start")) a.start = non_negative(*s, pr.path("start"));
      if (const Node* e = pr.opt("end")) {
        a.end = positive(*e, pr.path("end"));
        if (!(a.end > a.start)) fail(*e, pr.path("end"), "must be > start " + fmt(a.start));
      }
    }

    // The kind's own keys, through its field list.
    at.spec = entry->fields.read(item, ap, attack_context(sc, at), shared);
    sc.attacks.push_back(std::move(at));
  }
}

void write_attacks(Writer& w, const Scenario& sc) {
  const std::vector<AttackSpec>& attacks = sc.attacks;
  w.key("attacks");
  w.begin_seq(attacks.empty());
  for (const auto& at : attacks) {
    w.begin_map();
    w.text("name", at.name);
    w.text("kind", at.kind);
    w.key("links");
    w.begin_seq(true);
    for (const auto& l : at.links) w.quoted(to_string(l));
    w.end_seq();
    if (!at.channels.empty()) {
      w.key("channels");
      w.begin_seq(true);
      for (int c : at.channels) w.integer(c);
      w.end_seq();
    }
    const ActivationSpec& act = at.activation;
    switch (act.mode) {
      case ActivationSpec::Mode::kAlways: break;
      case ActivationSpec::Mode::kIntervals:
        w.key("intervals");
        w.begin_seq(true);
        for (const auto& [a, b] : act.intervals) w.interval(a, b);
        w.end_seq();
        break;
      case ActivationSpec::Mode::kFrom: w.number("from", act.from); break;
      case ActivationSpec::Mode::kRandom:
        w.key("random");
        w.begin_map(true);
        w.number("min_duration", act.min_duration);
        w.number("max_duration", act.max_duration);
        w.number("min_gap", act.min_gap);
        w.number("max_gap", act.max_gap);
        w.number("start", act.start);
        if (act.end > 0.0) w.number("end", act.end);
        w.end_map();
        break;
      case ActivationSpec::Mode::kPeriodic:
        w.key("periodic");
        w.begin_map(true);
        w.number("period", act.period);
        w.number("on_time", act.on);
        w.number("phase", act.phase);
        w.number("start", act.start);
        if (act.end > 0.0) w.number("end", act.end);
        w.end_map();
        break;
    }
    const AttackKindEntry* entry = registry().attack(at.kind);
    if (entry == nullptr) throw Error("scenario_to_yaml: attack kind '" + at.kind + "' is not registered");
    spec::WriteArchive fields(w);
    entry->fields.visit(fields, at.spec, attack_context(sc, at));
    w.end_map();
  }
  w.end_seq();
}

}  // namespace resbed::loader
