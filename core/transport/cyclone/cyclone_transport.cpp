/// @file cyclone_transport.cpp
/// Cyclone DDS (0.10, C API) backend of resbed::Transport.
///
/// - One explicitly created DDS domain per domain id and process
///   (dds_create_domain refuses a second instance of the same id, so all
///   transports of a process share it through a refcounted owner), configured
///   by an XML string built in code: pinned to the one interface of
///   options.network (default the loopback interface), with multicast
///   discovery where that interface is multicast-capable and the network's
///   multicast mode allows it (network namespaces with `ip link set lo
///   multicast on`), and unicast discovery to the network's peers (default
///   127.0.0.1) on the standard RTPS port mapping (see cyclone_config_xml()
///   and docs/hosts.md).
/// - One participant per transport, named options.participant.
/// - One topic, writer and/or reader per resbed::Topic, with the name, type
///   and QoS of the topic table (topic_table.hpp; QoS from topic_qos()).
///   Received samples are taken in the reader's on_data_available listener
///   and pushed into the inbox.
/// - The IDL-generated C types (resbed_wire_*) stay in cyclone_wire.cpp.
#include <dds/dds.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "cyclone_wire.hpp"
#include "resbed/errors.hpp"
#include "resbed/qos.hpp"
#include "resbed/topic_table.hpp"
#include "resbed/transport.hpp"
#include "resbed/transport_factory.hpp"

namespace resbed {
namespace {

// ---------------------------------------------------------------------------
// Error handling and RAII

std::string retcode_text(dds_return_t rc) {
  return std::string(dds_strretcode(rc)) + " (" + std::to_string(rc) + ")";
}

[[noreturn]] void fail(const std::string& what, dds_return_t rc) {
  throw TransportError("cyclone: " + what + ": " + retcode_text(rc));
}

/// Checks a dds_entity_t / dds_return_t result: negative values are errors.
template <class T>
T check(T result, const std::string& what) {
  if (result < 0) fail(what, static_cast<dds_return_t>(result));
  return result;
}

/// Owns one dds_entity_t; dds_delete on destruction (which also deletes the
/// entity's children and waits for its running listener callbacks).
class EntityHandle {
 public:
  EntityHandle() = default;
  explicit EntityHandle(dds_entity_t handle) : handle_(handle) {}
  EntityHandle(const EntityHandle&) = delete;
  EntityHandle& operator=(const EntityHandle&) = delete;
  EntityHandle(EntityHandle&& other) noexcept : handle_(std::exchange(other.handle_, 0)) {}
  EntityHandle& operator=(EntityHandle&& other) noexcept {
    if (this != &other) {
      reset();
      handle_ = std::exchange(other.handle_, 0);
    }
    return *this;
  }
  ~EntityHandle() { reset(); }

  void reset() {
    if (handle_ > 0) (void)dds_delete(handle_);  // nothing sensible to do on failure in a destructor
    handle_ = 0;
  }
  dds_entity_t get() const { return handle_; }
  explicit operator bool() const { return handle_ > 0; }

