/// @file fastdds_transport.cpp
/// Fast DDS 2.9 backend of resbed::Transport.
///
/// - One DomainParticipant per Transport, QoS built in code (no XML): only a
///   UDPv4 transport whitelisted to the address of options.network's
///   interface, default 127.0.0.1 (builtin transports, and thus SHM, off),
///   unicast initial peers on the network's peers (default 127.0.0.1) covering
///   kMaxParticipantsPerHost participant ids (discovery works when `lo` has
///   no MULTICAST flag) plus the standard SPDP multicast group, sent and
///   received on loopback only (works inside a namespace with multicast on).
/// - Topic names, types and QoS only from the topic table (topic_table.hpp;
///   QoS from resbed::topic_qos()), QoS mapped onto writer and reader.
/// - Readers push every sample, converted to the plain resbed:: structs, into
///   the Inbox from the Fast DDS listener thread.
/// - Matches are tracked per remote endpoint from the matched listeners;
///   wait_matched blocks on a condition variable fed by them and counts only
///   the run's participants' endpoints when it knows them
///   (TransportOptions::run_participants).
///
/// The fastddsgen-generated types (module resbed_wire) stay in fastdds_wire.cpp.

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include <fastdds/dds/common/InstanceHandle.hpp>
#include <fastdds/dds/core/policy/QosPolicies.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/dds/topic/qos/TopicQos.hpp>
#include <fastdds/rtps/common/Locator.h>
#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include "resbed/errors.hpp"
#include "resbed/qos.hpp"
#include "resbed/topic_table.hpp"
#include "resbed/transport.hpp"
#include "resbed/transport_factory.hpp"
#include "fastdds_wire.hpp"

