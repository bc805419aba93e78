/// @file message_fields.hpp
/// The field lists of the plain messages (messages.hpp). Each message type
/// names its fields once, in IDL order, in the style of Drake's
/// `Serialize(Archive*)`:
///
///   template <class Archive>
///   void serialize(Archive& a) {
///     a.visit(RESBED_MESSAGE_FIELD(step));
///     a.visit(RESBED_MESSAGE_FIELD(sim_time));
///   }
///
/// and everything that goes field by field walks that one list: the wire
/// conversion of both DDS backends (message_to_wire() and
/// message_from_wire() below, with the vendor's rules for strings and
/// sequences in core/transport/*/..._wire.cpp) and the tests' field-by-field
/// comparison. A field carries its name, a reference to
/// the member, and the way to the member of the same name in another struct:
/// a data member (the plain structs here, the C structs of idlc) or an
/// accessor (the classes of fastddsgen). So a converter pairs every plain
/// field with its wire field by name, without a list of its own, and a field
/// the IDL spells differently does not compile. tests/unit/test_messages.cpp
/// checks that every list names every member of its struct, in the order and
/// with the names of idl/resbed.idl.
#pragma once

#include <cstddef>
#include <type_traits>
#include <utility>
#include <vector>

namespace resbed {

/// One field of a message, as its serialize() hands it to an archive.
template <class T, class SameIn>
struct MessageField {
  const char* name;  ///< the member's name (= the IDL member's)
  T& value;          ///< the member
  /// same_in(other): the member of the same name of `other`, a data member
  /// or an accessor (by reference where the accessor gives one).
  SameIn same_in;
};
template <class T, class SameIn>
MessageField(const char*, T&, SameIn) -> MessageField<T, SameIn>;

/// The field `member` of the message whose serialize() this appears in.
#define RESBED_MESSAGE_FIELD(member)                                    \
  ::resbed::MessageField {                                              \
    #member, member, [](auto& other) -> decltype(auto) {                \
      if constexpr (requires { other.member(); })                       \
        return (other.member());                                        \
      else                                                              \
        return (other.member);                                          \
    }                                                                   \
  }

namespace message_fields_detail {
struct NoArchive {
  template <class Field>
  void visit(const Field&) {}
};

/// Hands every field to `f`, with a const reference when `kConst`.
template <class F, bool kConst>
struct VisitingArchive {
  F& f;
  template <class T, class SameIn>
  void visit(const MessageField<T, SameIn>& field) {
    if constexpr (kConst)
      f(MessageField<const T, SameIn>{field.name, field.value, field.same_in});
    else
      f(field);
  }
};
}  // namespace message_fields_detail

/// A struct with a field list (a message or a part of one, messages.hpp).
template <class T>
concept HasMessageFields = requires(T& t, message_fields_detail::NoArchive& a) { t.serialize(a); };

/// A std::vector of such structs (a sequence of structs in the IDL).
template <class T>
struct IsVectorOfMessages : std::false_type {};
template <class T>
struct IsVectorOfMessages<std::vector<T>> : std::bool_constant<HasMessageFields<T>> {};
template <class T>
concept VectorOfMessages = IsVectorOfMessages<std::remove_cvref_t<T>>::value;

/// A scalar field (integer, floating point, bool, enum) to and from its wire
/// member: an enum travels as its underlying integer (a `long` in the IDL),
/// every other scalar as it is.
template <class Plain, class Wire>
void scalar_to_wire(const Plain& value, Wire& wire) {
  if constexpr (std::is_enum_v<Plain>)
    wire = static_cast<std::underlying_type_t<Plain>>(value);
  else
    wire = value;
}
template <class Wire, class Plain>
void scalar_from_wire(const Wire& wire, Plain& value) {
  if constexpr (std::is_enum_v<Plain>)
    value = static_cast<Plain>(wire);
  else
    value = wire;
}

/// Calls f(field) for every field of `message`, in list order. For a const
/// message every field.value is const.
template <HasMessageFields Message, class F>
void for_each_field(const Message& message, F&& f) {
  message_fields_detail::VisitingArchive<F, true> archive{f};
  // As Drake's YamlWriteArchive does: serialize() is one function for reading
  // and writing, and this archive hands out const references only.
  const_cast<Message&>(message).serialize(archive);
}
template <HasMessageFields Message, class F>
void for_each_field(Message& message, F&& f) {
  message_fields_detail::VisitingArchive<F, false> archive{f};
  message.serialize(archive);
}

/// Calls f(name, mine, theirs) for every field of `mine`, where `theirs` is
/// the member of the same name of `other` (a plain message of the same type,
/// or the wire type a DDS vendor generated from the IDL).
template <class Message, class Other, class F>
  requires HasMessageFields<std::remove_const_t<Message>>
void for_each_field_pair(Message& mine, Other& other, F&& f) {
  for_each_field(mine, [&](const auto& field) { f(field.name, field.value, field.same_in(other)); });
}

/// Number of fields in the list of `Message`.
template <HasMessageFields Message>
std::size_t field_count(const Message& message) {
  std::size_t count = 0;
  for_each_field(message, [&](const auto&) { ++count; });
  return count;
}

/// Converts `plain` into `wire`, a DDS vendor's generated type of the same
/// IDL struct, along the field list: a struct field by field, a scalar as
/// scalar_to_wire(), and a string or a sequence (whose wire form is the
/// vendor's own) with `vendor.to_wire(value, wire_value, element)`, where
/// element(plain_element, wire_element) converts one struct of a sequence.
template <class Plain, class Wire, class Vendor>
void message_to_wire(const Plain& plain, Wire& wire, Vendor& vendor) {
  for_each_field_pair(plain, wire, [&](const char*, const auto& value, auto& wire_value) {
    using T = std::remove_cvref_t<decltype(value)>;
    if constexpr (HasMessageFields<T>)
      message_to_wire(value, wire_value, vendor);
    else if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>)
      scalar_to_wire(value, wire_value);
    else
      vendor.to_wire(value, wire_value, [&](const auto& element, auto& wire_element) {
        message_to_wire(element, wire_element, vendor);
      });
  });
}

/// The reverse of message_to_wire(): `vendor.from_wire(wire_value, value,
/// element)` reads strings and sequences, element(wire_element,
/// plain_element) one struct of a sequence.
template <class Wire, class Plain, class Vendor>
void message_from_wire(const Wire& wire, Plain& plain, Vendor& vendor) {
  for_each_field_pair(plain, wire, [&](const char*, auto& value, const auto& wire_value) {
    using T = std::remove_cvref_t<decltype(value)>;
    if constexpr (HasMessageFields<T>)
      message_from_wire(wire_value, value, vendor);
    else if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>)
      scalar_from_wire(wire_value, value);
    else
      vendor.from_wire(wire_value, value, [&](const auto& wire_element, auto& element) {
        message_from_wire(wire_element, element, vendor);
      });
  });
}

}  // namespace resbed