 private:
  dds_entity_t handle_ = 0;
};

struct QosDeleter {
  void operator()(dds_qos_t* qos) const { dds_delete_qos(qos); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

struct ListenerDeleter {
  void operator()(dds_listener_t* listener) const { dds_delete_listener(listener); }
};
using ListenerPtr = std::unique_ptr<dds_listener_t, ListenerDeleter>;

QosPtr make_qos(const std::string& what) {
  QosPtr qos(dds_create_qos());
  if (!qos) throw TransportError("cyclone: dds_create_qos failed for " + what);
  return qos;
}

// ---------------------------------------------------------------------------
// Domain configuration

/// The repair timing of the domain: Cyclone configures heartbeats, response
/// delays and writer-history watermarks per domain (Internal/...), not per
/// writer, so this is the shortest (smallest) of each over all topics of
/// the topic table.
struct DomainRepair {
  std::chrono::microseconds heartbeat, nack_response_delay, heartbeat_response_delay;
  std::size_t whc_high_bytes;
};
DomainRepair domain_repair() {
  const TopicQos& first = topic_table().front().qos;
  DomainRepair r{first.cyclone_heartbeat, first.nack_response_delay, first.heartbeat_response_delay,
                 first.cyclone_whc_high_bytes};
  for (const TopicSpec& topic : topic_table()) {
    const TopicQos& q = topic.qos;
    r.heartbeat = std::min(r.heartbeat, q.cyclone_heartbeat);
    r.nack_response_delay = std::min(r.nack_response_delay, q.nack_response_delay);
    r.heartbeat_response_delay = std::min(r.heartbeat_response_delay, q.heartbeat_response_delay);
    r.whc_high_bytes = std::min(r.whc_high_bytes, q.cyclone_whc_high_bytes);
  }
  r.heartbeat = std::max(r.heartbeat, std::chrono::microseconds(100));
  // Cyclone's default low watermark is 1 kB; the high one must lie above it.
  r.whc_high_bytes = std::max<std::size_t>(r.whc_high_bytes, 16 * 1024);
  return r;
}

/// The built-in domain configuration (Cyclone DDS 0.10 element names):
///  - General/Interfaces: only the network's interface (default `lo`; the
///    example below is the default). Multicast follows its MULTICAST flag
///    (multicast auto) or the network's mode:
///    inside a test network namespace (`ip link set lo multicast on`)
///    AllowMulticast is "spdp": participant discovery goes to 239.255.0.1 on
///    lo, everything else (SEDP, data) is unicast. Advertising multicast data
///    locators made Fast DDS 2.9.1 peers abort (assertion in its statistics
///    OutputTrafficManager) as soon as several Cyclone readers shared them.
///    On a host where lo has no MULTICAST flag, multicast is off
///    (AllowMulticast false, which also keeps Cyclone from warning about it)
///    and discovery uses the unicast peers below.
///  - DontRoute on loopback: never send through a gateway (loopback is
///    directly reachable; anything not on lo is not). Off on any other
///    interface (hosts may be behind a router).
///  - Discovery: the participant's discovery plan (TransportOptions::discovery,
///    discovery_plan.hpp). Without one (a test, a tool, mesh discovery):
///    ParticipantIndex auto + Peers (default 127.0.0.1, no port): unicast
///    SPDP to the standard RTPS ports 7400 + 250*domain + 10 + 2*index for
///    index 0..MaxAutoParticipantIndex, which is the run's participant
///    index limit - 1 (TransportOptions::participant_index_limit: the run's
///    participants plus headroom, participant_budget.hpp; Fast DDS
///    participants share the same port space and mapping). The example
///    below has the default limit 32. With a fixed index i (a run's star):
///    ParticipantIndex 0 and Ports/UnicastMetaOffset 10 + 2 i,
///    UnicastDataOffset 11 + 2 i (Cyclone 0.10 refuses a fixed index above
///    120; the ports are those of index i), AllowMulticast false, and one
///    <Peer address="A:port"/> per peer address and index announced to: the
///    hubs' for a leaf, every index below the limit for a hub. A hub's
///    HeartbeatInterval is hub_heartbeat() (qos.hpp).
///  - Internal: the repair timing of topic_qos() (domain_repair()):
///    HeartbeatInterval = the heartbeat period (longer in a run of more
///    than 12 nodes, qos.hpp run_heartbeat(): at 600 us, a 40-agent run of
///    43 participants never finished discovery within 90 s on 2 cores, and
///    128 agents grouped in 8 processes sent 1000 datagrams a step, 60%
///    of them repair traffic; docs/performance.md "Scale"), also its minimum for
///    periodic (minsched) and asynchronous (min) heartbeats, so a writer with
///    unacknowledged data heartbeats every period; NackDelay = the reader's
///    heartbeat response delay (Cyclone answers a heartbeat that requires an
///    answer at once in any case); AckDelay (between identical ACKs) and
///    AutoReschedNackDelay (a reader re-NACKs a missing sample the writer did
///    not resend) = the heartbeat period too, so repair keeps going under
///    heavy loss instead of waiting Cyclone's 10 ms / 3 s defaults.
///    Watermarks, fixed (not adaptive): WhcHigh = the table's watermark
///    (256 KiB). A writer asks for an acknowledgement once half of it is
///    unacknowledged, so a writer that time never gets acknowledged (a
///    lockstep step well below 0.8 heartbeat period) keeps a small history
///    instead of one that grows with the run; it throttles (dds_write blocks)
///    only beyond it. Nodes write from the listener thread (direct delivery),
///    and a write blocked on acks that only that same thread can process
///    would wait for its full max_blocking_time: Cyclone's adaptive
///    watermark did that at 5% loss (qos.cpp).
///    SocketReceiveBufferSize max = kSocketBufferBytes (4 MiB, as Fast DDS
///    asks for) in a run of more than kNodesAtTablePeriod nodes, no min: the
///    kernel caps it at net.core.rmem_max and Cyclone continues with what it
///    got (a `min` would refuse the domain; the launcher warns about the cap,
///    participant_budget.hpp socket_buffer_shortfall()). At Cyclone's own
///    1 MiB, 96 agents one per process (99 participants) dropped 1.7 million
///    discovery datagrams (UdpRcvbufErrors, 8%) and were still discovering
///    after 200 s on 2 cores; with 4 MiB three runs dropped 0.2-1.1 million
///    (1-3%), but only one of them started (85 s): fewer drops, not a start
///    of such a run on 2 cores (docs/performance.md "Where one agent per
///    process's start-up goes").
///
/// The resulting XML (heartbeat 0.6 ms, zero delays, plain host loopback):
///   <CycloneDDS><Domain Id="any">
///     <General>
///       <Interfaces><NetworkInterface name="lo" multicast="false" presence_required="true"/></Interfaces>
///       <AllowMulticast>false</AllowMulticast>
///       <DontRoute>true</DontRoute>
///     </General>
///     <Discovery>
///       <ParticipantIndex>auto</ParticipantIndex>
///       <MaxAutoParticipantIndex>31</MaxAutoParticipantIndex>
///       <Peers><Peer address="127.0.0.1"/></Peers>
///     </Discovery>
///     <Internal>
///       <HeartbeatInterval min="600 us" minsched="600 us" max="8 s">600 us</HeartbeatInterval>
///       <NackDelay>0 us</NackDelay><AckDelay>600 us</AckDelay>
///       <AutoReschedNackDelay>600 us</AutoReschedNackDelay>
///       <Watermarks><WhcAdaptive>false</WhcAdaptive><WhcHigh>262144 B</WhcHigh><WhcHighInit>262144 B</WhcHighInit></Watermarks>
///     </Internal>
///   </Domain></CycloneDDS>
/// <Peer address="..."/> for every peer of the network (its own address
/// first): without a port (every index 0..MaxAutoParticipantIndex) for a
/// participant with an automatic index; with a fixed one (discovery_plan.hpp)
/// one <Peer address="A:port"/> per address and index it announces to (all
/// below the limit if the plan names none): its moved port offsets would
/// move the ports Cyclone derives for a peer without one.
std::string peers_xml(const ResolvedNetwork& network, int domain_id, int participant_index_limit,
                      const DiscoveryPlan& plan) {
  std::vector<int> indices = plan.announce_to;
  if (indices.empty() && plan.participant_index >= 0)
    for (int i = 0; i < participant_index_limit; ++i) indices.push_back(i);
  std::string xml;
  for (const std::string& address : network.peers) {
    if (indices.empty()) {
      xml += "<Peer address=\"" + address + "\"/>";
      continue;
    }
    for (int index : indices)
      xml += "<Peer address=\"" + address + ":" + std::to_string(RtpsPortMapping::unicast_discovery_port(domain_id, index)) +
             "\"/>";
  }
  return xml;
}

std::string default_config_xml(const ResolvedNetwork& network, int domain_id, int participant_index_limit,
                               const DiscoveryPlan& plan, int hub_participants, int run_size,
                               const std::string& security_log) {
  const int max_participant_index = std::max(participant_index_limit, 1) - 1;
  const DomainRepair repair = domain_repair();
  const long hb = static_cast<long>(run_heartbeat(repair.heartbeat, run_size).count());
  // A hub's writers (its own heartbeats) heartbeat more slowly in a run of
  // many participants (qos.hpp hub_heartbeat()); what it does as a reader
  // (AckDelay, AutoReschedNackDelay) keeps the run's period.
  const long writer_hb =
      plan.hub ? static_cast<long>(hub_heartbeat(std::chrono::microseconds(hb), hub_participants).count()) : hb;
  const char* multicast = network.multicast && plan.multicast ? "true" : "false";
  // A plan's fixed index i (discovery_plan.hpp): Cyclone 0.10 takes fixed
  // indices up to 120 only, so the index stays 0 and the unicast offsets
  // move by 2 i, which gives the standard ports of index i (7410 + 250 d +
  // 2 i and the next). Its announcements carry its locators, so no
  // participant ever needs the index itself.
  const bool fixed = plan.participant_index >= 0;
  const std::string index = fixed ? std::string("0") : std::string("auto");
  std::ostringstream xml;
  xml << "<CycloneDDS><Domain Id=\"any\">"
      << "<General>"
      << "<Interfaces><NetworkInterface name=\"" << network.interface_name << "\" multicast=\"" << multicast
      << "\" presence_required=\"true\"/></Interfaces>"
      << "<AllowMulticast>" << (multicast == std::string("false") ? "false" : "spdp") << "</AllowMulticast>"
      << "<DontRoute>" << (network.loopback ? "true" : "false") << "</DontRoute>"
      << "</General>"
      << "<Discovery>"
      << "<ParticipantIndex>" << index << "</ParticipantIndex>"
      << "<MaxAutoParticipantIndex>" << max_participant_index << "</MaxAutoParticipantIndex>"
      << "<Peers>" << peers_xml(network, domain_id, participant_index_limit, plan) << "</Peers>";
  if (fixed)
    xml << "<Ports><UnicastMetaOffset>"
        << RtpsPortMapping::kUnicastDiscoveryOffset + RtpsPortMapping::kParticipantGain * plan.participant_index
        << "</UnicastMetaOffset><UnicastDataOffset>"
        << RtpsPortMapping::kUnicastDataOffset + RtpsPortMapping::kParticipantGain * plan.participant_index
        << "</UnicastDataOffset></Ports>";
  xml
      << "</Discovery>"
      << "<Internal>"
      << "<HeartbeatInterval min=\"" << writer_hb << " us\" minsched=\"" << writer_hb << " us\" max=\"8 s\">"
      << writer_hb << " us</HeartbeatInterval>"
      << "<NackDelay>" << repair.heartbeat_response_delay.count() << " us</NackDelay>"
      << "<AckDelay>" << hb << " us</AckDelay>"
      << "<AutoReschedNackDelay>" << hb << " us</AutoReschedNackDelay>"
      << "<Watermarks><WhcAdaptive>false</WhcAdaptive><WhcHigh>" << repair.whc_high_bytes << " B</WhcHigh><WhcHighInit>"
      << repair.whc_high_bytes << " B</WhcHighInit></Watermarks>";
  if (run_size > kNodesAtTablePeriod)
    xml << "<SocketReceiveBufferSize max=\"" << kSocketBufferBytes << " B\"/>";
  xml << "</Internal>";
  if (!security_log.empty())
    // Cyclone 0.10 has no security logging plugin: its handshake and access
    // control events are discovery-category traces and warnings.
    xml << "<Tracing><Category>fatal,error,warning,info,discovery</Category><OutputFile>" << security_log
        << "</OutputFile></Tracing>";
  xml << "</Domain></CycloneDDS>";
  return xml.str();
}

/// Configuration used for dds_create_domain. Experts may replace it
/// completely with the environment variable RESBED_CYCLONE_CONFIG (an XML
/// string or a "file://..." URI, anything dds_create_domain accepts). The
/// replacement is taken as is: it is then the expert's responsibility to keep
/// all traffic on loopback, and the discovery plan's fixed index, peers and
/// hub heartbeat are its to give too (a run's Fast DDS participants keep
/// theirs and announce to the hubs' planned ports). CYCLONEDDS_URI is
/// ignored by this backend.
std::string cyclone_config_xml(const ResolvedNetwork& network, int domain_id, int participant_index_limit,
                               const DiscoveryPlan& plan, int hub_participants, int run_size,
                               const std::string& security_log) {
  if (const char* env = std::getenv("RESBED_CYCLONE_CONFIG"); env != nullptr && *env != '\0') return env;
  return default_config_xml(network, domain_id, participant_index_limit, plan, hub_participants, run_size,
                            security_log);
}

/// One Cyclone domain instance of this process, shared by all transports
/// with the same domain id; deleted with the last one.
class DomainOwner {
 public:
  DomainOwner(int domain_id, const ResolvedNetwork& network, int participant_index_limit, const DiscoveryPlan& plan,
              int hub_participants, int run_size, const std::string& security_log) {
    const std::string config =
        cyclone_config_xml(network, domain_id, participant_index_limit, plan, hub_participants, run_size, security_log);
    const dds_entity_t domain = dds_create_domain(static_cast<dds_domainid_t>(domain_id), config.c_str());
    if (domain < 0) {
      if (plan.participant_index >= 0)
        fail("dds_create_domain(" + std::to_string(domain_id) + ") with the ports of participant index " +
                 std::to_string(plan.participant_index) + " (UDP port " +
                 std::to_string(RtpsPortMapping::unicast_discovery_port(domain_id, plan.participant_index)) +
                 "): is another DDS participant of this domain on this host holding it? see the process log",
             domain);
      fail("dds_create_domain(" + std::to_string(domain_id) + ") with participant indices 0.." +
               std::to_string(participant_index_limit - 1) + " (when every index is taken, the run has more DDS "
               "participants on this host than it was sized for; see the process log)",
           domain);
    }
    handle_ = EntityHandle(domain);
  }

  /// The network and index limit of the first transport of a domain
  /// configure it (a process has one network and one run).
  static std::shared_ptr<DomainOwner> acquire(int domain_id, const NetworkOptions& options, int participant_index_limit,
                                              const DiscoveryPlan& plan, int hub_participants, int run_size,
                                              const std::string& security_log) {
    Registry& registry = Registry::instance();
    std::unique_lock lock(registry.mutex);
    for (;;) {
      auto it = registry.domains.find(domain_id);
      if (it == registry.domains.end()) break;
      if (auto existing = it->second.lock()) return existing;
      // The last user is deleting this domain right now; a new instance of
      // the same id can only be created once that is finished.
      registry.erased.wait(lock);
    }
    std::shared_ptr<DomainOwner> created(new DomainOwner(domain_id, resolve_network(options), participant_index_limit, plan, hub_participants, run_size, security_log), [domain_id](DomainOwner* owner) {
      Registry& reg = Registry::instance();
      delete owner;  // dds_delete(domain) outside the lock
      std::lock_guard guard(reg.mutex);
      reg.domains.erase(domain_id);
      reg.erased.notify_all();
    });
    registry.domains[domain_id] = created;
    return created;
  }

 private:
  struct Registry {
    std::mutex mutex;
    std::condition_variable erased;
    std::map<int, std::weak_ptr<DomainOwner>> domains;
    static Registry& instance() {
      static Registry registry;
      return registry;
    }
  };
  EntityHandle handle_;
};

// ---------------------------------------------------------------------------
// QoS mapping (the only input is the topic table's QoS, topic_qos())

QosPtr make_endpoint_qos(Topic topic) {
  const TopicQos& q = topic_spec(topic).qos;
  const std::string what = std::string("QoS of topic ") + topic_name(topic);
  if (!q.keep_all && (q.depth < 1 || q.depth > q.max_samples))
    throw TransportError("cyclone: " + what + ": KEEP_LAST depth " + std::to_string(q.depth) +
                         " outside 1.." + std::to_string(q.max_samples));
  if (q.max_samples < 1) throw TransportError("cyclone: " + what + ": max_samples must be positive");
  QosPtr qos = make_qos(what);
  // max_blocking_time: how long a reliable KEEP_ALL writer may block on a
  // full history before dds_write fails (then a TransportError).
  dds_qset_reliability(qos.get(), q.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_SECS(5));
  dds_qset_durability(qos.get(), q.durability == Durability::kTransientLocal ? DDS_DURABILITY_TRANSIENT_LOCAL
                                                                             : DDS_DURABILITY_VOLATILE);
  if (q.keep_all)
    dds_qset_history(qos.get(), DDS_HISTORY_KEEP_ALL, 0);
  else
    dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, q.depth);
  // Unkeyed topics: one instance, so per-instance limit == total limit.
  dds_qset_resource_limits(qos.get(), q.max_samples, DDS_LENGTH_UNLIMITED, q.max_samples);
  // Plain XCDR1 (what Fast DDS 2.9 expects); explicit so an IDL change cannot
  // silently switch the encoding.
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos.get(), 1, &xcdr1);
  // q.cyclone_heartbeat and the response delays: domain-wide, see default_config_xml(). q.data_sharing: Fast
  // DDS only (Cyclone's shared memory is not configured, i.e. off).
  return qos;
}

// ---------------------------------------------------------------------------
// DDS Security (security.hpp): Cyclone's built-in plugins, loaded by full
// path from Debian's private plugin directory, configured by participant
// QoS properties (dds.sec.*, Cyclone's names for the DDS Security 1.1
// properties). The same files as the Fast DDS backend's.

std::string file_uri(const std::string& path) {
  std::error_code ec;
  const std::filesystem::path absolute = std::filesystem::absolute(path, ec);
  return "file:" + (ec ? path : absolute.string());
}

void set_security_properties(dds_qos_t* qos, const SecurityFiles& files) {
  const std::string dir = RESBED_CYCLONE_SECURITY_PLUGIN_DIR;
  const std::pair<const char*, std::string> properties[] = {
      {"dds.sec.auth.library.path", dir + "/libdds_security_auth.so"},
      {"dds.sec.auth.library.init", "init_authentication"},
      {"dds.sec.auth.library.finalize", "finalize_authentication"},
      {"dds.sec.crypto.library.path", dir + "/libdds_security_crypto.so"},
      {"dds.sec.crypto.library.init", "init_crypto"},
      {"dds.sec.crypto.library.finalize", "finalize_crypto"},
      {"dds.sec.access.library.path", dir + "/libdds_security_ac.so"},
      {"dds.sec.access.library.init", "init_access_control"},
      {"dds.sec.access.library.finalize", "finalize_access_control"},
      {"dds.sec.auth.identity_ca", file_uri(files.identity_ca)},
      {"dds.sec.auth.identity_certificate", file_uri(files.identity_certificate)},
      {"dds.sec.auth.private_key", file_uri(files.private_key)},
      {"dds.sec.access.permissions_ca", file_uri(files.permissions_ca)},
      {"dds.sec.access.governance", file_uri(files.governance)},
      {"dds.sec.access.permissions", file_uri(files.permissions)},
  };
  for (const auto& [name, value] : properties) dds_qset_prop(qos, name, value.c_str());
}

// ---------------------------------------------------------------------------
// The transport

class CycloneTransport final : public Transport {
 public:
  explicit CycloneTransport(const TransportOptions& options)
      : options_(options), domain_(DomainOwner::acquire(options.domain_id, options.network, options.participant_index_limit,
                                   options.discovery, hub_served_participants(options), repair_run_size(options),
                                   options.security ? options.security->log_file : std::string())) {
    QosPtr qos = make_qos("participant " + options.participant);
    dds_qset_entity_name(qos.get(), options.participant.c_str());
    if (options.security && options.security->mode != SecurityMode::kNone)
      set_security_properties(qos.get(), *options.security);
    participant_ = EntityHandle(check(
        dds_create_participant(static_cast<dds_domainid_t>(options.domain_id), qos.get(), nullptr),
        "dds_create_participant(" + options.participant + ", domain " + std::to_string(options.domain_id) + ")"));
    set_writer_rule(options.legitimate_writer);
    set_run_participants(options.run_participants);
    if (options.legitimate_writer || !options.run_participants.empty()) {
      // The discovered participants (DCPSParticipant): who wrote a sample,
      // whose endpoint a match is.
      participants_ = EntityHandle(check(dds_create_reader(participant_.get(), DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr),
                                         "dds_create_reader(DCPSParticipant)"));
    }
  }

