/// @file rogue_outsider.cpp
/// resbed-rogue (rogue_outsider.hpp).
#include "rogue/rogue_outsider.hpp"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <condition_variable>

#include "attacker/rogue_participant.hpp"
#include "resbed/errors.hpp"
#include "resbed/lockstep.hpp"
#include "resbed/output_file.hpp"
#include "resbed/registry.hpp"
#include "resbed/scenario.hpp"
#include "resbed/security_material.hpp"
#include "resbed/signals.hpp"
#include "resbed/transport_factory.hpp"

namespace resbed {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

/// The one outsider: its participants, its schedule, its record.
class RogueOutsider {
 public:
  RogueOutsider(const Scenario& scenario, const AttackSpec& attack, std::string backend, int domain, std::string out_dir)
      : scenario_(scenario),
        attack_(attack),
        spec_(attack.as<RogueParticipantSpec>()),
        backend_(std::move(backend)),
        domain_(domain),
        out_dir_(std::move(out_dir)),
        participant_(rogue_participant_name(attack.name)),
        secured_(scenario.security.mode != SecurityMode::kNone),
        start_(Clock::now()) {
    for (const LinkId& link : attack_.links) targets_.emplace_back(Topic::kFrameDelivered, link.to);
    record_ = {{"attack", attack_.name},
               {"participant", participant_},
               {"transport", backend_},
               {"security", security_mode_name(scenario_.security.mode)},
               {"identity", secured_ ? rogue_identities().name(spec_.identity) : std::string("none (security off: no plugins)")},
               {"schedule", secured_ ? "its own clock: at [s] of wall time after its start (it cannot read the run)"
                                     : "the run's step, followed by the sent frames it reads"}};
  }

  /// Opens its participants; an identity or grant its own side refuses is a result, recorded.
  void open() {
    const std::optional<SecurityFiles> security = identity();
    if (spec_.does(RogueAction::kForge)) {
      json& f = record_["forge"];
      f = {{"topics", topic_names(targets_)}, {"frames_written", 0}, {"readers_matched", false}, {"attempts", json::array()}};
      std::vector<TopicKey> reads;
      if (!secured_) reads = {Topic::kFrameSent, Topic::kControl};  // the run's step and its end
      std::unique_ptr<Transport> t = participant(security, targets_, reads, f);
      std::lock_guard lock(mutex_);
      forge_ = std::move(t);
      if (forge_ && stopped_) forge_->inbox().close();
    }
    if (spec_.does(RogueAction::kEavesdrop)) {
      json& e = record_["eavesdrop"];
      e = {{"topics", topic_names({Topic::kFrameSent})}, {"writers_matched", false}, {"samples_read", 0},
           {"samples_decoded", 0}};
      eavesdrop_ = participant(security, {}, {Topic::kFrameSent}, e);
      if (eavesdrop_)
        eavesdrop_->set_handler([this](const Received& r) {
          const auto* frame = std::get_if<StepFrame>(&r.message);
          std::lock_guard lock(mutex_);
          ++samples_read_;
          if (frame == nullptr) return;
          ++samples_decoded_;  // deserialized into a frame: its measurements are in the clear
          if (!first_step_) first_step_ = frame->header.step;
          last_step_ = frame->header.step;
        });
    }
  }

  /// Acts at its times, until the run's stop command, a signal, or the end of its time.
  void run() {
    // A backstop only (the launcher ends it with SIGTERM, and with SIGKILL
    // if the launcher dies): the longest the run itself may last.
    const auto deadline = start_ + discovery_timeout(scenario_.lockstep) + std::chrono::seconds(60) +
                          seconds(static_cast<double>(scenario_.steps()) * scenario_.lockstep.step_timeout_s);
    if (wait_until(start_)) {
      // stopped while it opened
    } else if (forge_ && !secured_) {
      note_matches();  // the run's readers of its topics, if discovery matched them already
      follow_run(deadline);
    } else if (forge_) {
      for (double at : spec_.at) {
        if (wait_until(start_ + seconds(at))) break;
        forge(static_cast<uint32_t>(std::llround(at / scenario_.step)), std::nullopt, at);
      }
      wait_until(deadline);
    } else {
      wait_until(deadline);
    }
    std::lock_guard lock(mutex_);
    if (ended_by_.empty()) ended_by_ = "its own deadline";
  }

  /// From any thread (the signal watcher's): ends its sleeps and its reading.
  void stop(const std::string& why) {
    std::lock_guard lock(mutex_);
    if (ended_by_.empty()) ended_by_ = why;
    stopped_ = true;
    if (forge_) forge_->inbox().close();
    idle_.notify_all();
  }

