/// @file transport.hpp
/// The one transport interface of resbed. A process opens one Transport
/// (backend chosen at start-up: "fastdds", "cyclone" or "inproc"), declares
/// which topics it writes and reads, waits until its endpoints are matched,
/// then writes samples and receives everything it subscribed to in its
/// Inbox. Backends push received samples into the inbox from their
/// listener/waitset thread; the node code blocks on the inbox's condition
/// variable, never on a timer.
///
/// Topics and QoS: one table (topic_table.hpp) gives every topic its DDS name,
/// message type and one QoS profile (`topic_qos()`, qos.cpp); every backend maps
/// that profile onto its vendor's QoS. Nothing else in the code base sets QoS.
#pragma once

#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include "resbed/discovery_plan.hpp"
#include "resbed/messages.hpp"
#include "resbed/network_options.hpp"
#include "resbed/security.hpp"
#include "resbed/participant_budget.hpp"

namespace resbed {

/// Every DDS topic of resbed. Link traffic travels in step frames
/// (messages.hpp StepFrame): a "sent" side (written by the plant and the
/// agents, read by the attacker middlebox) and a "delivered" side (written by
/// the middlebox, one topic per receiver).
enum class Topic : int {
  kControl = 0,      ///< StepCommand, coordinator -> all (start, stop)
  kProgress,         ///< Progress, all -> coordinator
  kReady,            ///< Ready, all -> coordinator (TRANSIENT_LOCAL)
  kFrameSent,        ///< StepFrame, plant and agents -> attacker
  kFrameDelivered,   ///< StepFrame, attacker -> each receiver (qualified by receiver)
};
constexpr int kTopicCount = 5;

/// One DDS topic: a Topic, optionally qualified by the node that is its only
/// reader. The middlebox writes each receiver's delivered frames on that
/// receiver's own topic (e.g. `resbed_frame_delivered_to_3`), so a sample
/// crosses the network once instead of reaching every agent and being
/// discarded by all but one. Converts implicitly from an unqualified Topic.
struct TopicKey {
  static constexpr int32_t kShared = -2147483647 - 1;  ///< one topic for all readers
  Topic topic = Topic::kControl;
  int32_t receiver = kShared;
  TopicKey() = default;
  TopicKey(Topic t) : topic(t) {}  // NOLINT(google-explicit-constructor): unqualified topic
  TopicKey(Topic t, int32_t to) : topic(t), receiver(to) {}
  auto operator<=>(const TopicKey&) const = default;
};

/// DDS topic name of a topic (identical for both vendors): the base name,
/// plus `_to_<receiver id>` (`_to_plant` for the plant) when qualified.
std::string topic_name(const TopicKey& key);

/// Any message; the alternative must match the topic (see Topic docs).
using AnyMessage = std::variant<StepCommand, Progress, Ready, StepFrame>;

/// Does this message alternative belong on this topic?
bool message_matches_topic(Topic topic, const AnyMessage& message);
inline bool message_matches_topic(const TopicKey& key, const AnyMessage& message) {
  return message_matches_topic(key.topic, message);
}

/// One received sample.
struct Received {
  Topic topic;  ///< the unqualified topic the sample arrived on
  AnyMessage message;
};

/// Who wrote a received sample, as DDS discovery announced it: the writer's
/// GUID and the name of the participant it belongs to (TransportOptions::
/// participant of the process that wrote it; empty if none was announced).
struct WriterIdentity {
  std::string guid;         ///< e.g. "010f8a2b.4c3d0000.00000001|00000102"
  std::string participant;  ///< e.g. "attacker"
};

/// The name of the only participant that may write `message` on `topic`
/// (e.g. "attacker" for a delivered frame), from the run's structure.
using WriterRule = std::function<std::string(const TopicKey& topic, const AnyMessage& message)>;

/// Thread-safe queue of received samples. Backends push from their own
/// threads; the node pops, blocking on a condition variable.
class Inbox {
 public:
  void push(Received received);
  /// Fails the receiving side: the next pop (and every later one) throws
  /// `failure`. The first failure stays.
  void fail(std::exception_ptr failure);
  /// Pops the oldest sample, waiting until `deadline` at most.
  /// Returns std::nullopt on timeout or after close().
  std::optional<Received> pop_until(std::chrono::steady_clock::time_point deadline);
  /// Wakes every waiter; later pops return what is queued, then nullopt.
  void close();
  bool closed() const;
  std::size_t size() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<Received> queue_;
  bool closed_ = false;
  std::exception_ptr failure_;
};

/// How many remote endpoints each local endpoint must see before the
/// process may declare itself ready. With TransportOptions::run_participants
/// only the endpoints of the run's own participants count.
struct MatchExpectation {
  std::map<TopicKey, int> readers_per_written_topic;  ///< matched readers per local writer
  std::map<TopicKey, int> writers_per_read_topic;     ///< matched writers per local reader
};

/// One local endpoint of a wait_matched() expectation and what it has seen.
struct EndpointMatch {
  TopicKey topic;
  bool local_writer = true;  ///< a writer counts matched readers, a reader matched writers
  int matched = 0;
  int expected = 0;
  std::string note;          ///< backend detail (e.g. an incompatible QoS), may be empty
};

/// The TransportError text of a wait_matched() timeout, the same for every
/// backend: "<backend>: participant '<name>' timed out after <ms> ms waiting
/// for matches: writer <topic>: 0 of 1 matched readers; reader <topic>: ..."
/// listing the endpoints short of their expectation.
std::string match_timeout_message(const std::string& backend, const std::string& participant,
                                  std::chrono::milliseconds timeout, const std::vector<EndpointMatch>& endpoints);

/// What a secured backend puts first in a wait_matched() timeout when run
/// participants it discovered long before the timeout ran out were neither
/// authenticated nor refused since, followed by their names: "fastdds: DDS
/// Security authentication never completed with: plant, attacker; ...". Fast DDS 2.9.1 leaves a pair of
/// participants unauthenticated for good now and then (docs/security.md,
/// "Fast DDS: a handshake that never completes"); the launcher then starts
/// the run's processes again (SecuritySpec::authentication_attempts).
inline constexpr char kAuthenticationNeverCompleted[] = "authentication never completed with: ";

/// The participant names that `text` lists after
/// kAuthenticationNeverCompleted (each occurrence), in order; none if it
/// has none. A name is what resbed names a participant: letters, digits,
/// '-', '.' and '_'.
std::vector<std::string> participants_never_authenticated(const std::string& text);

/// Per-process transport. Not copyable; one per node.
class Transport {
 public:
  virtual ~Transport() = default;
  Transport(const Transport&) = delete;
  Transport& operator=(const Transport&) = delete;