  ~CycloneTransport() override {
    // Readers first (dds_delete waits for running listener callbacks, which
    // use the endpoint contexts), then writers and topics, then the
    // participant; the domain goes with the last transport using it.
    for (auto& [topic, endpoint] : endpoints_) endpoint->reader.reset();
    for (auto& [topic, endpoint] : endpoints_) endpoint->writer.reset();
    for (auto& [topic, endpoint] : endpoints_) endpoint->topic.reset();
    participants_.reset();
    participant_.reset();
  }

  std::string backend_name() const override { return "cyclone"; }

  /// Every DCPSParticipant instance but this participant's own (a node's
  /// transport has the reader: it is given the run's participants).
  std::vector<std::string> discovered_participants() const override {
    std::set<std::string> names;
    if (!participants_) return {};
    const dds_instance_handle_t own = [&] {
      dds_instance_handle_t handle = 0;
      (void)dds_get_instance_handle(participant_.get(), &handle);
      return handle;
    }();
    // One loan of every sample (read, not take: the match check reads the
    // same instances); a run has at most a few thousand participants.
    constexpr std::size_t kMost = 8192;
    std::vector<void*> samples(kMost, nullptr);
    std::vector<dds_sample_info_t> infos(kMost);
    const dds_return_t n = dds_read(participants_.get(), samples.data(), infos.data(), kMost, kMost);
    for (dds_return_t k = 0; k < n; ++k) {
      if (!infos[k].valid_data || infos[k].instance_handle == own) continue;
      const auto* data = static_cast<const dds_builtintopic_participant_t*>(samples[k]);
      char* name = nullptr;
      if (data->qos != nullptr && dds_qget_entity_name(data->qos, &name) && name != nullptr) {
        names.insert(name);
        dds_free(name);
      } else {
        names.insert("?");
      }
    }
    if (n > 0) (void)dds_return_loan(participants_.get(), samples.data(), n);
    return {names.begin(), names.end()};
  }
  bool supports_direct_delivery() const override { return true; }

