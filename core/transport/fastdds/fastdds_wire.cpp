/// @file fastdds_wire.cpp
/// Conversion between resbed:: messages and the fastddsgen types along the
/// field list of each message (messages.hpp, message_to_wire()): every plain
/// field is copied to or from the accessor of the same name. Here are only
/// Fast DDS' rules for strings and sequences and the generated type of each
/// message type; which type a topic carries is the topic table's
/// (topic_table.hpp).
#include "fastdds_wire.hpp"

#include <array>
#include <optional>
#include <tuple>
#include <utility>
#include <variant>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "resbed/message_fields.hpp"
#include "resbed/topic_table.hpp"
#include "resbedPubSubTypes.h"

namespace resbed::fastdds_wire {
namespace {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

/// The generated class and type support of each AnyMessage alternative M:
/// resbed_wire::M and resbed_wire::MPubSubType (module resbed_wire of the
/// IDL). Their parts, Header, Measurement, ..., follow from the fields.
template <class Message>
struct Generated;
#define RESBED_FASTDDS_GENERATED(M)                \
  template <>                                      \
  struct Generated<M> {                            \
    using Type = resbed_wire::M;                   \
    using PubSubType = resbed_wire::M##PubSubType; \
  };
RESBED_FASTDDS_GENERATED(StepCommand)
RESBED_FASTDDS_GENERATED(Progress)
RESBED_FASTDDS_GENERATED(Ready)
RESBED_FASTDDS_GENERATED(StepFrame)
#undef RESBED_FASTDDS_GENERATED

/// Fast DDS' rules for the fields message_to_wire() leaves to the vendor:
/// fastddsgen generates strings and sequences of doubles as std::string and
/// std::vector<double>, copied as they are, and a sequence of structs as a
/// std::vector of the generated struct, converted element by element.
struct FastDdsFields {
  template <class T, class Wire, class Element>
  void to_wire(const T& value, Wire& wire, Element&& element) {
    if constexpr (VectorOfMessages<T>) {
      wire.resize(value.size());
      for (std::size_t i = 0; i < value.size(); ++i) element(value[i], wire[i]);
    } else {
      wire = value;
    }
  }
  template <class Wire, class T, class Element>
  void from_wire(const Wire& wire, T& value, Element&& element) {
    if constexpr (VectorOfMessages<T>) {
      value.resize(wire.size());
      for (std::size_t i = 0; i < wire.size(); ++i) element(wire[i], value[i]);
    } else {
      value = wire;
    }
  }
};

template <class Message>
class CodecOf final : public Codec {
  using Wire = typename Generated<Message>::Type;

 public:
  dds::TypeSupport make_type_support() const override {
    return dds::TypeSupport(new typename Generated<Message>::PubSubType());
  }

  ReturnCode_t write(dds::DataWriter& writer, const AnyMessage& message) const override {
    Wire sample;
    FastDdsFields fields;
    message_to_wire(std::get<Message>(message), sample, fields);
    return writer.write(&sample, dds::HANDLE_NIL);
  }

  ReturnCode_t take(dds::DataReader& reader, std::optional<AnyMessage>& out, dds::SampleInfo& info) const override {
    Wire sample;
    ReturnCode_t rc = reader.take_next_sample(&sample, &info);
    out.reset();
    if (rc == ReturnCode_t::RETCODE_OK && info.valid_data) {
      Message message;
      FastDdsFields fields;
      message_from_wire(sample, message, fields);
      out.emplace(std::move(message));
    }
    return rc;
  }
};

/// The codec of every AnyMessage alternative, by index.
template <std::size_t... I>
std::array<const Codec*, sizeof...(I)> codecs(std::index_sequence<I...>) {
  static const std::tuple<CodecOf<std::variant_alternative_t<I, AnyMessage>>...> all;
  return {&std::get<I>(all)...};
}

}  // namespace

const Codec& codec_for(Topic topic) {
  static const auto by_message = codecs(std::make_index_sequence<std::variant_size_v<AnyMessage>>{});
  return *by_message[topic_spec(topic).message_index];
}

}  // namespace resbed::fastdds_wire
