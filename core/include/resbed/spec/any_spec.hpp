/// @file any_spec.hpp
/// A type-erased, copyable holder of one kind's spec (a plant model's, an
/// agent algorithm's, a design's): the sum type of the scenario model. The
/// registry (registry.hpp) creates holders from what a kind's typed field
/// list read and hands typed specs back to its field list and factories, so
/// chapter code never casts; readers outside the kind ask for the type they expect
/// and get a resbed::Error naming both types when it is another one.
#pragma once

#include <memory>
#include <string>
#include <typeindex>
#include <typeinfo>
#include <utility>

#include "resbed/errors.hpp"

namespace resbed {

class AnySpec {
 public:
  AnySpec() = default;
  template <class T>
  explicit AnySpec(T value) : box_(std::make_unique<Box<T>>(std::move(value))) {}

  AnySpec(const AnySpec& other) : box_(other.box_ ? other.box_->clone() : nullptr) {}
  AnySpec& operator=(const AnySpec& other) {
    if (this != &other) box_ = other.box_ ? other.box_->clone() : nullptr;
    return *this;
  }
  AnySpec(AnySpec&&) noexcept = default;
  AnySpec& operator=(AnySpec&&) noexcept = default;

  bool empty() const { return box_ == nullptr; }
  template <class T>
  bool holds() const {
    return box_ && box_->type() == typeid(T);
  }
  /// The held spec. @throws resbed::Error if it is empty or of another type.
  template <class T>
  const T& as() const {
    check<T>();
    return static_cast<const Box<T>&>(*box_).value;
  }
  template <class T>
  T& as_mut() {
    check<T>();
    return static_cast<Box<T>&>(*box_).value;
  }
  template <class T>
  const T* get_if() const {
    return holds<T>() ? &static_cast<const Box<T>&>(*box_).value : nullptr;
  }

 private:
  struct BoxBase {
    virtual ~BoxBase() = default;
    virtual std::unique_ptr<BoxBase> clone() const = 0;
    virtual std::type_index type() const = 0;
  };
  template <class T>
  struct Box final : BoxBase {
    explicit Box(T v) : value(std::move(v)) {}
    std::unique_ptr<BoxBase> clone() const override { return std::make_unique<Box<T>>(value); }
    std::type_index type() const override { return typeid(T); }
    T value;
  };
  template <class T>
  void check() const {
    if (!box_) throw Error(std::string("AnySpec: empty, expected ") + typeid(T).name());
    if (box_->type() != typeid(T))
      throw Error(std::string("AnySpec: holds ") + box_->type().name() + ", expected " + typeid(T).name());
  }
  std::unique_ptr<BoxBase> box_;
};

}  // namespace resbed