  void open(const std::vector<TopicKey>& writes, const std::vector<TopicKey>& reads) override {
    if (opened_) throw TransportError("cyclone: open() called twice on participant " + options_.participant);
    opened_ = true;
    for (const TopicKey& topic : writes) {
      Endpoint& endpoint = endpoint_for(topic);
      if (endpoint.writer) continue;
      QosPtr qos = make_endpoint_qos(topic.topic);
      endpoint.writer = EntityHandle(check(dds_create_writer(participant_.get(), endpoint.topic.get(), qos.get(), nullptr),
                                           std::string("dds_create_writer(") + topic_name(topic) + ")"));
      check(dds_set_status_mask(endpoint.writer.get(), DDS_PUBLICATION_MATCHED_STATUS),
            std::string("dds_set_status_mask(writer ") + topic_name(topic) + ")");
    }
    for (const TopicKey& topic : reads) {
      Endpoint& endpoint = endpoint_for(topic);
      if (endpoint.reader) continue;
      QosPtr qos = make_endpoint_qos(topic.topic);
      ListenerPtr listener(dds_create_listener(&endpoint));
      if (!listener) throw TransportError(std::string("cyclone: dds_create_listener failed for ") + topic_name(topic));
      dds_lset_data_available(listener.get(), &CycloneTransport::on_data_available);
      // The listener is installed at creation, so no sample (TRANSIENT_LOCAL
      // history included) can arrive unnoticed; dds_create_reader copies it.
      endpoint.reader =
          EntityHandle(check(dds_create_reader(participant_.get(), endpoint.topic.get(), qos.get(), listener.get()),
                             std::string("dds_create_reader(") + topic_name(topic) + ")"));
      // DATA_AVAILABLE must stay enabled for the listener; SUBSCRIPTION_MATCHED
      // wakes wait_matched().
      check(dds_set_status_mask(endpoint.reader.get(), DDS_DATA_AVAILABLE_STATUS | DDS_SUBSCRIPTION_MATCHED_STATUS),
            std::string("dds_set_status_mask(reader ") + topic_name(topic) + ")");
      // Samples that arrived between creation and here are taken as well.
      endpoint.take_all(endpoint.reader.get());
    }
  }

