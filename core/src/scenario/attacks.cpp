/// @file attacks.cpp
/// `attacks:`: link selectors, activation windows and per-kind parameters
/// (docs/attacks.md), and their canonical YAML.
#include <algorithm>
#include <charconv>
#include <map>
#include <regex>
#include <set>

#include "loader_parts.hpp"
#include "resbed/messages.hpp"
#include "resbed/spec/reader.hpp"

namespace resbed::loader {

using namespace spec;

namespace {

constexpr int node_id_plant = node_id::kPlant;

/// Resolves one link selector against the scenario's links.
std::vector<LinkId> resolve_selector(const Node& n, const std::string& path, const Scenario& sc,
                                     const std::vector<LinkId>& all) {
  const std::string s = text(n, path);
  static const std::regex kind_re(R"(^\s*(measurement|estimate|actuation)\s*:\s*(.*?)\s*$)");
  static const std::regex est_re(R"(^(\d+)\s*->\s*(\d+)$)");
  static const std::regex meas_re(R"(^plant\s*->\s*(\d+)$)");
  static const std::regex act_re(R"(^(\d+)\s*->\s*plant\s*#\s*(\d+)$)");
  const std::string usage =
      " (expected estimate:J->I, measurement:plant->I, actuation:I->plant#C, or estimate:*, measurement:*, actuation:*)";
  std::smatch m;
  if (!std::regex_match(s, m, kind_re)) fail(n, path, "unknown link selector '" + s + "'" + usage);
  const std::string kind = m[1], spec = m[2];
  const int N = sc.agent_count();
  const LinkKind lk = kind == "measurement" ? LinkKind::kMeasurement : kind == "estimate" ? LinkKind::kEstimate : LinkKind::kActuation;
  if (spec == "*") {
    std::vector<LinkId> out;
    for (const auto& l : all) {
      if (l.kind == lk) out.push_back(l);
    }
    if (out.empty()) fail(n, path, "'" + s + "' selects no link (the scenario has no " + kind + " links)");
    return out;
  }
  auto agent_id = [&](const std::string& t) {
    long long v = 0;
    std::from_chars(t.data(), t.data() + t.size(), v);
    if (v < 1 || v > N) fail(n, path, "'" + s + "': agent " + t + " does not exist (agents are 1.." + std::to_string(N) + ")");
    return static_cast<int>(v);
  };
  std::smatch a;
  LinkId link;
  link.kind = lk;
  if (lk == LinkKind::kEstimate) {
    if (!std::regex_match(spec, a, est_re)) fail(n, path, "unknown link selector '" + s + "'" + usage);
    link.from = agent_id(a[1]);
    link.to = agent_id(a[2]);
    if (link.from == link.to || !(sc.topology.adjacency(link.to - 1, link.from - 1) > 0.0)) {
      fail(n, path, "'" + s + "' is not a link: agent " + std::to_string(link.to) + " does not receive from agent " +
                        std::to_string(link.from) + " (a_" + std::to_string(link.to) + std::to_string(link.from) + " = 0)");
    }
  } else if (lk == LinkKind::kMeasurement) {
    if (!std::regex_match(spec, a, meas_re)) fail(n, path, "unknown link selector '" + s + "'" + usage);
    link.from = node_id_plant;
    link.to = agent_id(a[1]);
  } else {
    if (!std::regex_match(spec, a, act_re)) fail(n, path, "unknown link selector '" + s + "'" + usage);
    link.from = agent_id(a[1]);
    link.to = node_id_plant;
    link.channel = std::stoi(a[2]);
    if (std::find(all.begin(), all.end(), link) == all.end()) {
      fail(n, path, "'" + s + "' is not a link: agent " + std::to_string(link.from) + " declares no actuation of input channel " +
                        std::to_string(link.channel));
    }
  }
  return {link};
}

/// The per-kind keys of an attack (besides name, kind, links, channels).
const std::map<std::string, std::vector<std::string>>& attack_keys() {
  static const std::map<std::string, std::vector<std::string>> keys{
      {"dos", {"intervals", "from", "random", "periodic", "probability"}},
      {"fdi", {"intervals", "from", "bias", "signal", "scale", "value"}},
      {"sparse", {"intervals", "from", "signal"}},
      {"replay", {"record", "play_at"}},
      {"actuator_fault", {"from", "delta", "elements"}},
      {"delay", {"intervals", "from", "steps"}},
  };
  return keys;
}


}  // namespace

void parse_attacks(const Node* n, Scenario& sc) {
  if (n == nullptr) return;
  const Node& list = seq(*n, "attacks", true);
  const std::vector<LinkId> all = sc.links();
  std::map<std::string, size_t> names;
  std::string kinds_text;
  for (const auto& k : attack_kinds()) kinds_text += (kinds_text.empty() ? "" : ", ") + k;
  for (size_t k = 0; k < list.items.size(); ++k) {
    const std::string ap = index("attacks", k);
    const Node& item = list.items[k];
    if (!item.is_map()) fail(item, ap, "expected a map, got " + item.describe());
    // The kind decides which keys are allowed, so read it first.
    const Node* kind_node = item.find("kind");
    if (kind_node == nullptr) fail(item, child(ap, "kind"), "missing required key 'kind'");
    const std::string kind = nonempty_text(*kind_node, child(ap, "kind"));
    const auto kind_keys = attack_keys().find(kind);
    if (kind_keys == attack_keys().end())
      fail(*kind_node, child(ap, "kind"), "unknown attack kind '" + kind + "' (supported: " + kinds_text + ")");
    std::vector<std::string> allowed{"name", "kind", "links", "channels"};
    allowed.insert(allowed.end(), kind_keys->second.begin(), kind_keys->second.end());
    MapReader ar(item, ap, allowed);
    AttackSpec at;
    at.kind = kind;
    at.name = nonempty_text(ar.req("name"), ar.path("name"));
    if (auto it = names.find(at.name); it != names.end()) {
      fail(ar.req("name"), ar.path("name"), "duplicate attack name '" + at.name + "' (also attacks[" + std::to_string(it->second) + "])");
    }
    names[at.name] = k;

    // Links, and which kinds of link this attack may target.
    const Node& ln = seq(ar.req("links"), ar.path("links"));
    if (ln.items.empty()) fail(ln, ar.path("links"), "an attack needs at least one link selector");
    std::set<LinkId> links;
    for (size_t i = 0; i < ln.items.size(); ++i) {
      const std::string lp = index(ar.path("links"), i);
      for (const auto& l : resolve_selector(ln.items[i], lp, sc, all)) {
        if ((kind == "sparse") && l.kind != LinkKind::kMeasurement)
          fail(ln.items[i], lp, "a sparse sensor attack targets measurement links only, got '" + to_string(l) + "'");
        if (kind == "actuator_fault" && l.kind != LinkKind::kActuation)
          fail(ln.items[i], lp, "an actuator fault targets actuation links only, got '" + to_string(l) + "'");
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
    } else if (kind == "sparse") {
      fail(item, ar.path("channels"), "missing required key 'channels' (a sparse attack acts on a fixed subset of channels)");
    }

    // Activation.
    const char* modes[] = {"intervals", "from", "random", "periodic"};
    int given = 0;
    for (const char* m : modes) given += ar.has(m) ? 1 : 0;
    if (given > 1) fail(item, ap, "give at most one of intervals, from, random, periodic (got " + std::to_string(given) + ")");
    if (const Node* v = ar.opt("intervals")) {
      at.activation.mode = ActivationSpec::Mode::kIntervals;
      at.dos.intervals = interval_list(*v, ar.path("intervals"));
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
    } else if (kind == "dos" && !ar.has("probability")) {
      fail(item, ap, "a dos attack needs one of intervals, from, random, periodic (or probability for the whole run)");
    } else if (kind == "actuator_fault") {
      fail(item, ar.path("from"), "missing required key 'from' (the fault time T)");
    }

    // Per-kind parameters.
    if (kind == "dos") {
      if (const Node* v = ar.opt("probability")) {
        at.drop_probability = number(*v, ar.path("probability"));
        if (!(at.drop_probability > 0.0 && at.drop_probability <= 1.0))
          fail(*v, ar.path("probability"), "must be in (0, 1], got " + fmt(at.drop_probability));
      }
    } else if (kind == "fdi") {
      int count = 0;
      for (const char* m : {"bias", "signal", "scale", "value"}) count += ar.has(m) ? 1 : 0;
      if (count != 1)
        fail(item, ap, "an fdi attack needs exactly one of bias, signal, scale, value (got " + std::to_string(count) + ")");
      for (const char* m : {"bias", "scale", "value"}) {
        if (const Node* v = ar.opt(m)) {
          at.fdi_mode = m;
          at.fdi_value = number(*v, ar.path(m));
        }
      }
      if (const Node* v = ar.opt("signal")) {
        at.fdi_mode = "signal";
        at.signal = nonempty_text(*v, ar.path("signal"));
        check_expression(*v, ar.path("signal"), at.signal);
      }
    } else if (kind == "sparse") {
      const Node& v = ar.req("signal");
      at.fdi_mode = "signal";
      at.signal = nonempty_text(v, ar.path("signal"));
      check_expression(v, ar.path("signal"), at.signal);
    } else if (kind == "replay") {
      at.record = interval(ar.req("record"), ar.path("record"));
      const Node& pn = ar.req("play_at");
      at.play_at = non_negative(pn, ar.path("play_at"));
      if (at.play_at < at.record.second)
        fail(pn, ar.path("play_at"), "playback [" + fmt(at.play_at) + ", " + fmt(at.play_at + at.record.second - at.record.first) +
                                         ") overlaps the recording window [" + fmt(at.record.first) + ", " +
                                         fmt(at.record.second) + "); play_at must be >= " + fmt(at.record.second));
    } else if (kind == "actuator_fault") {
      const Node& dn = ar.req("delta");
      at.delta = number(dn, ar.path("delta"));
      if (at.delta == 0.0) fail(dn, ar.path("delta"), "must be non-zero (u -> delta * u; a lost actuator is a dos)");
      if (const Node* en = ar.opt("elements")) {
        const Node& el = seq(*en, ar.path("elements"));
        if (el.items.empty()) fail(el, ar.path("elements"), "give at least one element, or leave 'elements' out for all");
        std::set<int> chosen;
        for (size_t i = 0; i < el.items.size(); ++i) {
          const std::string ep = index(ar.path("elements"), i);
          const long long e = integer(el.items[i], ep);
          for (const LinkId& l : at.links) {
            const int size = sc.plant.descriptor.input_channel_sizes.at(static_cast<size_t>(l.channel));
            if (e < 0 || e >= size)
              fail(el.items[i], ep, "element " + std::to_string(e) + " out of range: input channel " +
                                        std::to_string(l.channel) + " has entries 0.." + std::to_string(size - 1));
          }
          if (!chosen.insert(static_cast<int>(e)).second) fail(el.items[i], ep, "duplicate element " + std::to_string(e));
        }
        at.elements.assign(chosen.begin(), chosen.end());
      }
    } else if (kind == "delay") {
      const Node& dn = ar.req("steps");
      const long long d = integer(dn, ar.path("steps"));
      if (d < 1 || d > 1000000) fail(dn, ar.path("steps"), "must be in 1..1000000, got " + std::to_string(d));
      at.delay_steps = static_cast<int>(d);
    }
    sc.attacks.push_back(std::move(at));
  }
}

void write_attacks(Writer& w, const std::vector<AttackSpec>& attacks) {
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
        for (const auto& [a, b] : at.dos.intervals) w.interval(a, b);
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
    if (at.kind == "dos" && at.drop_probability != 1.0) w.number("probability", at.drop_probability);
    if (at.kind == "fdi" && at.fdi_mode != "signal") w.number(at.fdi_mode, at.fdi_value);
    if ((at.kind == "fdi" || at.kind == "sparse") && at.fdi_mode == "signal") w.quoted("signal", at.signal);
    if (at.kind == "replay") {
      w.key("record");
      w.interval(at.record.first, at.record.second);
      w.number("play_at", at.play_at);
    }
    if (at.kind == "actuator_fault") w.number("delta", at.delta);
    if (at.kind == "actuator_fault" && !at.elements.empty()) {
      w.key("elements");
      w.begin_seq(true);
      for (int e : at.elements) w.integer(e);
      w.end_seq();
    }
    if (at.kind == "delay") w.integer("steps", at.delay_steps);
    w.end_map();
  }
  w.end_seq();
}

}  // namespace resbed::loader