  /// "fastdds", "cyclone" or "inproc".
  virtual std::string backend_name() const = 0;

  /// Creates the writers and readers of this process. Called once.
  virtual void open(const std::vector<TopicKey>& writes, const std::vector<TopicKey>& reads) = 0;

  /// Writes one sample. Throws TransportError if the topic is not opened for
  /// writing, the message does not match the topic, or the write fails.
  virtual void write(const TopicKey& topic, const AnyMessage& message) = 0;

  /// Blocks until every local endpoint has at least the expected number of
  /// matched remote endpoints (of TransportOptions::run_participants, if
  /// given: counts_toward_match()). Throws TransportError naming the topic
  /// and the counts on timeout.
  virtual void wait_matched(const MatchExpectation& expectation, std::chrono::milliseconds timeout) = 0;

  /// Samples received on the topics opened for reading.
  Inbox& inbox() { return inbox_; }

  /// Direct delivery: from now on every received sample is handed to
  /// `handler` on the backend's receiving thread (a DDS listener), one at a
  /// time and in arrival order, instead of being queued in the inbox; what
  /// the inbox holds already is handed over first. This saves the hand-off
  /// and the wake-up of a second thread per sample. The handler must not
  /// block and must not throw. Only the DDS backends support it
  /// (supports_direct_delivery()); inproc keeps the inbox, whose scheduler
  /// needs no hand-off. set_handler(nullptr) returns to the inbox, after any
  /// running handler call has returned.
  using Handler = std::function<void(const Received&)>;
  /// Under direct delivery, called (once, on the receiving thread) with the
  /// TransportError of a refused sample (deliver_from), at once if one was
  /// refused before. Must not block or throw. Without one, the failure goes
  /// to the inbox (Inbox::fail).
  using FailureHandler = std::function<void(std::exception_ptr)>;
  virtual bool supports_direct_delivery() const { return false; }

  /// The names the remote participants discovered so far announced
  /// (sorted, each once; unnamed ones as "?"), for the process log: which
  /// participants a discovery plan let this one find (discovery_plan.hpp).
  /// inproc: none (no discovery).
  virtual std::vector<std::string> discovered_participants() const { return {}; }
  void set_handler(Handler handler, FailureHandler on_failure = nullptr);