  void write(const TopicKey& topic, const AnyMessage& message) override {
    auto it = endpoints_.find(topic);
    if (it == endpoints_.end() || !it->second->writer)
      throw TransportError(std::string("cyclone: topic ") + topic_name(topic) + " is not opened for writing by " +
                           options_.participant);
    if (!message_matches_topic(topic, message))
      throw TransportError(std::string("cyclone: message type (variant index ") + std::to_string(message.index()) +
                           ") does not belong on topic " + topic_name(topic));
    check(cyclone_wire::write(it->second->writer.get(), message), std::string("dds_write(") + topic_name(topic) + ")");
  }

  void wait_matched(const MatchExpectation& expectation, std::chrono::milliseconds timeout) override {
    struct Wanted {
      TopicKey topic;
      bool writer;  // local writer (counts matched readers) or local reader
      dds_entity_t entity;
      int expected;
      int current = 0;
      std::string outsiders;  // matched endpoints that do not count (counted_matches)
    };
    std::vector<Wanted> wanted;
    for (const auto& [topic, count] : expectation.readers_per_written_topic) {
      auto it = endpoints_.find(topic);
      if (it == endpoints_.end() || !it->second->writer)
        throw TransportError(std::string("cyclone: wait_matched: topic ") + topic_name(topic) +
                             " is not opened for writing by " + options_.participant);
      wanted.push_back({topic, true, it->second->writer.get(), count});
    }
    for (const auto& [topic, count] : expectation.writers_per_read_topic) {
      auto it = endpoints_.find(topic);
      if (it == endpoints_.end() || !it->second->reader)
        throw TransportError(std::string("cyclone: wait_matched: topic ") + topic_name(topic) +
                             " is not opened for reading by " + options_.participant);
      wanted.push_back({topic, false, it->second->reader.get(), count});
    }
    if (wanted.empty()) return;

    EntityHandle waitset(check(dds_create_waitset(participant_.get()), "dds_create_waitset"));
    for (std::size_t i = 0; i < wanted.size(); ++i)
      check(dds_waitset_attach(waitset.get(), wanted[i].entity, static_cast<dds_attach_t>(i)),
            std::string("dds_waitset_attach(") + topic_name(wanted[i].topic) + ")");

    // Reading a matched status also resets its trigger, so each wake-up is
    // followed by a fresh look at every count.
    auto satisfied = [&] {
      bool all = true;
      for (Wanted& w : wanted) {
        if (match_check_on()) {
          // The statuses still reset the waitset's triggers.
          if (w.writer) {
            dds_publication_matched_status_t status;
            check(dds_get_publication_matched_status(w.entity, &status), "dds_get_publication_matched_status");
          } else {
            dds_subscription_matched_status_t status;
            check(dds_get_subscription_matched_status(w.entity, &status), "dds_get_subscription_matched_status");
          }
          w.current = counted_matches(w.entity, w.writer, w.topic, w.outsiders);
        } else if (w.writer) {
          dds_publication_matched_status_t status;
          check(dds_get_publication_matched_status(w.entity, &status),
                std::string("dds_get_publication_matched_status(") + topic_name(w.topic) + ")");
          w.current = static_cast<int>(status.current_count);
        } else {
          dds_subscription_matched_status_t status;
          check(dds_get_subscription_matched_status(w.entity, &status),
                std::string("dds_get_subscription_matched_status(") + topic_name(w.topic) + ")");
          w.current = static_cast<int>(status.current_count);
        }
        if (w.current < w.expected) all = false;
      }
      return all;
    };

    const auto deadline = std::chrono::steady_clock::now() + timeout;
    std::vector<dds_attach_t> triggered(wanted.size());
    while (!satisfied()) {
      const auto remaining = deadline - std::chrono::steady_clock::now();
      if (remaining <= std::chrono::steady_clock::duration::zero()) {
        std::vector<EndpointMatch> report;
        for (const Wanted& w : wanted) report.push_back({w.topic, w.writer, w.current, w.expected, w.outsiders});
        throw TransportError(match_timeout_message("cyclone", options_.participant + " (domain " +
                                                                  std::to_string(options_.domain_id) + ")",
                                                   timeout, report));
      }
      const dds_duration_t wait_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(remaining).count();
      check(dds_waitset_wait(waitset.get(), triggered.data(), triggered.size(), wait_ns), "dds_waitset_wait");
    }
  }