  void write_record() {
    note_matches();
    std::lock_guard lock(mutex_);
    if (record_.contains("eavesdrop")) {
      json& e = record_["eavesdrop"];
      e["samples_read"] = samples_read_;
      e["samples_decoded"] = samples_decoded_;
      if (first_step_) e["steps_seen"] = {*first_step_, last_step_};
    }
    record_["ended_by"] = ended_by_;
    record_["wall_s"] = std::chrono::duration<double>(Clock::now() - start_).count();
    const std::string path = rogue_ground_truth_path(out_dir_, attack_.name);
    std::filesystem::create_directories(std::filesystem::path(path).parent_path());
    write_file_atomically(path, record_.dump(2) + "\n");
  }

 private:
  static Clock::duration seconds(double s) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
  }
  double now_s() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

  static json topic_names(const std::vector<TopicKey>& topics) {
    json names = json::array();
    for (const TopicKey& t : topics) names.push_back(topic_name(t));
    return names;
  }

  /// The files of its identity (nullopt: plain DDS).
  std::optional<SecurityFiles> identity() {
    if (!secured_ || spec_.identity == RogueIdentity::kNone) return std::nullopt;
    const SecurityMode mode = scenario_.security.mode;
    if (spec_.identity == RogueIdentity::kRunCaUnpermitted)
      return security_files(security_dir(out_dir_), participant_, mode);  // made by the launcher, granting nothing it tries
    // Its own CA, which grants it everything it tries: no run trusts it.
    const std::string dir = out_dir_ + "/rogue/" + attack_.name + "-identity";
    ParticipantGrant grant{participant_, {}, {}};
    for (const TopicKey& t : targets_) grant.publish.push_back(topic_name(t));
    grant.subscribe.push_back(topic_name(Topic::kFrameSent));
    write_foreign_identity(dir, "rogue CA of " + attack_.name, domain_, mode, grant, Validity::from_now(30));
    return security_files(dir, participant_, mode);
  }

  std::unique_ptr<Transport> participant(const std::optional<SecurityFiles>& security, const std::vector<TopicKey>& writes,
                                         const std::vector<TopicKey>& reads, json& record) {
    TransportOptions options;
    options.domain_id = domain_;
    options.participant = participant_;
    options.security = security;
    if (options.security) options.security->log_file = dds_security_log_path(out_dir_, participant_);
    options.participant_index_limit = participant_index_limit(dds_participant_count(scenario_));
    std::unique_ptr<Transport> t;
    try {
      t = make_transport(backend_, options);
      t->open(writes, reads);
      record["opened"] = true;
      return t;
    } catch (const Error& e) {
      // E.g. its own access control refusing a writer its grant does not
      // allow. Its participant, if made, stays on the domain to the end (an
      // outsider does not come and go).
      record["opened"] = false;
      record["open_refused"] = e.what();
      std::fprintf(stderr, "rogue: %s\n", e.what());
      if (t) refused_.push_back(std::move(t));
      return nullptr;
    }
  }

  /// Whether its endpoints have (had) a match: a run's reader of a forged
  /// topic, a run's writer of the sent frames. Once true it stays true.
  void note_matches() {
    auto matched = [](Transport& t, const MatchExpectation& e) {
      try {
        t.wait_matched(e, std::chrono::milliseconds(0));
        return true;
      } catch (const Error&) {
        return false;
      }
    };
    if (forge_ && !record_["forge"]["readers_matched"].get<bool>()) {
      MatchExpectation e;
      for (const TopicKey& t : targets_) e.readers_per_written_topic[t] = 1;
      if (matched(*forge_, e)) record_["forge"]["readers_matched"] = true;
    }
    if (eavesdrop_ && !record_["eavesdrop"]["writers_matched"].get<bool>()) {
      MatchExpectation e;
      e.writers_per_read_topic[Topic::kFrameSent] = 1;
      if (matched(*eavesdrop_, e)) record_["eavesdrop"]["writers_matched"] = true;
    }
  }

  /// Security off: forges the frame of step k when the run has sent the frames of step k - 1.
  void follow_run(Clock::time_point deadline) {
    std::size_t next = 0;
    while (next < spec_.at.size()) {
      std::optional<Received> got = forge_->inbox().pop_until(deadline);
      if (!got) return;  // closed (a signal) or its deadline
      if (got->topic == Topic::kControl) {
        const auto& command = std::get<StepCommand>(got->message);
        if (command.stop) {
          stop("the run's stop command");
          return;
        }
        continue;
      }
      const auto* frame = std::get_if<StepFrame>(&got->message);
      if (frame == nullptr) continue;
      const uint32_t seen = frame->header.step;
      while (next < spec_.at.size()) {
        const auto k = static_cast<uint32_t>(std::llround(spec_.at[next] / scenario_.step));
        if (seen + 1 < k) break;
        note_matches();
        forge(std::max(k, seen + 1), seen, spec_.at[next]);
        ++next;
      }
    }
    // Everything forged: wait for the end (the stop command or a signal).
    for (;;) {
      std::optional<Received> got = forge_->inbox().pop_until(deadline);
      if (!got) return;
      if (got->topic == Topic::kControl && std::get<StepCommand>(got->message).stop) {
        stop("the run's stop command");
        return;
      }
    }
  }