namespace resbed {
namespace {

using fastdds_wire::Codec;
using fastdds_wire::codec_for;
namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
using eprosima::fastrtps::types::ReturnCode_t;

constexpr const char* kSpdpMulticastGroup = "239.255.0.1";

// ---------------------------------------------------------------------------
// Errors

const char* retcode_name(const ReturnCode_t& rc) {
  switch (rc()) {
    case ReturnCode_t::RETCODE_OK: return "RETCODE_OK";
    case ReturnCode_t::RETCODE_ERROR: return "RETCODE_ERROR";
    case ReturnCode_t::RETCODE_UNSUPPORTED: return "RETCODE_UNSUPPORTED";
    case ReturnCode_t::RETCODE_BAD_PARAMETER: return "RETCODE_BAD_PARAMETER";
    case ReturnCode_t::RETCODE_PRECONDITION_NOT_MET: return "RETCODE_PRECONDITION_NOT_MET";
    case ReturnCode_t::RETCODE_OUT_OF_RESOURCES: return "RETCODE_OUT_OF_RESOURCES";
    case ReturnCode_t::RETCODE_NOT_ENABLED: return "RETCODE_NOT_ENABLED";
    case ReturnCode_t::RETCODE_IMMUTABLE_POLICY: return "RETCODE_IMMUTABLE_POLICY";
    case ReturnCode_t::RETCODE_INCONSISTENT_POLICY: return "RETCODE_INCONSISTENT_POLICY";
    case ReturnCode_t::RETCODE_ALREADY_DELETED: return "RETCODE_ALREADY_DELETED";
    case ReturnCode_t::RETCODE_TIMEOUT: return "RETCODE_TIMEOUT";
    case ReturnCode_t::RETCODE_NO_DATA: return "RETCODE_NO_DATA";
    case ReturnCode_t::RETCODE_ILLEGAL_OPERATION: return "RETCODE_ILLEGAL_OPERATION";
    case ReturnCode_t::RETCODE_NOT_ALLOWED_BY_SECURITY: return "RETCODE_NOT_ALLOWED_BY_SECURITY";
  }
  return "RETCODE_<unknown>";
}

[[noreturn]] void fail(const std::string& what) { throw TransportError("fastdds: " + what); }

void check(const ReturnCode_t& rc, const std::string& what) {
  if (rc != ReturnCode_t::RETCODE_OK) fail(what + " failed: " + retcode_name(rc));
}

/// Where throwing is impossible (destructor, Fast DDS listener thread).
void report(const ReturnCode_t& rc, const std::string& what) noexcept {
  if (rc != ReturnCode_t::RETCODE_OK) {
    std::cerr << "resbed fastdds: " << what << " failed: " << retcode_name(rc) << std::endl;
  }
}

/// A GUID as Fast DDS prints it ("01.0f.../0.0.1.3"): the same text for
/// the prefix a participant announced and the writer of a sample.
template <class Printable>
std::string to_text(const Printable& value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string describe(const TopicKey& topic) {
  return std::string("topic '") + topic_name(topic) + "'";
}

// ---------------------------------------------------------------------------
// QoS

/// DDS Security (security.hpp): Fast DDS' built-in plugins (compiled into
/// Debian's libfastrtps), configured by participant properties from the
/// same files as the Cyclone backend's.
std::string file_uri(const std::string& path) {
  std::error_code ec;
  const std::filesystem::path absolute = std::filesystem::absolute(path, ec);
  return "file://" + (ec ? path : absolute.string());
}

void set_security_properties(dds::DomainParticipantQos& qos, const SecurityFiles& files) {
  auto& properties = qos.properties().properties();
  properties.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  properties.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", file_uri(files.identity_ca));
  properties.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", file_uri(files.identity_certificate));
  properties.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", file_uri(files.private_key));
  properties.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  properties.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", file_uri(files.permissions_ca));
  properties.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", file_uri(files.governance));
  properties.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", file_uri(files.permissions));
  properties.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  if (!files.log_file.empty()) {
    // The security events (authentication, access control) into the run's logs/.
    properties.emplace_back("dds.sec.log.plugin", "builtin.DDS_LogTopic");
    properties.emplace_back("dds.sec.log.builtin.DDS_LogTopic.logging_level", "DEBUG_LEVEL");
    properties.emplace_back("dds.sec.log.builtin.DDS_LogTopic.log_file", files.log_file);
  }
}

/// Fast DDS logs errors only (its default); the environment variable
/// RESBED_FASTDDS_LOG=warning (or info, where the library has info logs)
/// lets a run's logs/ show Fast DDS' warnings too, e.g. of its security
/// handshake. Any other value is an error.
void apply_log_verbosity() {
  const char* env = std::getenv("RESBED_FASTDDS_LOG");
  if (env == nullptr || *env == '\0') return;
  const std::string level(env);
  if (level == "error") dds::Log::SetVerbosity(dds::Log::Error);
  else if (level == "warning") dds::Log::SetVerbosity(dds::Log::Warning);
  else if (level == "info") dds::Log::SetVerbosity(dds::Log::Info);
  else fail("RESBED_FASTDDS_LOG=" + level + ": not one of error, warning, info");
}

dds::DomainParticipantQos participant_qos(const TransportOptions& options) {
  // Built from scratch, not from the factory default, so that no XML
  // profile (FASTRTPS_DEFAULT_PROFILES_FILE, ./DEFAULT_FASTRTPS_PROFILES.xml)
  // can change the network pinning.
  dds::DomainParticipantQos qos;
  qos.name(options.participant.empty() ? std::string("resbed") : options.participant);

  // Only UDPv4 on the one interface of options.network (default 127.0.0.1):
  // no SHM, no other interface. Sockets of the whitelisted transport are
  // bound/sent on that interface only, multicast included.
  const ResolvedNetwork network = resolve_network(options.network);
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList = {network.interface_address};
  // Participant ids (ports) probed by unicast discovery on every peer: the
  // run's participant index limit (its participants plus headroom,
  // participant_budget.hpp), the same as Cyclone's MaxAutoParticipantIndex + 1.
  const auto index_limit = static_cast<uint32_t>(std::max(options.participant_index_limit, 1));
  udp->maxInitialPeersRange = index_limit;
  // Socket buffers of kSocketBufferBytes (qos.hpp), as Cyclone asks for
  // (its default: 1 MiB and more): at the OS default (Debian: 208 KiB) a
  // middlebox of 128 agents grouped 16 per process overflowed its receive
  // buffer with every step's burst (UdpRcvbufErrors: 18% of the datagrams),
  // and each lost frame waited for a heartbeat. The kernel caps the request
  // at net.core.rmem_max / wmem_max (docs/hosts.md "Socket buffers").
  udp->receiveBufferSize = static_cast<uint32_t>(kSocketBufferBytes);
  udp->sendBufferSize = static_cast<uint32_t>(kSocketBufferBytes);
  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports.clear();
  qos.transport().user_transports.push_back(udp);

  auto& builtin = qos.wire_protocol().builtin;
  builtin.discovery_config.discoveryProtocol = rtps::DiscoveryProtocol_t::SIMPLE;
  builtin.discovery_config.use_SIMPLE_EndpointDiscoveryProtocol = true;
  builtin.use_WriterLivelinessProtocol = true;
  // A participant whose port pair is taken moves to the next one: as many
  // times as there are indices (Fast DDS's default of 100 would stop a run
  // of more than 100 participants on one host).
  builtin.mutation_tries = index_limit;

  // A discovery plan's fixed index (discovery_plan.hpp): the participant id
  // that gives the standard ports, so that the plan's other participants
  // know where to announce themselves. -1 (auto): the first free one.
  // Port mutation stays on: with mutation_tries 0 Fast DDS 2.9.1 still
  // created the participant when a socket held the plant's discovery port
  // (tried: no error to name), so refusing mutation gains no clear failure.
  // Mutated, it moves by the participant gain, onto the next index's port
  // (which no other socket holds below the ephemeral range unless an
  // outsider took it), and its own announcements to the hubs tell them
  // where it is.
  const DiscoveryPlan& plan = options.discovery;
  if (plan.participant_index >= 0) qos.wire_protocol().participant_id = plan.participant_index;

  // Unicast initial peers: 127.0.0.1 with port 0, which the UDP transport
  // expands to the SPDP unicast ports of participant ids
  // 0..maxInitialPeersRange-1 of this domain; with a plan's indices, the
  // SPDP unicast port of each of them.
  // Every peer of options.network gets the same (its own address first).
  builtin.initialPeersList.clear();
  for (const std::string& address : network.peers) {
    std::vector<uint32_t> ports;
    if (plan.announce_to.empty()) ports.push_back(0);
    for (int index : plan.announce_to)
      ports.push_back(static_cast<uint32_t>(RtpsPortMapping::unicast_discovery_port(options.domain_id, index)));
    for (uint32_t port : ports) {
      rtps::Locator_t unicast_peer;
      unicast_peer.kind = LOCATOR_KIND_UDPv4;
      eprosima::fastrtps::rtps::IPLocator::setIPv4(unicast_peer, address);
      unicast_peer.port = port;
      builtin.initialPeersList.push_back(unicast_peer);
    }
  }

  // Multicast SPDP as well (used where loopback has MULTICAST, e.g. in a
  // network namespace). Explicit port: port 0 would be expanded to unicast
  // ports. Metatraffic multicast reception keeps its default locator.
  // With the network's multicast off (--multicast off, or an interface
  // without MULTICAST) or a plan without it (a star: a multicast
  // announcement reaches everyone) discovery is unicast to the peers only.
  if (network.multicast && plan.multicast) {
    rtps::Locator_t multicast_peer;
    multicast_peer.kind = LOCATOR_KIND_UDPv4;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(multicast_peer, kSpdpMulticastGroup);
    multicast_peer.port =
        qos.wire_protocol().port.getMulticastPort(static_cast<uint32_t>(options.domain_id));
    builtin.initialPeersList.push_back(multicast_peer);
  }
  if (options.security && options.security->mode != SecurityMode::kNone)
    set_security_properties(qos, *options.security);
  return qos;
}

template <typename EndpointQos>
void apply_topic_qos(EndpointQos& qos, const resbed::TopicQos& profile) {
  qos.reliability().kind = profile.reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = profile.durability == Durability::kTransientLocal ? dds::TRANSIENT_LOCAL_DURABILITY_QOS
                                                                            : dds::VOLATILE_DURABILITY_QOS;
  const int32_t depth = std::max(1, profile.depth);
  const int32_t max_samples = profile.keep_all ? std::max(1, profile.max_samples)
                                               : std::max(depth, profile.max_samples);
  if (profile.keep_all) {
    qos.history().kind = dds::KEEP_ALL_HISTORY_QOS;
    qos.history().depth = depth;  // ignored for KEEP_ALL
  } else {
    qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    qos.history().depth = depth;
  }
  // Unkeyed topics: a single instance owns every sample.
  qos.resource_limits().max_instances = 1;
  qos.resource_limits().max_samples = max_samples;
  qos.resource_limits().max_samples_per_instance = max_samples;
  qos.resource_limits().allocated_samples = std::min(qos.resource_limits().allocated_samples, max_samples);
  // Same network path for every vendor and test: no shared memory.
  qos.data_sharing().off();
}

eprosima::fastrtps::Duration_t duration_of(std::chrono::microseconds us) {
  eprosima::fastrtps::Duration_t d;
  d.seconds = static_cast<int32_t>(us.count() / 1000000);
  d.nanosec = static_cast<uint32_t>((us.count() % 1000000) * 1000);
  return d;
}

// Repair timing from topic_qos() (see qos.cpp): the writer heartbeats every
// profile.heartbeat while it has unacknowledged data and answers a NACK
// after nack_response_delay (Fast DDS default 5 ms); the reader answers a
// heartbeat after heartbeat_response_delay (default 5 ms). Positive ACKs stay
// on, so RELIABLE keeps its meaning. The history of a frame topic is sized
// from the actual samples (dynamic reusable payloads), not from the type's
// maximum size.
// The heartbeat period grows with a run of more than 12 nodes
// (run_heartbeat(), qos.hpp): 128 agents grouped in 8 processes at the
// table's 1 ms spent 340 ms a step, most of it on heartbeats.
// A discovery hub's writers (discovery_plan.hpp) heartbeat at
// hub_heartbeat() in a run of many participants, as Cyclone's do.
dds::DataWriterQos writer_qos(Topic topic, int run_size, int hub_participants) {
  const resbed::TopicQos& profile = topic_spec(topic).qos;
  dds::DataWriterQos qos;
  apply_topic_qos(qos, profile);
  std::chrono::microseconds heartbeat = run_heartbeat(profile.heartbeat, run_size);
  if (hub_participants > 0) heartbeat = hub_heartbeat(heartbeat, hub_participants);
  eprosima::fastrtps::Duration_t period = duration_of(heartbeat);
  if (period.seconds == 0 && period.nanosec == 0) period.nanosec = 1000000;  // never 0
  qos.reliable_writer_qos().times.heartbeatPeriod = period;
  qos.reliable_writer_qos().times.nackResponseDelay = duration_of(profile.nack_response_delay);
  qos.reliable_writer_qos().times.nackSupressionDuration = duration_of(std::chrono::microseconds(0));
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  return qos;
}

dds::DataReaderQos reader_qos(Topic topic) {
  const resbed::TopicQos& profile = topic_spec(topic).qos;
  dds::DataReaderQos qos;
  apply_topic_qos(qos, profile);
  qos.reliable_reader_qos().times.heartbeatResponseDelay = duration_of(profile.heartbeat_response_delay);
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  return qos;
}

// ---------------------------------------------------------------------------
// The transport

class FastDdsTransport final : public Transport {
 public:
  explicit FastDdsTransport(const TransportOptions& options);
  ~FastDdsTransport() override;

  std::string backend_name() const override { return "fastdds"; }

  /// Every participant the listener was told of, but this one.
  std::vector<std::string> discovered_participants() const override {
    const std::string own = to_text(participant_->guid().guidPrefix);
    std::set<std::string> names;
    std::lock_guard lock(names_mutex_);
    for (const auto& [prefix, name] : names_)
      if (prefix != own) names.insert(name.empty() ? std::string("?") : name);
    return {names.begin(), names.end()};
  }
  bool supports_direct_delivery() const override { return true; }
  void open(const std::vector<TopicKey>& writes, const std::vector<TopicKey>& reads) override;
  void write(const TopicKey& topic, const AnyMessage& message) override;
  void wait_matched(const MatchExpectation& expectation, std::chrono::milliseconds timeout) override;

 private:
  /// Remote endpoints currently matched with one local endpoint, updated by
  /// its listener. Guarded by FastDdsTransport::match_mutex_.
  struct MatchState {
    int current = 0;                             ///< Fast DDS' current_count: every matched endpoint
    std::map<std::string, std::string> remotes;  ///< matched remote endpoint GUID -> its participant's GUID prefix
    std::string incompatible_qos;                ///< last incompatible policy reported, if any
  };

  class WriterListener final : public dds::DataWriterListener {
   public:
    WriterListener(FastDdsTransport& owner, const TopicKey& topic) : owner_(owner), topic_(topic) {}
    void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& status) override {
      owner_.set_matched(owner_.writer_matches_, topic_, status.current_count, status.current_count_change,
                         status.last_subscription_handle);
    }
    void on_offered_incompatible_qos(dds::DataWriter*, const dds::OfferedIncompatibleQosStatus& status) override {
      owner_.set_incompatible(owner_.writer_matches_, topic_, status.last_policy_id);
    }

   private:
    FastDdsTransport& owner_;
    TopicKey topic_;
  };

  class ReaderListener final : public dds::DataReaderListener {
   public:
    ReaderListener(FastDdsTransport& owner, const TopicKey& topic) : owner_(owner), topic_(topic) {}
    void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& status) override {
      owner_.set_matched(owner_.reader_matches_, topic_, status.current_count, status.current_count_change,
                         status.last_publication_handle);
    }
    void on_requested_incompatible_qos(dds::DataReader*,
                                       const dds::RequestedIncompatibleQosStatus& status) override {
      owner_.set_incompatible(owner_.reader_matches_, topic_, status.last_policy_id);
    }
    void on_data_available(dds::DataReader* reader) override { owner_.drain(*reader, topic_); }

   private:
    FastDdsTransport& owner_;
    TopicKey topic_;
  };

