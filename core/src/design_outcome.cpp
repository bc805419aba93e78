#include "resbed/design_outcome.hpp"

#include <cmath>

#include "resbed/spec/writer.hpp"

namespace resbed {

namespace {

/// A container whose entries are all scalars (written in flow style).
bool flat(const nlohmann::ordered_json& j) {
  for (const auto& v : j)
    if (v.is_structured() && !(v.is_array() && flat(v))) return false;
  return true;
}

/// A JSON tree as YAML: containers of scalars in flow style, others in block style.
void emit(spec::Writer& w, const nlohmann::ordered_json& j) {
  switch (j.type()) {
    case nlohmann::ordered_json::value_t::object:
      w.begin_map(flat(j));
      for (const auto& [k, v] : j.items()) {
        w.key(k);
        emit(w, v);
      }
      w.end_map();
      break;
    case nlohmann::ordered_json::value_t::array:
      w.begin_seq(flat(j));
      for (const auto& v : j) emit(w, v);
      w.end_seq();
      break;
    case nlohmann::ordered_json::value_t::boolean: w.boolean(j.get<bool>()); break;
    case nlohmann::ordered_json::value_t::number_integer: w.integer(j.get<long long>()); break;
    case nlohmann::ordered_json::value_t::number_unsigned: w.integer(static_cast<long long>(j.get<unsigned long long>())); break;
    case nlohmann::ordered_json::value_t::number_float: {
      const double v = j.get<double>();
      if (std::isfinite(v)) w.number(v);
      else w.text(std::isnan(v) ? ".nan" : (v > 0 ? ".inf" : "-.inf"));
      break;
    }
    case nlohmann::ordered_json::value_t::string: w.quoted(j.get<std::string>()); break;
    default: w.text("~"); break;
  }
}

}  // namespace

std::string gains_file_yaml(const DesignOutcome& outcome, const std::string& scenario_path,
                            const std::string& scenario_name) {
  spec::Writer w;
  std::string header = "resbed design " + scenario_path + " -- " + outcome.title;
  for (const std::string& line : outcome.comments) header += "\n" + line;
  w.comment(header);
  w.begin_map();
  w.text("section", outcome.section);
  w.text("scenario", scenario_name);
  for (const auto& [k, v] : outcome.facts.items()) {
    w.key(k);
    emit(w, v);
  }
  w.key("agents");
  w.begin_seq();
  for (const AgentGainSet& a : outcome.agents) {
    w.begin_map();
    w.integer("id", a.id);
    for (const auto& [name, g] : a.gains) {
      if (g.scalar) w.number(name, g.value(0, 0));
      else w.matrix(name, g.value);
    }
    w.end_map();
  }
  w.end_seq();
  w.end_map();
  return w.str() + "\n";
}

}  // namespace resbed