 private:
  struct Endpoint {
    CycloneTransport* owner = nullptr;
    TopicKey topic_id{};
    std::size_t alternative = 0;
    EntityHandle topic;
    EntityHandle writer;
    EntityHandle reader;
    std::mutex take_mutex;  // one taker at a time keeps the inbox in arrival order

    /// Takes every available sample (loaned) and pushes the valid ones into
    /// the inbox. Called from Cyclone's listener thread (or from dds_write's
    /// thread for local delivery).
    void take_all(dds_entity_t reader) {
      std::lock_guard lock(take_mutex);
      constexpr std::size_t kBatch = 64;
      std::array<void*, kBatch> samples{};
      std::array<dds_sample_info_t, kBatch> infos{};
      for (;;) {
        samples.fill(nullptr);  // null first entry: Cyclone loans the buffers
        const dds_return_t n = dds_take(reader, samples.data(), infos.data(), kBatch, kBatch);
        if (n < 0) fail(std::string("dds_take(") + topic_name(topic_id) + ")", n);
        if (n == 0) return;
        try {
          for (dds_return_t i = 0; i < n; ++i) {
            if (!infos[i].valid_data) continue;  // dispose/unregister notification
            owner->deliver_from(topic_id, Received{topic_id.topic, cyclone_wire::from_sample(alternative, samples[i])},
                                owner->writer_of(reader, infos[i].publication_handle));
          }
        } catch (...) {
          (void)dds_return_loan(reader, samples.data(), n);
          throw;
        }
        check(dds_return_loan(reader, samples.data(), n),
              std::string("dds_return_loan(") + topic_name(topic_id) + ")");
        if (static_cast<std::size_t>(n) < kBatch) return;
      }
    }
  };