  /// What this participant learnt of one remote participant (SPDP
  /// discovery, DDS Security authentication), for a discovery timeout to
  /// name the participants a secured match is stuck on. Guarded by
  /// match_mutex_.
  struct RemoteParticipant {
    std::string name;
    std::vector<std::string> events;  ///< "discovered at 812 ms", "authenticated at 1630 ms", ...
    bool authenticated = false;
    bool settled = false;  ///< refused (not authorized), removed or dropped: no handshake is pending
    bool refusal_recorded = false;  ///< its refusal, with its name, is in the security log (record_authentication)
    std::optional<std::chrono::steady_clock::time_point> discovered_at;  ///< its first discovery
  };

  /// The names the run's participants announce in discovery (SPDP: the
  /// participant name, TransportOptions::participant), by GUID prefix: who
  /// wrote a sample (deliver_from). Discovery of a participant precedes
  /// every sample of its writers.
  class ParticipantListener final : public dds::DomainParticipantListener {
   public:
    explicit ParticipantListener(FastDdsTransport& owner) : owner_(owner) {}
    void on_participant_discovery(dds::DomainParticipant*, rtps::ParticipantDiscoveryInfo&& info) override {
      owner_.record_discovery(info);
      const std::string prefix = to_text(info.info.m_guid.guidPrefix);
      {
        std::lock_guard lock(owner_.names_mutex_);
        if (info.status == rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT ||
            info.status == rtps::ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT)
          owner_.names_[prefix] = info.info.m_participantName.to_string();
      }
      // An endpoint that matched before its participant was discovered
      // counts now: wake wait_matched() (through match_mutex_, which its
      // check holds, so that the wake-up cannot fall between check and wait).
      { std::lock_guard lock(owner_.match_mutex_); }
      owner_.match_changed_.notify_all();
    }
    void onParticipantAuthentication(dds::DomainParticipant*, rtps::ParticipantAuthenticationInfo&& info) override {
      owner_.record_authentication(info);
    }

