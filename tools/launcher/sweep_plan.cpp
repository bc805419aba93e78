// The plan of `resbed sweep`: see sweep_plan.hpp.
#include "sweep_plan.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "resbed/errors.hpp"

namespace resbed::sweep {
namespace {

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

uint64_t parse_unsigned(const std::string& token, const std::string& whole) {
  if (token.empty() || token.find_first_not_of("0123456789") != std::string::npos)
    throw Error("--seeds " + whole + ": '" + token + "' is not a non-negative integer");
  try {
    return std::stoull(token);
  } catch (const std::exception&) {
    throw Error("--seeds " + whole + ": '" + token + "' is out of range");
  }
}

uint64_t fnv1a(const std::string& text) {
  uint64_t hash = 0xCBF29CE484222325ULL;
  for (const unsigned char c : text) {
    hash ^= c;
    hash *= 0x100000001B3ULL;
  }
  return hash;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

std::vector<uint64_t> parse_seeds(const std::string& text) {
  // First the ranges and their sizes, so that the count is known (and
  // bounded) before a single seed is expanded.
  std::vector<std::pair<uint64_t, uint64_t>> ranges;
  uint64_t count = 0;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) {
    part = trim(part);
    const auto dash = part.find('-');
    uint64_t first = 0, last = 0;
    if (dash == std::string::npos) {
      first = last = parse_unsigned(part, text);
    } else {
      first = parse_unsigned(trim(part.substr(0, dash)), text);
      last = parse_unsigned(trim(part.substr(dash + 1)), text);
      if (last < first) throw Error("--seeds " + text + ": range " + part + " is empty (end before start)");
    }
    // Seeds counted with saturation: a range 0-(2^64-1) has 2^64 of them.
    const uint64_t size = last - first;
    count = size >= std::numeric_limits<uint64_t>::max() - count ? std::numeric_limits<uint64_t>::max()
                                                                 : count + size + 1;
    ranges.emplace_back(first, last);
  }
  if (count > kMaxRuns)
    throw Error("--seeds " + text + ": " +
                (count == std::numeric_limits<uint64_t>::max() ? std::string("about 2^64") : std::to_string(count)) +
                " seeds, more than the limit of " + std::to_string(kMaxRuns) + " runs of a sweep");
  if (ranges.empty()) throw Error("--seeds: no seed given");
  std::vector<uint64_t> seeds;
  std::set<uint64_t> seen;
  seeds.reserve(count);
  for (const auto& [first, last] : ranges)
    for (uint64_t s = first;; ++s) {  // up to and including `last`, which may be 2^64 - 1
      if (!seen.insert(s).second) throw Error("--seeds " + text + ": seed " + std::to_string(s) + " is listed twice");
      seeds.push_back(s);
      if (s == last) break;
    }
  return seeds;
}

std::vector<std::string> split_top_level(const std::string& text) {
  std::vector<std::string> parts;
  std::string current;
  std::vector<char> open;
  char quote = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quote) {
      current += c;
      if (c == '\\' && quote == '"' && i + 1 < text.size()) current += text[++i];
      else if (c == quote) quote = 0;
      continue;
    }
    if (c == '"' || c == '\'') {
      quote = c;
      current += c;
    } else if (c == '[' || c == '{') {
      open.push_back(c == '[' ? ']' : '}');
      current += c;
    } else if (c == ']' || c == '}') {
      if (open.empty() || open.back() != c) throw Error("'" + text + "': unbalanced '" + std::string(1, c) + "'");
      open.pop_back();
      current += c;
    } else if (c == ',' && open.empty()) {
      parts.push_back(trim(current));
      current.clear();
    } else {
      current += c;
    }
  }
  if (quote) throw Error("'" + text + "': unterminated quote");
  if (!open.empty()) throw Error("'" + text + "': unclosed '" + std::string(1, open.back() == ']' ? '[' : '{') + "'");
  parts.push_back(trim(current));
  return parts;
}

GridAxis parse_grid_axis(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) throw Error("--grid " + text + ": expected key=v1,v2,...");
  GridAxis axis;
  axis.key = trim(text.substr(0, eq));
  if (axis.key.empty()) throw Error("--grid " + text + ": empty key");
  try {
    axis.values = split_top_level(text.substr(eq + 1));
  } catch (const Error& e) {
    throw Error("--grid " + text + ": the values " + e.what());
  }
  for (const std::string& v : axis.values)
    if (v.empty()) throw Error("--grid " + text + ": empty value");
  std::set<std::string> distinct(axis.values.begin(), axis.values.end());
  if (distinct.size() != axis.values.size()) throw Error("--grid " + text + ": a value is listed twice");
  return axis;
}

