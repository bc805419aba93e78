#include "middlebox_merge.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "resbed/errors.hpp"
#include "resbed/output_file.hpp"
#include "resbed/run_summary.hpp"

namespace resbed {
namespace {

struct Row {
  std::vector<long long> order;  ///< step, phase, key
  std::string text;              ///< the row without its order cell
};

/// The rows of one part; `header` is set to its header without `order`.
std::vector<Row> read_part(const std::string& path, std::string& header) {
  std::vector<Row> rows;
  std::ifstream in(path);
  if (!in) return rows;  // a middlebox that wrote nothing
  std::string line;
  if (!std::getline(in, line)) return rows;
  const auto cut = line.rfind(',');
  if (cut == std::string::npos || line.substr(cut + 1) != "order")
    throw OutputError(path + ": the part of a split middlebox has no last column 'order'");
  header = line.substr(0, cut);
  while (std::getline(in, line)) {
    const auto at = line.rfind(',');
    if (at == std::string::npos) throw OutputError(path + ": a row without its order cell: " + line);
    Row row;
    std::istringstream order(line.substr(at + 1));
    for (long long v; order >> v;) row.order.push_back(v);
    row.text = line.substr(0, at);
    rows.push_back(std::move(row));
  }
  return rows;
}

void merge_trace(const std::string& traces, const std::string& base, int middleboxes) {
  std::string header;
  std::vector<std::vector<Row>> parts;
  std::vector<std::string> paths;
  for (int m = 1; m <= middleboxes; ++m) {
    paths.push_back(traces + "/" + base + ".part-" + std::to_string(m) + ".csv");
    parts.push_back(read_part(paths.back(), header));
  }
  if (header.empty()) return;  // no middlebox began
  // Stable k-way merge: on equal order the lower part first (equal orders
  // only arise for the rows of one sample, which one part holds).
  std::vector<std::size_t> next(parts.size(), 0);
  std::string text = header + "\n";
  for (;;) {
    int best = -1;
    for (std::size_t p = 0; p < parts.size(); ++p)
      if (next[p] < parts[p].size() &&
          (best < 0 || parts[p][next[p]].order < parts[static_cast<std::size_t>(best)][next[static_cast<std::size_t>(best)]].order))
        best = static_cast<int>(p);
    if (best < 0) break;
    const auto b = static_cast<std::size_t>(best);
    const std::vector<long long>& order = parts[b][next[b]].order;
    // Every row of this sample, from its part, in its order.
    while (next[b] < parts[b].size() && parts[b][next[b]].order == order) text += parts[b][next[b]++].text + "\n";
  }
  write_file(traces + "/" + base + ".csv", text);
  for (const std::string& path : paths) std::filesystem::remove(path);
}

/// Adds every number of `from` to the same place in `into` (same shape).
void add_counts(nlohmann::json& into, const nlohmann::json& from) {
  if (into.is_number_unsigned() && from.is_number_unsigned()) {
    into = into.get<uint64_t>() + from.get<uint64_t>();
  } else if (into.is_object() && from.is_object()) {
    for (auto it = into.begin(); it != into.end(); ++it)
      if (from.contains(it.key())) add_counts(it.value(), from[it.key()]);
  } else if (into.is_array() && from.is_array() && into.size() == from.size()) {
    for (std::size_t i = 0; i < into.size(); ++i) add_counts(into[i], from[i]);
  }
}

void merge_stats(const std::string& stats, int middleboxes) {
  nlohmann::json merged;
  uint32_t least = 0;
  bool any = false;
  for (int m = 1; m <= middleboxes; ++m) {
    const nlohmann::json part = read_json(stats + "/attacker.part-" + std::to_string(m) + ".json");
    if (!part.is_object()) continue;
    const uint32_t steps = part.value("steps_completed", 0u);
    if (!any) {
      merged = part;
      least = steps;
      any = true;
      continue;
    }
    least = std::min(least, steps);
    // The windows of an attack are the same in every part; only counters add up.
    for (const char* section : {"links", "attacks"})
      if (merged.contains(section) && part.contains(section)) {
        nlohmann::json& into = merged[section];
        const nlohmann::json& from = part[section];
        if (!into.is_array() || !from.is_array() || into.size() != from.size())
          throw OutputError(stats + ": the middleboxes' " + section + " differ in shape");
        for (std::size_t i = 0; i < into.size(); ++i)
          for (auto it = into[i].begin(); it != into[i].end(); ++it)
            if (it->is_number_unsigned() && from[i].contains(it.key())) add_counts(it.value(), from[i][it.key()]);
      }
  }
  if (!any) return;
  merged["steps_completed"] = least;
  write_file_atomically(stats + "/attacker.json", merged.dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
}

}  // namespace

std::string merge_middlebox_outputs(const std::string& out_dir, int middleboxes) {
  if (middleboxes <= 1) return "";
  try {
    merge_stats(out_dir + "/stats", middleboxes);
    for (const char* base : {"attack_log", "transmissions"}) merge_trace(out_dir + "/traces", base, middleboxes);
  } catch (const Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("merging the middleboxes' outputs: ") + e.what();
  }
  return "";
}

}  // namespace resbed