   private:
    FastDdsTransport& owner_;
  };

  WriterIdentity writer_of(const dds::SampleInfo& info);

  struct WriterEndpoint {
    std::unique_ptr<WriterListener> listener;
    dds::DataWriter* writer = nullptr;
  };
  struct ReaderEndpoint {
    std::unique_ptr<ReaderListener> listener;
    dds::DataReader* reader = nullptr;
  };

  dds::Topic* topic_entity(const TopicKey& topic);
  void set_matched(std::map<TopicKey, MatchState>& states, const TopicKey& topic, int current, int change,
                   const dds::InstanceHandle_t& remote);
  std::string participant_named(const std::string& prefix);
  int counted_matches(const MatchState& state);
  std::string outsider_matches(const MatchState& state);
  void set_incompatible(std::map<TopicKey, MatchState>& states, const TopicKey& topic, dds::QosPolicyId_t policy);
  void drain(dds::DataReader& reader, const TopicKey& topic);
  void record_discovery(const rtps::ParticipantDiscoveryInfo& info);
  void record_authentication(const rtps::ParticipantAuthenticationInfo& info);
  RemoteParticipant& remote(const rtps::GuidPrefix_t& prefix);
  std::string remote_participants_report();
  std::string pending_authentications(std::chrono::milliseconds timeout);
  void destroy() noexcept;