 protected:
  Transport() = default;
  /// Backends call this for every received sample: to the handler if one is
  /// set, else into the inbox.
  void deliver(Received received);

  /// Writer check (TransportOptions::legitimate_writer): the DDS backends
  /// call this instead of deliver() with the writer of every sample. A
  /// sample from a writer whose participant is not the one the rule names,
  /// or from a second writer of the same topic and participant, is not
  /// delivered: the receiving side fails with a TransportError naming the
  /// topic, the step and the foreign writer's GUID. Without a rule the
  /// sample is delivered unchecked.
  void deliver_from(const TopicKey& topic, Received received, const WriterIdentity& writer);
  void set_writer_rule(WriterRule rule) { writer_rule_ = std::move(rule); }
  /// Match check (TransportOptions::run_participants): does a matched remote
  /// endpoint of participant `participant` count in wait_matched()? Always
  /// without a list; with one only if the name is on it (an outsider's, or a
  /// not yet discovered participant's endpoint, does not).
  bool counts_toward_match(const std::string& participant) const {
    return run_participants_.empty() || run_participants_.count(participant) != 0;
  }
  bool match_check_on() const { return !run_participants_.empty(); }
  /// Appends a matched endpoint that did not count to the list a match
  /// timeout names: "also matched, not counted: WHO (ENDPOINT), ...".
  static void note_uncounted_match(std::string& list, const std::string& who, const std::string& endpoint) {
    list += std::string(list.empty() ? "also matched, not counted: " : ", ") + who + " (" + endpoint + ")";
  }
  void set_run_participants(std::set<std::string> names) { run_participants_ = std::move(names); }

 private:
  void refuse(std::exception_ptr failure);

  Inbox inbox_;
  std::mutex handler_mutex_;  ///< serialises handler calls (several listener threads)
  Handler handler_;
  FailureHandler failure_handler_;
  std::exception_ptr refusal_;  ///< the first refused sample's failure (guarded by handler_mutex_)
  WriterRule writer_rule_;
  std::set<std::string> run_participants_;
  std::mutex writers_mutex_;
  std::map<std::pair<TopicKey, std::string>, std::string> writers_;  ///< (topic, participant) -> its one writer GUID
};

/// Options shared by all backends.
struct TransportOptions {
  int domain_id = 0;        ///< DDS domain (ignored by inproc)
  std::string participant;  ///< participant name, e.g. "agent-3"
  /// Interface, peers and multicast of the DDS backends (ignored by inproc);
  /// the default is loopback only. A backend resolves it (resolve_network)
  /// and throws NetworkConfigError for a bad one.
  NetworkOptions network;
  /// DDS Security: the files the vendor's built-in plugins (authentication
  /// PKI-DH, access control Permissions, crypto AES-GCM-GMAC) are configured
  /// from (security.hpp). nullopt: plain DDS. Ignored by inproc.
  std::optional<SecurityFiles> security;
  /// Participant indices 0..limit-1 of the domain on one host, sized from the
  /// run's participant count (participant_budget.hpp): Cyclone's
  /// MaxAutoParticipantIndex, Fast DDS's unicast discovery peer range and
  /// port mutation tries (ignored by inproc).
  int participant_index_limit = kDefaultParticipantIndexLimit;
  /// The run's lockstep nodes (plant, middleboxes, agents, coordinator;
  /// lockstep_node_count()): the heartbeat periods grow with it beyond 12
  /// (qos.hpp run_heartbeat). 0: not told; the participant count is taken.
  /// Ignored by inproc.
  int run_nodes = 0;
  /// With security off, who may write what (Transport::deliver_from): the
  /// nodes of a run set it from the roles (lockstep.hpp legitimate_writer);
  /// empty: every sample is delivered unchecked. Ignored by inproc.
  WriterRule legitimate_writer;
  /// The names of the run's participants (the coordinator and
  /// ProcessLayout::process_names()): wait_matched() counts a matched remote
  /// endpoint only if its participant is one of them, so that an outsider's
  /// reader or writer on a run topic never stands in for the run's endpoint
  /// a node waits for (docs/security.md "An outsider's endpoint is no
  /// match"). Empty: every matched endpoint counts. Ignored by inproc.
  std::set<std::string> run_participants;
  /// This participant's index and whom it announces itself to
  /// (discovery_plan.hpp); the default: the first free index, every index,
  /// multicast as the network has it. Ignored by inproc.
  DiscoveryPlan discovery;
};

}  // namespace resbed
