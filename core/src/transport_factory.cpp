#include "resbed/transport_factory.hpp"

#include "inproc/inproc_transport.hpp"
#include "resbed/errors.hpp"

namespace resbed {

std::unique_ptr<Transport> make_transport(const std::string& backend, const TransportOptions& options,
                                          InprocBus* bus) {
  if (backend == "fastdds") return make_fastdds_transport(options);
  if (backend == "cyclone") return make_cyclone_transport(options);
  if (backend == "inproc") {
    if (bus == nullptr) throw TransportError("inproc transport needs the process' InprocBus");
    return std::make_unique<InprocTransport>(*bus, options.participant);
  }
  throw TransportError("unknown transport backend '" + backend + "' (expected fastdds, cyclone or inproc)");
}

}  // namespace resbed
