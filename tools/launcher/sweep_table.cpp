// The tables of `resbed sweep`: see sweep_table.hpp.
#include "sweep_table.hpp"

#include <algorithm>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>
#include <map>
#include <set>

namespace resbed::sweep {
namespace {

constexpr std::size_t kArrayEntries = 8;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

bool is_scalar(const nlohmann::json& v) { return v.is_number() || v.is_boolean() || v.is_string() || v.is_null(); }

/// Adds `prefix` = value (scalars), prefix.n and prefix[i] (arrays of
/// scalars), prefix.key... (objects, when `nested`).
void flatten_into(Row& row, const std::string& prefix, const nlohmann::json& value, bool nested) {
  if (is_scalar(value)) {
    row.emplace_back(prefix, value);
    return;
  }
  if (value.is_array()) {
    if (!std::all_of(value.begin(), value.end(), is_scalar)) return;
    row.emplace_back(prefix + ".n", value.size());
    for (std::size_t i = 0; i < value.size() && i < kArrayEntries; ++i)
      row.emplace_back(prefix + "[" + std::to_string(i) + "]", value[i]);
    return;
  }
  if (value.is_object() && nested)
    for (const auto& [key, item] : value.items()) flatten_into(row, prefix + "." + key, item, nested);
}

}  // namespace

Row flatten_summary(const nlohmann::json& summary) {
  Row row;
  if (!summary.is_object()) return row;
  static const std::set<std::string> kWrittenBySweep = {"scenario", "seed", "transport"};
  for (const auto& [key, value] : summary.items())
    if (is_scalar(value) && !kWrittenBySweep.count(key)) row.emplace_back(key, value);
  if (const auto m = summary.find("metrics"); m != summary.end() && m->is_object())
    for (const auto& [key, value] : m->items()) flatten_into(row, "metrics." + key, value, true);
  // What code produced the run (resbed/provenance.hpp) and the plugins it loaded.
  if (const auto p = summary.find("provenance"); p != summary.end() && p->is_object())
    for (const auto& [key, value] : p->items()) flatten_into(row, "provenance." + key, value, false);
  if (const auto p = summary.find("plugins"); p != summary.end() && p->is_array())
    for (std::size_t i = 0; i < p->size(); ++i)
      for (const char* key : {"path", "sha256"})
        if ((*p)[i].is_object() && (*p)[i].contains(key))
          row.emplace_back("plugin[" + std::to_string(i) + "]." + key, (*p)[i][key]);
  if (const auto a = summary.find("agents"); a != summary.end() && a->is_array())
    for (const auto& agent : *a) {
      if (!agent.is_object() || !agent.contains("id") || !agent["id"].is_number_integer()) continue;
      const std::string prefix = "agent" + std::to_string(agent["id"].get<long long>());
      for (const auto& [key, value] : agent.items())
        if (key != "id") flatten_into(row, prefix + "." + key, value, false);
    }
  if (const auto a = summary.find("attacks"); a != summary.end() && a->is_array())
    for (const auto& attack : *a) {
      if (!attack.is_object() || !attack.contains("name") || !attack["name"].is_string()) continue;
      const std::string prefix = "attack." + attack["name"].get<std::string>();
      for (const auto& [key, value] : attack.items())
        if (key != "name" && key != "kind" && value.is_number()) row.emplace_back(prefix + "." + key, value);
      if (const auto w = attack.find("active_windows"); w != attack.end() && w->is_array()) {
        double total = 0.0;
        std::size_t count = 0;
        for (const auto& window : *w)
          if (window.is_array() && window.size() == 2 && window[0].is_number() && window[1].is_number()) {
            total += window[1].get<double>() - window[0].get<double>();
            ++count;
          }
        row.emplace_back(prefix + ".windows", count);
        row.emplace_back(prefix + ".active_s", total);
      }
    }
  return row;
}

double student_t_quantile(double p, double dof) {
  const boost::math::students_t distribution(dof);
  return boost::math::quantile(distribution, p);
}

SampleStats describe(const std::vector<double>& samples) {
  std::vector<double> x;
  for (const double v : samples)
    if (std::isfinite(v)) x.push_back(v);
  SampleStats s{x.size(), kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN};
  if (x.empty()) return s;
  std::sort(x.begin(), x.end());
  const std::size_t n = x.size();
  double sum = 0.0;
  for (const double v : x) sum += v;
  s.mean = sum / static_cast<double>(n);
  s.min = x.front();
  s.max = x.back();
  s.median = n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
  if (n >= 2) {
    double ss = 0.0;
    for (const double v : x) ss += (v - s.mean) * (v - s.mean);
    s.std = std::sqrt(ss / static_cast<double>(n - 1));
    const double half = student_t_quantile(0.975, static_cast<double>(n - 1)) * s.std / std::sqrt(static_cast<double>(n));
    s.ci95_low = s.mean - half;
    s.ci95_high = s.mean + half;
  }
  return s;
}

double numeric(const Row& row, const std::string& column) {
  for (const auto& [key, value] : row)
    if (key == column) {
      if (value.is_number()) return value.get<double>();
      if (value.is_boolean()) return value.get<bool>() ? 1.0 : 0.0;
      return kNaN;
    }
  return kNaN;
}

std::vector<std::string> columns_of(const std::vector<Row>& rows, const std::vector<std::string>& leading) {
  std::vector<std::string> columns = leading;
  std::set<std::string> seen(leading.begin(), leading.end());
  for (const Row& row : rows)
    for (const auto& [key, value] : row)
      if (seen.insert(key).second) columns.push_back(key);
  return columns;
}

std::vector<std::string> metric_columns(const std::vector<Row>& rows, const std::vector<std::string>& identity) {
  const std::set<std::string> skip(identity.begin(), identity.end());
  std::vector<std::string> out;
  std::set<std::string> numeric_columns;
  for (const Row& row : rows)
    for (const auto& [key, value] : row)
      if ((value.is_number() || value.is_boolean()) && !skip.count(key) && key.rfind("provenance.", 0) != 0)
        numeric_columns.insert(key);
  for (const std::string& c : columns_of(rows, {}))
    if (numeric_columns.count(c)) out.push_back(c);
  return out;
}

std::vector<Row> aggregate(const std::vector<Row>& rows, const std::vector<std::string>& cell_columns,
                           const std::vector<std::string>& metrics) {
  auto cell_key = [&](const Row& row) {
    std::vector<std::string> key;
    for (const std::string& c : cell_columns) {
      auto it = std::find_if(row.begin(), row.end(), [&](const auto& kv) { return kv.first == c; });
      key.push_back(it == row.end() ? std::string() : it->second.dump());
    }
    return key;
  };
  std::vector<std::vector<std::string>> order;
  std::map<std::vector<std::string>, std::vector<const Row*>> cells;
  for (const Row& row : rows) {
    const auto key = cell_key(row);
    if (!cells.count(key)) order.push_back(key);
    cells[key].push_back(&row);
  }
  std::vector<Row> out;
  for (const auto& key : order) {
    const std::vector<const Row*>& members = cells[key];
    for (const std::string& metric : metrics) {
      std::vector<double> samples;
      for (const Row* row : members) {
        const bool succeeded = numeric(*row, "success") == 1.0;
        if (metric == "success" || succeeded) samples.push_back(numeric(*row, metric));
      }
      const SampleStats s = describe(samples);
      if (s.n == 0) continue;
      Row r;
      for (const std::string& c : cell_columns) {
        auto it = std::find_if(members.front()->begin(), members.front()->end(),
                               [&](const auto& kv) { return kv.first == c; });
        r.emplace_back(c, it == members.front()->end() ? nlohmann::json() : it->second);
      }
      r.emplace_back("metric", metric);
      r.emplace_back("n", s.n);
      r.emplace_back("mean", s.mean);
      r.emplace_back("std", s.std);
      r.emplace_back("median", s.median);
      r.emplace_back("min", s.min);
      r.emplace_back("max", s.max);
      r.emplace_back("ci95_low", s.ci95_low);
      r.emplace_back("ci95_high", s.ci95_high);
      out.push_back(std::move(r));
    }
  }
  return out;
}

std::string csv_field(const nlohmann::json& value) {
  std::string text;
  if (value.is_null()) return {};
  if (value.is_boolean()) return value.get<bool>() ? "true" : "false";
  if (value.is_number_float()) {
    const double v = value.get<double>();
    if (!std::isfinite(v)) return {};
    text = value.dump();
  } else if (value.is_number()) {
    text = value.dump();
  } else if (value.is_string()) {
    text = value.get<std::string>();
  } else {
    text = value.dump();
  }
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string to_csv(const std::vector<Row>& rows, const std::vector<std::string>& columns) {
  std::string out;
  for (std::size_t i = 0; i < columns.size(); ++i) out += (i ? "," : "") + csv_field(columns[i]);
  out += "\n";
  for (const Row& row : rows) {
    std::map<std::string, const nlohmann::json*> by_key;
    for (const auto& [key, value] : row) by_key.emplace(key, &value);
    for (std::size_t i = 0; i < columns.size(); ++i) {
      if (i) out += ",";
      if (const auto it = by_key.find(columns[i]); it != by_key.end()) out += csv_field(*it->second);
    }
    out += "\n";
  }
  return out;
}

}  // namespace resbed::sweep