  std::string participant_name_;
  bool secured_ = false;
  /// The participant's DDS security log (SecurityFiles::log_file, "" for
  /// none): Fast DDS' logging plugin writes it, and record_authentication()
  /// adds the refusals Fast DDS 2.9.1 does not log.
  std::string security_log_;
  int run_size_ = 0;  ///< repair_run_size(): sizes the writers' heartbeat period
  int hub_participants_ = 0;  ///< a discovery hub: the run's participants (hub_heartbeat()); else 0
  std::chrono::steady_clock::time_point created_ = std::chrono::steady_clock::now();
  ParticipantListener participant_listener_{*this};
  mutable std::mutex names_mutex_;
  std::map<std::string, std::string> names_;  ///< participant name by GUID prefix (ParticipantListener)
  dds::DomainParticipantFactory* factory_ = nullptr;
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, dds::TypeSupport> types_;  ///< registered, by type name
  std::map<TopicKey, dds::Topic*> topics_;
  std::map<TopicKey, WriterEndpoint> writers_;
  std::map<TopicKey, ReaderEndpoint> readers_;
  bool opened_ = false;

  std::mutex match_mutex_;
  std::condition_variable match_changed_;
  std::map<TopicKey, MatchState> writer_matches_;
  std::map<TopicKey, MatchState> reader_matches_;
  std::map<std::string, RemoteParticipant> remotes_;  ///< by GUID prefix
};

FastDdsTransport::FastDdsTransport(const TransportOptions& options)
    : participant_name_(options.participant.empty() ? std::string("resbed") : options.participant),
      secured_(options.security && options.security->mode != SecurityMode::kNone),
      security_log_(secured_ ? options.security->log_file : std::string()),
      run_size_(repair_run_size(options)),
      hub_participants_(options.discovery.hub ? hub_served_participants(options) : 0) {
  if (options.domain_id < 0 || options.domain_id > 232) {
    fail("participant '" + participant_name_ + "': domain id " + std::to_string(options.domain_id) +
         " out of range 0..232");
  }
  apply_log_verbosity();
  factory_ = dds::DomainParticipantFactory::get_instance();
  if (factory_ == nullptr) fail("DomainParticipantFactory::get_instance() returned null");
  set_writer_rule(options.legitimate_writer);
  set_run_participants(options.run_participants);
  // Discovery callbacks only: the endpoints' statuses go to their own listeners.
  participant_ = factory_->create_participant(static_cast<dds::DomainId_t>(options.domain_id),
                                              participant_qos(options), &participant_listener_,
                                              dds::StatusMask::none());
  if (participant_ == nullptr) {
    fail("create_participant '" + participant_name_ + "' on domain " + std::to_string(options.domain_id) +
         (options.discovery.participant_index >= 0
              ? " with participant id " + std::to_string(options.discovery.participant_index) + " (UDP port " +
                    std::to_string(RtpsPortMapping::unicast_discovery_port(options.domain_id,
                                                                           options.discovery.participant_index)) +
                    ")"
              : std::string()) +
         " failed");
  }
  {
    // This process' own writers, should it read a topic it writes.
    std::lock_guard lock(names_mutex_);
    names_[to_text(participant_->guid().guidPrefix)] = participant_name_;
  }
  try {
    publisher_ = participant_->create_publisher(dds::PublisherQos());
    if (publisher_ == nullptr) fail("create_publisher of participant '" + participant_name_ + "' failed");
    subscriber_ = participant_->create_subscriber(dds::SubscriberQos());
    if (subscriber_ == nullptr) fail("create_subscriber of participant '" + participant_name_ + "' failed");
  } catch (...) {
    destroy();
    throw;
  }
}

FastDdsTransport::~FastDdsTransport() { destroy(); }

void FastDdsTransport::destroy() noexcept {
  // Reverse creation order: readers, writers, subscriber, publisher, topics,
  // types, participant. Nothing can be thrown from here: failures are
  // reported on stderr, and delete_contained_entities() sweeps up leftovers.
  for (auto& [topic, endpoint] : readers_) {
    if (endpoint.reader != nullptr && subscriber_ != nullptr) {
      report(subscriber_->delete_datareader(endpoint.reader), "delete_datareader for " + describe(topic));
    }
    endpoint.reader = nullptr;
  }
  for (auto& [topic, endpoint] : writers_) {
    if (endpoint.writer != nullptr && publisher_ != nullptr) {
      report(publisher_->delete_datawriter(endpoint.writer), "delete_datawriter for " + describe(topic));
    }
    endpoint.writer = nullptr;
  }
  if (participant_ != nullptr) {
    if (subscriber_ != nullptr) report(participant_->delete_subscriber(subscriber_), "delete_subscriber");
    if (publisher_ != nullptr) report(participant_->delete_publisher(publisher_), "delete_publisher");
    for (auto& [topic, entity] : topics_) {
      if (entity != nullptr) report(participant_->delete_topic(entity), "delete_topic " + describe(topic));
    }
    for (auto& [name, type] : types_) report(participant_->unregister_type(name), "unregister_type '" + name + "'");
    report(participant_->delete_contained_entities(), "delete_contained_entities of '" + participant_name_ + "'");
    report(factory_->delete_participant(participant_), "delete_participant '" + participant_name_ + "'");
  }
  subscriber_ = nullptr;
  publisher_ = nullptr;
  topics_.clear();
  types_.clear();
  participant_ = nullptr;
  // Listeners only now: no entity can call them any more.
  readers_.clear();
  writers_.clear();
}

dds::Topic* FastDdsTransport::topic_entity(const TopicKey& topic) {
  auto found = topics_.find(topic);
  if (found != topics_.end()) return found->second;

  dds::TypeSupport type = codec_for(topic.topic).make_type_support();
  const std::string type_name = type.get_type_name();
  if (types_.count(type_name) == 0) {
    check(participant_->register_type(type, type_name), "register_type '" + type_name + "' for " + describe(topic));
    types_.emplace(type_name, type);
  }
  dds::Topic* entity = participant_->create_topic(topic_name(topic), type_name, dds::TopicQos());
  if (entity == nullptr) fail("create_topic " + describe(topic) + " (type '" + type_name + "') failed");
  topics_.emplace(topic, entity);
  return entity;
}

void FastDdsTransport::open(const std::vector<TopicKey>& writes, const std::vector<TopicKey>& reads) {
  if (opened_) fail("open called twice on participant '" + participant_name_ + "'");
  opened_ = true;
  for (const TopicKey& topic : writes) {
    if (writers_.count(topic) != 0) continue;
    dds::Topic* entity = topic_entity(topic);
    {
      std::lock_guard lock(match_mutex_);
      writer_matches_[topic] = MatchState{};
    }
    WriterEndpoint& endpoint = writers_[topic];
    endpoint.listener = std::make_unique<WriterListener>(*this, topic);
    endpoint.writer = publisher_->create_datawriter(entity, writer_qos(topic.topic, run_size_, hub_participants_), endpoint.listener.get());
    if (endpoint.writer == nullptr) fail("create_datawriter for " + describe(topic) + " failed");
  }
  for (const TopicKey& topic : reads) {
    if (readers_.count(topic) != 0) continue;
    dds::Topic* entity = topic_entity(topic);
    {
      std::lock_guard lock(match_mutex_);
      reader_matches_[topic] = MatchState{};
    }
    ReaderEndpoint& endpoint = readers_[topic];
    endpoint.listener = std::make_unique<ReaderListener>(*this, topic);
    endpoint.reader = subscriber_->create_datareader(entity, reader_qos(topic.topic), endpoint.listener.get());
    if (endpoint.reader == nullptr) fail("create_datareader for " + describe(topic) + " failed");
  }
}

void FastDdsTransport::write(const TopicKey& topic, const AnyMessage& message) {
  auto found = writers_.find(topic);
  if (found == writers_.end() || found->second.writer == nullptr) {
    fail("write on " + describe(topic) + ": not opened for writing by participant '" + participant_name_ + "'");
  }
  if (!message_matches_topic(topic, message)) {
    fail("write on " + describe(topic) + ": message alternative #" + std::to_string(message.index()) +
         " does not belong on this topic");
  }
  check(codec_for(topic.topic).write(*found->second.writer, message), "write on " + describe(topic));
}

// Fast DDS calls a matched listener once per remote endpoint that matched
// (change +1) or went (-1), naming it in the status' last handle.
void FastDdsTransport::set_matched(std::map<TopicKey, MatchState>& states, const TopicKey& topic, int current,
                                   int change, const dds::InstanceHandle_t& remote) {
  {
    std::lock_guard lock(match_mutex_);
    MatchState& state = states[topic];
    state.current = current;
    const rtps::GUID_t guid = rtps::iHandle2GUID(remote);
    if (change > 0)
      state.remotes[to_text(guid)] = to_text(guid.guidPrefix);
    else if (change < 0)
      state.remotes.erase(to_text(guid));
  }
  match_changed_.notify_all();
}

/// The name a matched endpoint's participant announced (names_), "" if not (yet) discovered.
std::string FastDdsTransport::participant_named(const std::string& prefix) {
  std::lock_guard lock(names_mutex_);
  const auto found = names_.find(prefix);
  return found == names_.end() ? std::string() : found->second;
}

/// The matched remote endpoints that count (Transport::counts_toward_match):
/// those of a discovered participant of the run. Called with match_mutex_ held.
int FastDdsTransport::counted_matches(const MatchState& state) {
  if (!match_check_on()) return state.current;
  int counted = 0;
  for (const auto& [endpoint, prefix] : state.remotes) {
    const std::string name = participant_named(prefix);
    if (!name.empty() && counts_toward_match(name)) ++counted;
  }
  return counted;
}

/// "also matched, not counted: rogue-outsider (01.0f...|0.0.2.4)", or "".
/// Called with match_mutex_ held.
std::string FastDdsTransport::outsider_matches(const MatchState& state) {
  if (!match_check_on()) return "";
  std::string out;
  for (const auto& [endpoint, prefix] : state.remotes) {
    const std::string name = participant_named(prefix);
    if (!name.empty() && counts_toward_match(name)) continue;
    note_uncounted_match(out, name.empty() ? "a participant not (yet) discovered" : name, endpoint);
  }
  return out;
}

void FastDdsTransport::set_incompatible(std::map<TopicKey, MatchState>& states, const TopicKey& topic,
                                        dds::QosPolicyId_t policy) {
  {
    std::lock_guard lock(match_mutex_);
    states[topic].incompatible_qos = "incompatible QoS policy id " + std::to_string(static_cast<int>(policy));
  }
  match_changed_.notify_all();
}

void FastDdsTransport::drain(dds::DataReader& reader, const TopicKey& topic) {
  const Codec& codec = codec_for(topic.topic);
  std::optional<AnyMessage> message;
  // Errors cannot be thrown into Fast DDS' listener thread; a failing take
  // is reported and ends this round (the next on_data_available retries).
  for (;;) {
    dds::SampleInfo info;
    const ReturnCode_t rc = codec.take(reader, message, info);
    if (rc == ReturnCode_t::RETCODE_NO_DATA) return;
    if (rc != ReturnCode_t::RETCODE_OK) {
      report(rc, "take_next_sample on " + describe(topic));
      return;
    }
    if (message) deliver_from(topic, Received{topic.topic, std::move(*message)}, writer_of(info));
  }
}

FastDdsTransport::RemoteParticipant& FastDdsTransport::remote(const rtps::GuidPrefix_t& prefix) {
  std::ostringstream key;
  key << prefix;
  return remotes_[key.str()];
}

std::string event_at(const char* what, std::chrono::steady_clock::time_point since) {
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - since);
  return std::string(what) + " at " + std::to_string(ms.count()) + " ms";
}