  // `reader` is passed in because the first callback can run inside
  // dds_create_reader, before Endpoint::reader holds the handle.
  static void on_data_available(dds_entity_t reader, void* arg) {
    auto* endpoint = static_cast<Endpoint*>(arg);
    try {
      endpoint->take_all(reader);
    } catch (const std::exception& e) {
      // Never let an exception cross the C callback; the lockstep protocol
      // detects the missing sample as a stalled step.
      std::fprintf(stderr, "resbed cyclone: %s: receiving failed: %s\n", endpoint->owner->options_.participant.c_str(),
                   e.what());
    } catch (...) {
      std::fprintf(stderr, "resbed cyclone: %s: receiving failed\n", endpoint->owner->options_.participant.c_str());
    }
  }

  Endpoint& endpoint_for(const TopicKey& topic) {
    auto found = endpoints_.find(topic);
    if (found == endpoints_.end()) {
      auto endpoint = std::make_unique<Endpoint>();
      endpoint->owner = this;
      endpoint->topic_id = topic;
      endpoint->alternative = topic_spec(topic.topic).message_index;
      QosPtr qos = make_endpoint_qos(topic.topic);
      endpoint->topic = EntityHandle(check(
          dds_create_topic(participant_.get(), cyclone_wire::descriptor_for(endpoint->alternative), topic_name(topic).c_str(), qos.get(), nullptr),
          std::string("dds_create_topic(") + topic_name(topic) + ")"));
      found = endpoints_.emplace(topic, std::move(endpoint)).first;
    }
    return *found->second;
  }

