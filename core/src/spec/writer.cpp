/// @file writer.cpp
#include "resbed/spec/writer.hpp"

#include <cmath>
#include <yaml-cpp/yaml.h>

#include "resbed/errors.hpp"
#include "resbed/spec/reader.hpp"

namespace resbed::spec {

struct Writer::Impl {
  YAML::Emitter e;
};

Writer::Writer() : impl_(std::make_unique<Impl>()) { impl_->e.SetIndent(2); }
Writer::~Writer() = default;

void Writer::begin_map(bool flow) {
  if (flow) impl_->e << YAML::Flow;
  impl_->e << YAML::BeginMap;
}
void Writer::end_map() { impl_->e << YAML::EndMap; }
void Writer::begin_seq(bool flow) {
  if (flow) impl_->e << YAML::Flow;
  impl_->e << YAML::BeginSeq;
}
void Writer::end_seq() { impl_->e << YAML::EndSeq; }
void Writer::key(const std::string& k) { impl_->e << YAML::Key << k << YAML::Value; }

void Writer::number(double v) { impl_->e << fmt(v); }
void Writer::integer(long long v) { impl_->e << v; }
void Writer::text(const std::string& s) { impl_->e << s; }
void Writer::quoted(const std::string& s) { impl_->e << YAML::DoubleQuoted << s; }
void Writer::boolean(bool b) { impl_->e << b; }
void Writer::null() { impl_->e << YAML::Null; }

void Writer::vector(const Eigen::VectorXd& v) {
  impl_->e << YAML::Flow << YAML::BeginSeq;
  for (Eigen::Index i = 0; i < v.size(); ++i) impl_->e << fmt(v(i));
  impl_->e << YAML::EndSeq;
}

void Writer::matrix(const Eigen::MatrixXd& M) {
  YAML::Emitter& e = impl_->e;
  if (M.rows() == 0 || M.cols() == 0) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "zeros" << YAML::Value << YAML::Flow << YAML::BeginSeq
      << M.rows() << M.cols() << YAML::EndSeq << YAML::EndMap;
    return;
  }
  // A large matrix with structure is written in the shorthand that reads
  // back to the same bits (reader.cpp matrix(): off the diagonal +0), so a
  // resolved scenario of many agents (an n x n consensus gain per agent)
  // stays within the loader's node limit; small ones stay rows.
  constexpr Eigen::Index kShorthandAbove = 100;
  if (M.size() > kShorthandAbove) {
    auto plus_zero = [](double v) { return v == 0.0 && !std::signbit(v); };
    bool off_diagonal_zero = true, all_zero = true;
    for (Eigen::Index i = 0; i < M.rows(); ++i)
      for (Eigen::Index j = 0; j < M.cols(); ++j) {
        if (!plus_zero(M(i, j))) {
          all_zero = false;
          if (i != j) off_diagonal_zero = false;
        }
      }
    if (all_zero) {
      e << YAML::Flow << YAML::BeginMap << YAML::Key << "zeros" << YAML::Value << YAML::Flow << YAML::BeginSeq
        << M.rows() << M.cols() << YAML::EndSeq << YAML::EndMap;
      return;
    }
    if (M.rows() == M.cols() && off_diagonal_zero) {
      const Eigen::VectorXd d = M.diagonal();
      bool constant = true;
      for (Eigen::Index i = 1; i < d.size(); ++i)
        constant = constant && d(i) == d(0) && std::signbit(d(i)) == std::signbit(d(0));
      if (constant) {
        e << YAML::Flow << YAML::BeginMap << YAML::Key << "eye" << YAML::Value << M.rows() << YAML::Key << "scale"
          << YAML::Value << fmt(d(0)) << YAML::EndMap;
      } else {
        e << YAML::Flow << YAML::BeginMap << YAML::Key << "diag" << YAML::Value;
        vector(d);
        e << YAML::EndMap;
      }
      return;
    }
  }
  if (M.rows() == 1) e << YAML::Flow;
  e << YAML::BeginSeq;
  for (Eigen::Index i = 0; i < M.rows(); ++i) vector(M.row(i).transpose());
  e << YAML::EndSeq;
}

void Writer::interval(double start, double end) {
  impl_->e << YAML::Flow << YAML::BeginSeq << fmt(start) << fmt(end) << YAML::EndSeq;
}

void Writer::comment(const std::string& text) { impl_->e << YAML::Comment(text); }

std::string Writer::str() const {
  if (!impl_->e.good()) throw Error("YAML emitter: " + impl_->e.GetLastError());
  return impl_->e.c_str();
}

}  // namespace resbed::spec