std::vector<GridCell> expand_grid(const std::vector<GridAxis>& axes) {
  std::vector<GridCell> cells(1);
  for (const GridAxis& axis : axes) {
    std::vector<GridCell> next;
    for (const GridCell& cell : cells)
      for (const std::string& value : axis.values) {
        GridCell c = cell;
        c.assignments.emplace_back(axis.key, value);
        next.push_back(std::move(c));
      }
    cells = std::move(next);
  }
  for (GridCell& cell : cells) {
    // Readable: the last component of each key and the value, characters
    // outside [A-Za-z0-9._=+-] as '_' (runs collapsed); unique: unless that is
    // exactly the assignments' text, a hash of the text is appended.
    std::string exact, label;
    for (const auto& [key, value] : cell.assignments) {
      exact += (exact.empty() ? "" : "__") + key + "=" + value;
      const auto dot = key.find_last_of('.');
      const std::string short_key = dot == std::string::npos ? key : key.substr(dot + 1);
      std::string part;
      for (const char c : short_key + "=" + value) {
        const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '=' || c == '+' || c == '-';
        if (ok) part += c;
        else if (!part.empty() && part.back() != '_') part += '_';
      }
      while (!part.empty() && part.back() == '_') part.pop_back();
      label += (label.empty() ? "" : "__") + part;
    }
    if (label != exact || label.size() > 80) {
      char hex[17];
      std::snprintf(hex, sizeof hex, "%08llx", static_cast<unsigned long long>(fnv1a(exact) & 0xffffffffULL));
      if (label.size() > 64) label.resize(64);
      label += std::string("-") + hex;
    }
    cell.label = label;
  }
  return cells;
}

std::size_t count_runs(const SweepSpec& spec) {
  // Exact products, saturated at 2^64 - 1 (every factor is at least 1).
  constexpr uint64_t kSaturated = std::numeric_limits<uint64_t>::max();
  auto times = [](uint64_t a, uint64_t b) {
    uint64_t product = 0;
    return __builtin_mul_overflow(a, b, &product) ? kSaturated : product;
  };
  auto count = [](uint64_t n, const char* what) {
    return (n == kSaturated ? std::string("more than 2^64") : std::to_string(n)) + " " + what + (n == 1 ? "" : "s");
  };
  uint64_t cells = 1;
  std::string product;
  for (const GridAxis& axis : spec.axes) {
    cells = times(cells, axis.values.size());
    product += (product.empty() ? "" : " x ") + std::to_string(axis.values.size());
  }
  const uint64_t runs = times(times(cells, spec.seeds.size()), spec.scenario_paths.size());
  if (runs <= kMaxRuns) return static_cast<std::size_t>(runs);
  const std::string grid = spec.axes.empty() ? "" : "--grid: " + product + " = " + count(cells, "cell") + "; x ";
  throw Error(grid + count(spec.seeds.size(), "seed") + " x " + count(spec.scenario_paths.size(), "scenario") + " = " +
              count(runs, "run") + ", more than the limit of " + std::to_string(kMaxRuns) +
              " runs of a sweep (split the study into several sweeps)");
}