void FastDdsTransport::record_discovery(const rtps::ParticipantDiscoveryInfo& info) {
  using Status = rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
  const char* what = nullptr;
  switch (info.status) {
    case Status::DISCOVERED_PARTICIPANT: what = "discovered"; break;
    case Status::CHANGED_QOS_PARTICIPANT: return;
    case Status::REMOVED_PARTICIPANT: what = "removed"; break;
    case Status::DROPPED_PARTICIPANT: what = "dropped (lease expired)"; break;
  }
  if (what == nullptr) return;
  std::lock_guard lock(match_mutex_);
  RemoteParticipant& entry = remote(info.info.m_guid.guidPrefix);
  entry.name = info.info.m_participantName.to_string();
  entry.settled = entry.settled || info.status != Status::DISCOVERED_PARTICIPANT;
  if (info.status == Status::DISCOVERED_PARTICIPANT && !entry.discovered_at) entry.discovered_at = std::chrono::steady_clock::now();
  entry.events.push_back(event_at(what, created_));
}

void FastDdsTransport::record_authentication(const rtps::ParticipantAuthenticationInfo& info) {
  const bool authorized = info.status == rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT;
  std::string line;
  {
    std::lock_guard lock(match_mutex_);
    RemoteParticipant& entry = remote(info.guid.guidPrefix);
    entry.authenticated = authorized;
    entry.settled = entry.settled || !authorized;
    entry.events.push_back(event_at(authorized ? "authenticated" : "not authorized", created_));
    if (!authorized && !entry.refusal_recorded && !security_log_.empty()) {
      // Fast DDS 2.9.1 refuses a participant without DDS Security (and one
      // whose handshake fails) through this callback alone: its logging
      // plugin writes no line naming it. One line per remote participant
      // once its name is known (a nameless line is written, and a named one
      // later if the name comes).
      entry.refusal_recorded = !entry.name.empty();
      std::ostringstream prefix;
      prefix << info.guid.guidPrefix;
      line = "resbed fastdds: participant '" + participant_name_ + "': DDS Security: remote participant " +
             (entry.name.empty() ? std::string("(no name announced yet)") : "'" + entry.name + "'") + " (GUID prefix " +
             prefix.str() + ") not allowed: its authentication was refused (UNAUTHORIZED_PARTICIPANT), " +
             entry.events.back() + "\n";
    }
  }
  if (line.empty()) return;
  // Appended outside the lock, in one write: the logging plugin opens the
  // file for appending too, so neither cuts into the other's lines.
  const int fd = ::open(security_log_.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0600);
  if (fd >= 0) {
    (void)!::write(fd, line.data(), line.size());
    ::close(fd);
  }
}

