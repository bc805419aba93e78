/// @file per_agent_list.hpp
/// A field that lists one entry per agent, each naming its agent under
/// `agent:` (the sensor lists of plant kinds: `plant.sensors`). Read with
/// exactly N entries (N from the topology), agent ids in 1..N without
/// duplicates, and kept sorted by agent id; T has an `int agent` member.
///
///   spec::visit_per_agent(a, "sensors", s.sensors, ctx.agent_count, "sensor",
///                         [&](spec::Archive& a, SensorSpec& s) { a.visit("C", s.C, ...); },
///                         spec::field("one sensor per agent"));
#pragma once

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "resbed/spec/archive.hpp"
#include "resbed/spec/reader.hpp"

namespace resbed::spec {

/// `fields(Archive&, T&)` visits an entry's fields besides `agent`; `what`
/// names an entry in messages ("sensor").
template <class T, class F>
void visit_per_agent(Archive& a, const std::string& key, std::vector<T>& items, int agent_count,
                     const std::string& what, F&& fields, FieldOptions o) {
  const std::string n = std::to_string(agent_count);
  o.required().entries(agent_count, "", "expected one " + what + " per agent (N = " + n + " from topology)");
  const std::string list_path = a.path(key);
  std::map<int, std::size_t> seen;
  a.visit_list(key, items, [&](Archive& a, T& item, std::size_t i) {
    a.visit("agent", item.agent, field("the agent that receives this " + what).required());
    a.check(item.agent >= 1 && item.agent <= agent_count, "agent",
            "agent id must be in 1.." + n + ", got " + std::to_string(item.agent));
    const auto [first, fresh] = seen.emplace(item.agent, i);
    a.check(fresh, "agent",
            "duplicate " + what + " for agent " + std::to_string(item.agent) + " (also " + index(list_path, first->second) + ")");
    fields(a, item);
  }, o);
  if (a.reading()) std::stable_sort(items.begin(), items.end(), [](const T& x, const T& y) { return x.agent < y.agent; });
}

}  // namespace resbed::spec
