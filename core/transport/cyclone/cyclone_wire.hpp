/// @file cyclone_wire.hpp
/// Conversion between the plain resbed:: messages (messages.hpp) and the C
/// types idlc generates from idl/resbed.idl, along the messages' field lists.
/// The generated types (resbed_wire_*) never leave the Cyclone backend: this
/// interface speaks only of AnyMessage, variant alternatives and opaque
/// samples.
#pragma once

#include <dds/dds.h>

#include <cstddef>

#include "resbed/transport.hpp"

namespace resbed::cyclone_wire {

/// Topic descriptor of the wire type of AnyMessage alternative `index` (the
/// topic table's TopicSpec::message_index).
const dds_topic_descriptor_t* descriptor_for(std::size_t index);

/// Converts `message` to its wire type and writes it with dds_write (the
/// wire sample borrows the message's buffers for the call).
dds_return_t write(dds_entity_t writer, const AnyMessage& message);

/// Converts a received (loaned) wire sample of alternative `index`.
AnyMessage from_sample(std::size_t index, const void* sample);

}  // namespace resbed::cyclone_wire