/// "agent-4 (01.0f...): discovered at 812 ms, not authenticated; plant (...): ..."
/// Called with match_mutex_ held.
std::string FastDdsTransport::remote_participants_report() {
  std::ostringstream out;
  int unauthenticated = 0;
  for (const auto& [prefix, entry] : remotes_) {
    if (entry.authenticated) continue;
    out << (unauthenticated++ ? "; " : "") << (entry.name.empty() ? "?" : entry.name) << " (" << prefix << "): ";
    // A run of the same event (a refused outsider: "not authorized" every
    // second) is one entry: "not authorized 20 times, at 452 to 19359 ms".
    for (std::size_t i = 0; i < entry.events.size();) {
      const std::string& first = entry.events[i];
      const std::string what = first.substr(0, first.rfind(" at "));
      std::size_t last = i;
      while (last + 1 < entry.events.size() && entry.events[last + 1].rfind(what + " at ", 0) == 0) ++last;
      out << (i ? ", " : "");
      if (last == i) {
        out << first;
      } else {
        const std::string& final_event = entry.events[last];
        out << what << " " << (last - i + 1) << " times, at " << first.substr(what.size() + 4, first.size() - what.size() - 7)
            << " to " << final_event.substr(what.size() + 4);
      }
      i = last + 1;
    }
  }
  int authenticated = 0;
  for (const auto& [prefix, entry] : remotes_) authenticated += entry.authenticated ? 1 : 0;
  std::ostringstream head;
  head << "DDS Security: " << authenticated << " remote participants authenticated";
  if (unauthenticated) head << ", not (yet) authenticated: " << out.str();
  return head.str();
}

