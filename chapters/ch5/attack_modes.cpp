/// @file attack_modes.cpp
#include "chapters/ch5/attack_modes.hpp"

#include <algorithm>
#include <functional>
#include <set>
#include <string>

#include "resbed/errors.hpp"

namespace resbed::ch5 {

long long binomial(int l, int s) {
  if (s < 0 || s > l) return 0;
  long long c = 1;
  for (int i = 1; i <= s; ++i) c = c * (l - s + i) / i;
  return c;
}

namespace {

void check_sizes(int l, int s) {
  if (l < 1) throw Error("AttackModes: l must be >= 1");
  if (s < 0 || s > l - 1) throw Error("AttackModes: s must be in [0, l - 1] (Assumption 5.2.1)");
  if (binomial(l, s) > 100000) throw Error("AttackModes: too many modes");
}

std::vector<std::vector<int>> lexicographic(int l, int s) {
  std::vector<std::vector<int>> out;
  std::vector<int> cur;
  std::function<void(int)> rec = [&](int next) {
    if (static_cast<int>(cur.size()) == s) {
      out.push_back(cur);
      return;
    }
    for (int i = next; i <= l; ++i) {
      cur.push_back(i);
      rec(i + 1);
      cur.pop_back();
    }
  };
  rec(1);
  return out;
}

}  // namespace

AttackModes::AttackModes(int l, int s, ModeOrder order) : l_(l), s_(s) {
  check_sizes(l, s);
  modes_ = lexicographic(l, s);
  if (order == ModeOrder::kColexicographic) {
    std::stable_sort(modes_.begin(), modes_.end(), [](const std::vector<int>& a, const std::vector<int>& b) {
      return std::lexicographical_compare(a.rbegin(), a.rend(), b.rbegin(), b.rend());
    });
  }
}

AttackModes::AttackModes(int l, int s, std::vector<std::vector<int>> modes) : l_(l), s_(s) {
  check_sizes(l, s);
  std::set<std::vector<int>> seen;
  for (auto& m : modes) {
    std::sort(m.begin(), m.end());
    if (static_cast<int>(m.size()) != s) throw Error("AttackModes: every explicit mode must have s elements");
    for (size_t i = 0; i < m.size(); ++i) {
      if (m[i] < 1 || m[i] > l) throw Error("AttackModes: sensor id out of range 1..l");
      if (i > 0 && m[i] == m[i - 1]) throw Error("AttackModes: repeated sensor in a mode");
    }
    if (!seen.insert(m).second) throw Error("AttackModes: mode " + format(m) + " listed twice");
  }
  if (static_cast<long long>(modes.size()) != binomial(l, s))
    throw Error("AttackModes: an explicit order must list all C(l, s) modes");
  modes_ = std::move(modes);
}

void AttackModes::check_eta(int eta) const {
  if (eta < 1 || eta > count()) throw Error("AttackModes: eta " + std::to_string(eta) + " out of range");
}

const std::vector<int>& AttackModes::excluded(int eta) const {
  check_eta(eta);
  return modes_[static_cast<size_t>(eta - 1)];
}

std::vector<int> AttackModes::kept(int eta) const {
  const std::vector<int>& ex = excluded(eta);
  std::vector<int> out;
  for (int i = 1; i <= l_; ++i)
    if (!std::binary_search(ex.begin(), ex.end(), i)) out.push_back(i);
  return out;
}

Eigen::VectorXd AttackModes::selection(int eta) const {
  Eigen::VectorXd q = Eigen::VectorXd::Ones(l_);
  for (int i : excluded(eta)) q(i - 1) = 0.0;
  return q;
}

int AttackModes::index_for(int q) const {
  if (q < 1) throw Error("AttackModes::index_for: q must be >= 1");
  return (q - 1) % count() + 1;
}

double AttackModes::switched_measurement(const Eigen::VectorXd& y, int eta) const {
  if (y.size() != l_) throw Error("AttackModes::switched_measurement: y must have l entries");
  const std::vector<int>& ex = excluded(eta);
  double sum = 0.0;
  for (int i = 1; i <= l_; ++i)
    if (!std::binary_search(ex.begin(), ex.end(), i)) sum += y(i - 1);
  return sum / static_cast<double>(l_ - s_);
}

int AttackModes::find(std::vector<int> set) const {
  std::sort(set.begin(), set.end());
  for (int eta = 1; eta <= count(); ++eta)
    if (modes_[static_cast<size_t>(eta - 1)] == set) return eta;
  return 0;
}

std::string AttackModes::format(const std::vector<int>& set) {
  std::string s = "{";
  for (size_t i = 0; i < set.size(); ++i) s += (i ? "," : "") + std::to_string(set[i]);
  return s + "}";
}

}  // namespace resbed::ch5