  /// The endpoints matched with `entity` (a writer: its readers; a reader:
  /// its writers) that count toward a match (Transport::counts_toward_match:
  /// those of the run's participants); the others go into `outsiders`
  /// ("also matched, not counted: rogue-outsider (<guid>)").
  int counted_matches(dds_entity_t entity, bool writer, const TopicKey& topic, std::string& outsiders) {
    std::vector<dds_instance_handle_t> handles(8);
    std::size_t matched = 0;
    for (;;) {
      const dds_return_t n = writer ? dds_get_matched_subscriptions(entity, handles.data(), handles.size())
                                    : dds_get_matched_publications(entity, handles.data(), handles.size());
      matched = static_cast<std::size_t>(check(n, std::string("dds_get_matched_endpoints(") + topic_name(topic) + ")"));
      if (matched <= handles.size()) break;
      handles.resize(matched);
    }
    int counted = 0;
    outsiders.clear();
    for (std::size_t i = 0; i < matched; ++i) {
      auto known = matched_endpoints_.find(handles[i]);
      if (known == matched_endpoints_.end()) {
        dds_builtintopic_endpoint_t* endpoint = writer ? dds_get_matched_subscription_data(entity, handles[i])
                                                       : dds_get_matched_publication_data(entity, handles[i]);
        if (endpoint == nullptr) continue;  // no longer matched
        const MatchedEndpoint found{guid_text(endpoint->key), participant_named(endpoint->participant_instance_handle)};
        dds_builtintopic_free_endpoint(endpoint);
        if (found.participant.empty()) {  // not remembered: its name may come yet
          note_uncounted_match(outsiders, "a participant that announced no name", found.guid);
          continue;
        }
        known = matched_endpoints_.emplace(handles[i], found).first;
      }
      if (counts_toward_match(known->second.participant)) {
        ++counted;
        continue;
      }
      note_uncounted_match(outsiders, known->second.participant, known->second.guid);
    }
    return counted;
  }

  /// The entity name a participant announced (its DCPSParticipant sample), "" if none.
  std::string participant_named(dds_instance_handle_t participant) {
    std::string out;
    void* samples[1] = {nullptr};
    dds_sample_info_t info{};
    if (dds_read_instance(participants_.get(), samples, &info, 1, 1, participant) == 1) {
      char* name = nullptr;
      const auto* data = static_cast<const dds_builtintopic_participant_t*>(samples[0]);
      if (info.valid_data && data->qos != nullptr && dds_qget_entity_name(data->qos, &name) && name != nullptr) {
        out = name;
        dds_free(name);
      }
      (void)dds_return_loan(participants_.get(), samples, 1);
    }
    return out;
  }

  /// The writer of a sample (its publication handle, `reader` matched):
  /// its GUID from the matched publication data, the name of its
  /// participant from that participant's DCPSParticipant sample (the entity
  /// name a resbed process gives its participant; Fast DDS' participant name
  /// arrives there too). Remembered per handle.
  WriterIdentity writer_of(dds_entity_t reader, dds_instance_handle_t publication) {
    std::lock_guard lock(writers_mutex_);
    if (auto known = writers_.find(publication); known != writers_.end()) return known->second;
    WriterIdentity writer{"unknown (publication handle " + std::to_string(publication) + ")", ""};
    dds_builtintopic_endpoint_t* endpoint = dds_get_matched_publication_data(reader, publication);
    if (endpoint == nullptr) return writer;  // not (or no longer) matched: unknown, not remembered
    writer.guid = guid_text(endpoint->key);
    writer.participant = participant_named(endpoint->participant_instance_handle);
    dds_builtintopic_free_endpoint(endpoint);
    if (!writer.participant.empty()) writers_.emplace(publication, writer);
    return writer;
  }

  /// "0103a1b2.c3d4e5f6.07080910|00000102": prefix and entity id, hex.
  static std::string guid_text(const dds_guid_t& guid) {
    std::string out;
    char byte[3];
    for (int i = 0; i < 16; ++i) {
      std::snprintf(byte, sizeof byte, "%02x", guid.v[i]);
      out += byte;
      if (i == 3 || i == 7) out += '.';
      if (i == 11) out += '|';
    }
    return out;
  }

  TransportOptions options_;
  /// A matched remote endpoint's GUID and participant name, by its instance
  /// handle (counted_matches; wait_matched() runs on one thread at a time).
  struct MatchedEndpoint {
    std::string guid;
    std::string participant;
  };
  std::map<dds_instance_handle_t, MatchedEndpoint> matched_endpoints_;
  std::mutex writers_mutex_;
  std::map<dds_instance_handle_t, WriterIdentity> writers_;  ///< by publication handle (writer_of)
  EntityHandle participants_;  ///< reader of DCPSParticipant (with a writer rule only)
  std::shared_ptr<DomainOwner> domain_;  // declared first: outlives the participant
  EntityHandle participant_;
  bool opened_ = false;
  std::map<TopicKey, std::unique_ptr<Endpoint>> endpoints_;  // stable addresses (listener args)
};

}  // namespace

std::unique_ptr<Transport> make_cyclone_transport(const TransportOptions& options) {
  return std::make_unique<CycloneTransport>(options);
}

}  // namespace resbed
