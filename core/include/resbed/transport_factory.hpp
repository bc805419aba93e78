/// @file transport_factory.hpp
/// Picks a transport backend by name at start-up.
#pragma once

#include <memory>
#include <string>

#include "resbed/transport.hpp"

namespace resbed {

class InprocBus;  // core/transport/inproc/inproc_transport.hpp

/// Backend names accepted on command lines: "fastdds", "cyclone", "inproc".
/// `bus` is required for "inproc" (all nodes of the process share it) and
/// ignored otherwise. Throws TransportError for an unknown name.
std::unique_ptr<Transport> make_transport(const std::string& backend, const TransportOptions& options,
                                          InprocBus* bus = nullptr);

// Vendor entry points, each defined in its backend library.
std::unique_ptr<Transport> make_fastdds_transport(const TransportOptions& options);
std::unique_ptr<Transport> make_cyclone_transport(const TransportOptions& options);

}  // namespace resbed