/// The run's own participants whose handshake stalled, the Fast DDS 2.9.1
/// defect (kAuthenticationNeverCompleted): discovered at least half of
/// `timeout` ago and neither authenticated nor refused nor gone since,
/// while this participant did authenticate another ("plant, attacker"; ""
/// if none: one discovered late is slow, not stalled, and a participant
/// that authenticated nobody has another problem, e.g. its network).
/// Called with match_mutex_ held.
std::string FastDdsTransport::pending_authentications(std::chrono::milliseconds timeout) {
  if (!match_check_on()) return "";
  bool authenticated_one = false;
  for (const auto& [prefix, entry] : remotes_) authenticated_one = authenticated_one || entry.authenticated;
  if (!authenticated_one) return "";
  const auto discovered_before = std::chrono::steady_clock::now() - timeout / 2;
  std::string pending;
  for (const auto& [prefix, entry] : remotes_)
    if (!entry.authenticated && !entry.settled && !entry.name.empty() && counts_toward_match(entry.name) &&
        entry.discovered_at && *entry.discovered_at <= discovered_before)
      pending += (pending.empty() ? "" : ", ") + entry.name;
  return pending;
}

WriterIdentity FastDdsTransport::writer_of(const dds::SampleInfo& info) {
  const rtps::GUID_t& guid = info.sample_identity.writer_guid();
  WriterIdentity writer{to_text(guid), ""};
  std::lock_guard lock(names_mutex_);
  if (auto found = names_.find(to_text(guid.guidPrefix)); found != names_.end()) writer.participant = found->second;
  return writer;
}

void FastDdsTransport::wait_matched(const MatchExpectation& expectation, std::chrono::milliseconds timeout) {
  for (const auto& [topic, expected] : expectation.readers_per_written_topic) {
    (void)expected;
    if (writers_.count(topic) == 0) fail("wait_matched: " + describe(topic) + " is not opened for writing");
  }
  for (const auto& [topic, expected] : expectation.writers_per_read_topic) {
    (void)expected;
    if (readers_.count(topic) == 0) fail("wait_matched: " + describe(topic) + " is not opened for reading");
  }

  auto satisfied = [&] {
    for (const auto& [topic, expected] : expectation.readers_per_written_topic) {
      if (counted_matches(writer_matches_[topic]) < expected) return false;
    }
    for (const auto& [topic, expected] : expectation.writers_per_read_topic) {
      if (counted_matches(reader_matches_[topic]) < expected) return false;
    }
    return true;
  };

  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::unique_lock lock(match_mutex_);
  if (match_changed_.wait_until(lock, deadline, satisfied)) return;

  const auto match_note = [this](const MatchState& state) {
    const std::string outsiders = outsider_matches(state);
    if (state.incompatible_qos.empty() || outsiders.empty()) return state.incompatible_qos + outsiders;
    return state.incompatible_qos + "; " + outsiders;
  };
  std::vector<EndpointMatch> report;
  for (const auto& [topic, expected] : expectation.readers_per_written_topic) {
    const MatchState& state = writer_matches_[topic];
    report.push_back({topic, true, counted_matches(state), expected, match_note(state)});
  }
  for (const auto& [topic, expected] : expectation.writers_per_read_topic) {
    const MatchState& state = reader_matches_[topic];
    report.push_back({topic, false, counted_matches(state), expected, match_note(state)});
  }
  std::string message = match_timeout_message("fastdds", participant_name_, timeout, report);
  if (secured_) {
    message += " (" + remote_participants_report() + ")";
    // First, so that a process' last error line (cut at 1000 bytes) keeps
    // it for the launcher (kAuthenticationNeverCompleted).
    if (const std::string pending = pending_authentications(timeout); !pending.empty())
      message = "fastdds: DDS Security " + std::string(kAuthenticationNeverCompleted) + pending + "; " +
                message.substr(std::string("fastdds: ").size());
  }
  throw TransportError(message);
}

}  // namespace

std::unique_ptr<Transport> make_fastdds_transport(const TransportOptions& options) {
  return std::make_unique<FastDdsTransport>(options);
}

}  // namespace resbed
