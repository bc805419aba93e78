/// @file fastdds_wire.hpp
/// Conversion between the plain resbed:: messages (messages.hpp) and the
/// C++ types fastddsgen generates from idl/resbed.idl, along the messages'
/// field lists, behind a type-erased Codec per message type. The generated
/// types (module resbed_wire) never leave the Fast DDS backend.
#pragma once

#include <optional>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "resbed/transport.hpp"

#include <fastdds/dds/subscriber/SampleInfo.hpp>

namespace resbed::fastdds_wire {

/// Per message type: its TypeSupport, write and take.
class Codec {
 public:
  virtual ~Codec() = default;
  virtual eprosima::fastdds::dds::TypeSupport make_type_support() const = 0;
  /// Converts and writes; `message` must hold this codec's alternative.
  virtual eprosima::fastrtps::types::ReturnCode_t write(eprosima::fastdds::dds::DataWriter& writer,
                                                        const AnyMessage& message) const = 0;
  /// Takes one sample. RETCODE_OK with `out` set for valid data, RETCODE_OK
  /// with `out` empty for an info-only sample, RETCODE_NO_DATA when empty.
  /// `info` is the sample's SampleInfo (its writer).
  virtual eprosima::fastrtps::types::ReturnCode_t take(eprosima::fastdds::dds::DataReader& reader,
                                                       std::optional<AnyMessage>& out,
                                                       eprosima::fastdds::dds::SampleInfo& info) const = 0;
};

/// The codec of the message type the topic table gives `topic`. Throws
/// TransportError for an unknown topic.
const Codec& codec_for(Topic topic);

}  // namespace resbed::fastdds_wire