  /// One forged measurement frame of step k to every target agent.
  void forge(uint32_t k, std::optional<uint32_t> seen, double at) {
    json attempt = {{"at", at}, {"step", k}, {"wall_s", now_s()}};
    if (seen) attempt["after_step_seen"] = *seen;
    json topics = json::array();
    for (const TopicKey& topic : targets_) {
      StepFrame f;
      f.header = Header{k, k * scenario_.step, node_id::kPlant, k};
      f.receiver = topic.receiver;
      if (const SensorDescriptor* sensor = scenario_.plant.descriptor.sensor_of(topic.receiver))
        for (std::size_t c = 0; c < sensor->channel_sizes.size(); ++c)
          f.measurements.push_back(Measurement{f.header, topic.receiver, static_cast<int32_t>(c),
                                               std::vector<double>(static_cast<std::size_t>(sensor->channel_sizes[c]), spec_.value)});
      json one = {{"topic", topic_name(topic)}};
      try {
        forge_->write(topic, f);
        one["written"] = true;
        record_["forge"]["frames_written"] = record_["forge"]["frames_written"].get<int>() + 1;
      } catch (const Error& e) {
        one["written"] = false;
        one["error"] = e.what();
      }
      topics.push_back(one);
    }
    attempt["writes"] = topics;
    record_["forge"]["attempts"].push_back(attempt);
    std::fprintf(stderr, "rogue: forged step %u at %.3f s wall\n", k, now_s());
  }

  /// Sleeps until `when` or a stop; true if stopped.
  bool wait_until(Clock::time_point when) {
    std::unique_lock lock(mutex_);
    idle_.wait_until(lock, when, [&] { return stopped_; });
    return stopped_;
  }

 private:
  const Scenario& scenario_;
  const AttackSpec& attack_;
  const RogueParticipantSpec& spec_;
  const std::string backend_;
  const int domain_;
  const std::string out_dir_;
  const std::string participant_;
  const bool secured_;
  const Clock::time_point start_;
  std::vector<TopicKey> targets_;
  std::unique_ptr<Transport> forge_, eavesdrop_;
  std::vector<std::unique_ptr<Transport>> refused_;  ///< participants whose endpoints its own plugins refused
  std::mutex mutex_;  ///< guards forge_ (its assignment), the counters, ended_by_, stopped_
  json record_;
  std::string ended_by_;
  uint64_t samples_read_ = 0, samples_decoded_ = 0;
  std::optional<uint32_t> first_step_;
  uint32_t last_step_ = 0;
  bool stopped_ = false;            ///< guarded by mutex_
  std::condition_variable idle_;    ///< a stop wakes its sleeps (with mutex_)
};

}  // namespace

int rogue_main(int argc, char** argv) {
  SignalWatcher::block_signals();
  std::atomic<RogueOutsider*> outsider{nullptr};
  SignalWatcher watcher([&](int signo) {
    if (RogueOutsider* o = outsider.load()) {
      o->stop("signal " + signal_name(signo));
      return;
    }
    std::fprintf(stderr, "rogue: interrupted by %s while starting\n", signal_name(signo).c_str());
    std::fflush(stderr);
    ::_exit(1);
  });
  std::string scenario_path, out_dir = ".", backend = "cyclone", attack_name;
  int domain = 0;
  CLI::App app{"resbed rogue participant (an outsider on the run's domain)"};
  app.add_option("--scenario", scenario_path, "scenario YAML (the run's resolved scenario)")->required();
  app.add_option("--out", out_dir, "run output directory");
  app.add_option("--transport", backend, "fastdds | cyclone")->check(CLI::IsMember({"fastdds", "cyclone"}));
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--attack", attack_name, "the name of its rogue_participant attack")->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  std::unique_ptr<Scenario> scenario;
  const AttackSpec* attack = nullptr;
  try {
    load_plugins_from_environment(registry());
    scenario = std::make_unique<Scenario>(load_scenario(scenario_path));
    for (const AttackSpec* a : outsider_attacks(scenario->attacks))
      if (a->name == attack_name && a->kind == "rogue_participant") attack = a;
    if (attack == nullptr)
      throw ScenarioError("--attack", 1, "attack", "no rogue_participant attack '" + attack_name + "' in " + scenario_path);
  } catch (const Error& e) {
    std::fprintf(stderr, "rogue: %s\n", e.what());
    return 2;
  }
  try {
    RogueOutsider rogue(*scenario, *attack, backend, domain, out_dir);
    outsider.store(&rogue);  // a signal from now on stops it in order (its record is written)
    rogue.open();
    rogue.run();
    outsider.store(nullptr);
    watcher.set_callback([](int) {});
    rogue.write_record();
    std::fprintf(stderr, "rogue: ground truth in %s\n", rogue_ground_truth_path(out_dir, attack_name).c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rogue: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace resbed