std::vector<PlannedRun> expand_sweep(const SweepSpec& spec, std::vector<GridCell>* cells_out) {
  if (spec.scenario_paths.empty()) throw Error("no scenario given");
  if (spec.scenario_names.size() != spec.scenario_paths.size()) throw Error("a scenario name per scenario is needed");
  if (spec.seeds.empty()) throw Error("--seeds: no seed given");
  count_runs(spec);  // before anything is expanded
  if (spec.domain_first < 0 || spec.domain_last > 232 || spec.domain_last < spec.domain_first)
    throw Error("--domains " + std::to_string(spec.domain_first) + "-" + std::to_string(spec.domain_last) +
                ": must be a non-empty range within 0-232");
  std::set<std::string> names;
  for (std::size_t i = 0; i < spec.scenario_names.size(); ++i)
    if (!names.insert(spec.scenario_names[i]).second)
      throw Error(spec.scenario_paths[i] + ": another scenario of the sweep has the name '" + spec.scenario_names[i] +
                  "'; their runs would share directories");
  std::set<std::string> keys;
  for (const GridAxis& axis : spec.axes) {
    if (!keys.insert(axis.key).second) throw Error("--grid: key " + axis.key + " is swept twice");
    if (axis.key == "seed") throw Error("--grid: sweep the seed with --seeds, not --grid");
  }
  const std::vector<GridCell> cells = expand_grid(spec.axes);
  if (cells_out) *cells_out = cells;
  const int span = spec.domain_last - spec.domain_first + 1;
  std::vector<PlannedRun> runs;
  for (std::size_t s = 0; s < spec.scenario_paths.size(); ++s)
    for (std::size_t c = 0; c < cells.size(); ++c)
      for (const uint64_t seed : spec.seeds) {
        PlannedRun run;
        run.index = runs.size();
        run.scenario = s;
        run.cell = c;
        run.seed = seed;
        run.id = spec.scenario_names[s] + (cells[c].label.empty() ? "" : "/" + cells[c].label) + "/seed-" +
                 std::to_string(seed);
        run.out_dir = spec.out_dir + "/runs/" + run.id;
        run.domain = spec.domain_first + static_cast<int>(run.index % static_cast<std::size_t>(span));
        run.overrides.push_back("seed=" + std::to_string(seed));
        run.overrides.insert(run.overrides.end(), spec.overrides.begin(), spec.overrides.end());
        for (const auto& [key, value] : cells[c].assignments) run.overrides.push_back(key + "=" + value);
        run.argv = spec.wrapper;
        for (const std::string& a : std::vector<std::string>{spec.resbed_path, "run", spec.scenario_paths[s],
                                                             "--transport", spec.transport, "--out", run.out_dir})
          run.argv.push_back(a);
        for (const std::string& o : run.overrides) {
          run.argv.push_back("--set");
          run.argv.push_back(o);
        }
        run.argv.push_back("--domain");
        run.argv.push_back(std::to_string(run.domain));
        run.argv.push_back("--quiet");
        runs.push_back(std::move(run));
      }
  return runs;
}

bool completed_from_texts(const std::string& summary_json, const std::string& scenario_yaml,
                          const std::string& expected_resolved_yaml, const std::string& transport) {
  if (summary_json.empty() || scenario_yaml != expected_resolved_yaml) return false;
  const nlohmann::json summary = nlohmann::json::parse(summary_json, nullptr, /*allow_exceptions=*/false);
  if (!summary.is_object()) return false;
  const auto success = summary.find("success");
  const auto used = summary.find("transport");
  return success != summary.end() && success->is_boolean() && success->get<bool>() && used != summary.end() &&
         used->is_string() && used->get<std::string>() == transport;
}

bool run_is_complete(const PlannedRun& run, const std::string& expected_resolved_yaml, const std::string& transport) {
  return completed_from_texts(read_text(run.out_dir + "/summary.json"), read_text(run.out_dir + "/scenario.yaml"),
                              expected_resolved_yaml, transport);
}

double eta_seconds(double elapsed_s, std::size_t finished_this_call, std::size_t remaining) {
  if (finished_this_call == 0) return -1.0;
  return elapsed_s / static_cast<double>(finished_this_call) * static_cast<double>(remaining);
}

std::string format_duration(double seconds) {
  if (!(seconds >= 0) || !std::isfinite(seconds)) return "?";
  const long s = std::lround(seconds);
  char buf[32];
  if (s >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  else if (s >= 60) std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  else std::snprintf(buf, sizeof buf, "%lds", s);
  return buf;
}

std::string progress_line(std::size_t done, std::size_t total, std::size_t failed, std::size_t running,
                          double elapsed_s, double eta_s, int width) {
  const int filled = total ? static_cast<int>(static_cast<double>(width) * static_cast<double>(done) /
                                              static_cast<double>(total))
                           : width;
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(static_cast<std::size_t>(width), '.');
  std::string line = "[" + bar + "] " + std::to_string(done) + "/" + std::to_string(total) + " runs, " +
                     std::to_string(failed) + " failed, " + std::to_string(running) + " running, " +
                     format_duration(elapsed_s) + " elapsed, ETA " + (eta_s < 0 ? "?" : format_duration(eta_s));
  return line;
}

}  // namespace resbed::sweep
