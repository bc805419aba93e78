// Network options: parsing, peers, and resolution against this machine's
// interfaces (loopback always exists, and no interface is named
// "resbed-none0"); and the DDS Security material (at the end).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "resbed/network_options.hpp"
#include "resbed/run_permissions.hpp"
#include "resbed/security_material.hpp"
#include "resbed/participant_budget.hpp"
#include "resbed/qos.hpp"
#include "resbed/scenario.hpp"

namespace resbed {
namespace {

std::string error_of(const NetworkOptions& options) {
  try {
    resolve_network(options);
  } catch (const NetworkConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(NetworkOptions, DefaultIsLoopbackWithItsOwnAddressAsThePeer) {
  const ResolvedNetwork resolved = resolve_network(NetworkOptions{});
  EXPECT_EQ(resolved.interface_name, "lo");
  EXPECT_EQ(resolved.interface_address, "127.0.0.1");
  EXPECT_TRUE(resolved.loopback);
  EXPECT_EQ(resolved.peers, std::vector<std::string>{"127.0.0.1"});
  EXPECT_TRUE(NetworkOptions{}.is_default());
}

TEST(NetworkOptions, InterfaceByAddressAndPeersWithoutDuplicates) {
  NetworkOptions options;
  options.interface = "127.0.0.1";
  options.peers = {"10.77.0.2", "127.0.0.1", "10.77.0.2"};
  options.multicast = MulticastMode::kOff;
  const ResolvedNetwork resolved = resolve_network(options);
  EXPECT_EQ(resolved.interface_name, "lo");
  EXPECT_FALSE(resolved.multicast);
  EXPECT_EQ(resolved.peers, (std::vector<std::string>{"127.0.0.1", "10.77.0.2"}));
}

TEST(NetworkOptions, UnknownInterfaceIsNamedWithTheOnesThatExist) {
  NetworkOptions options;
  options.interface = "resbed-none0";
  const std::string error = error_of(options);
  EXPECT_NE(error.find("no such interface 'resbed-none0'"), std::string::npos) << error;
  EXPECT_NE(error.find("lo"), std::string::npos) << error;
  options.interface = "192.0.2.77";  // TEST-NET-1, never configured here
  EXPECT_NE(error_of(options).find("no interface has the address '192.0.2.77'"), std::string::npos);
}

TEST(NetworkOptions, PeerThatIsNotAnAddressIsNamed) {
  NetworkOptions options;
  options.peers = {"10.0.0.1", "host-b"};
  EXPECT_EQ(error_of(options), "peer 'host-b' is not an IPv4 address");
  options.peers = {"10.0.0.256"};
  EXPECT_EQ(error_of(options), "peer '10.0.0.256' is not an IPv4 address");
}

TEST(NetworkOptions, MulticastModes) {
  EXPECT_EQ(parse_multicast_mode("auto"), MulticastMode::kAuto);
  EXPECT_EQ(parse_multicast_mode("on"), MulticastMode::kOn);
  EXPECT_EQ(parse_multicast_mode("off"), MulticastMode::kOff);
  EXPECT_THROW(parse_multicast_mode("sometimes"), NetworkConfigError);
  EXPECT_TRUE(is_ipv4_address("10.1.2.3"));
  EXPECT_FALSE(is_ipv4_address("10.1.2"));
  EXPECT_FALSE(is_ipv4_address("::1"));
}

// The participant budget (participant_budget.hpp): the transports of a run
// are sized from its participant count, and the one remaining limit is the
// UDP port range at the run's domain.
TEST(ParticipantBudget, IndicesAreTheRunsParticipantsPlusHeadroom) {
  EXPECT_EQ(participant_index_limit(7), 7 + kParticipantIndexHeadroom);
  EXPECT_EQ(participant_index_limit(131), 131 + kParticipantIndexHeadroom);
  // The standard RTPS mapping: 7400 + 250 d + 11 + 2 p.
  EXPECT_EQ(RtpsPortMapping::unicast_data_port(0, 0), 7411);
  EXPECT_EQ(RtpsPortMapping::unicast_data_port(139, 31), 7400 + 250 * 139 + 11 + 62);
}

TEST(ParticipantBudget, ARunFitsEveryDomainUpToTheHighestThatKeepsItsPortsBelow65536) {
  const int participants = 128 + 3;  // 128 agents, plant, middlebox, coordinator
  const int highest = highest_domain_for(participants);
  EXPECT_EQ(highest, 231);  // 7411 + 250 * 231 + 2 * 138 = 65437; 232 would reach 65687
  EXPECT_EQ(participant_port_problem(highest, participants), "");
  EXPECT_EQ(participant_port_problem(0, participants), "");
  // Domains up to 199 fit 256 agents one per process (a claimed run takes one below the ephemeral ports).
  EXPECT_EQ(participant_port_problem(199, 256 + 3), "");
}

TEST(ParticipantBudget, TooManyParticipantsForTheDomainNameTheLimitAndTheWayOut) {
  const std::string why = participant_port_problem(232, 131);
  EXPECT_NE(why.find("131 DDS participants"), std::string::npos) << why;
  EXPECT_NE(why.find("up to 65687 in domain 232, above 65535"), std::string::npos) << why;
  EXPECT_NE(why.find("at most 55 participants fit domain 232"), std::string::npos) << why;
  EXPECT_NE(why.find("use --domain 231 or lower"), std::string::npos) << why;
  // The former fixed limit of 32 indices no longer applies: 40 agents fit domain 232's neighbour.
  EXPECT_EQ(participant_port_problem(231, 43), "");
}

TEST(ParticipantBudget, NodesCountEveryAgentWhereParticipantsCountProcesses) {
  Scenario flagship = load_scenario(std::string(RESBED_SOURCE_DIR) + "/scenarios/grid_luenberger.yaml");
  EXPECT_EQ(lockstep_node_count(flagship), 4 + 3);  // 4 agents, plant, middlebox, coordinator
  EXPECT_EQ(dds_participant_count(flagship), 4 + 3);
  flagship.deployment.processes = ProcessOptions{4, 2};  // one agent process, two middleboxes
  EXPECT_EQ(lockstep_node_count(flagship), 4 + 4);
  EXPECT_EQ(dds_participant_count(flagship), 1 + 4);
}

TEST(ParticipantBudget, ALargeRunOnSmallSocketBuffersIsWarnedWithTheWayOut) {
  const long long debian_default = 212992;
  EXPECT_EQ(socket_buffer_shortfall(7, debian_default), "");  // the flagship: never warned
  EXPECT_EQ(socket_buffer_shortfall(132, static_cast<long long>(kSocketBufferBytes)), "");
  const std::string why = socket_buffer_shortfall(132, debian_default);
  EXPECT_NE(why.find("net.core.rmem_max is 212992 bytes"), std::string::npos) << why;
  EXPECT_NE(why.find("132 nodes"), std::string::npos) << why;
  EXPECT_NE(why.find("sysctl -w net.core.rmem_max=4194304"), std::string::npos) << why;
}

TEST(ParticipantBudget, ARunOfMoreParticipantsThanTheCoresDiscoverIsWarnedWithTheWayOut) {
  EXPECT_EQ(discovery_load_warning(7, 2), "");   // the flagship
  EXPECT_EQ(discovery_load_warning(67, 2), "");  // 64 agents one per process: started on 2 cores
  EXPECT_EQ(discovery_load_warning(2 * kParticipantsPerCoreToStart, 2), "");
  EXPECT_EQ(discovery_load_warning(131, 4), "");
  const std::string why = discovery_load_warning(131, 2);  // 128 agents one per process
  EXPECT_NE(why.find("131 DDS participants on a host of 2 CPU cores"), std::string::npos) << why;
  EXPECT_NE(why.find("more than the 80 (40 per core)"), std::string::npos) << why;
  EXPECT_NE(why.find("--agents-per-process K"), std::string::npos) << why;
  EXPECT_NE(why.find("leave discovery at its default star"), std::string::npos) << why;
  EXPECT_EQ(discovery_load_warning(kParticipantsPerCoreToStart, 0), "");  // an unknown core count counts as one
  EXPECT_NE(discovery_load_warning(kParticipantsPerCoreToStart + 1, 0), "");
}

// Repair timing against the run's size (qos.hpp run_heartbeat).
TEST(RepairTiming, TheTablesHeartbeatUpToTwelveNodesAndInProportionBeyond) {
  const std::chrono::microseconds table{1000};
  EXPECT_EQ(run_heartbeat(table, 1), table);
  EXPECT_EQ(run_heartbeat(table, kNodesAtTablePeriod), table);
  EXPECT_EQ(run_heartbeat(table, 24), 2 * table);
  EXPECT_EQ(run_heartbeat(table, 132), 11 * table);  // 128 agents grouped: 11 ms
  EXPECT_EQ(run_heartbeat(std::chrono::microseconds(600), 43), std::chrono::microseconds(2150));
}

TEST(RepairTiming, AHubsHeartbeatGrowsWithTheParticipantsItServesBeyondTwelve) {
  const std::chrono::microseconds run{6550};  // 600 us at 131 nodes
  EXPECT_EQ(hub_heartbeat(run, 1), run);
  EXPECT_EQ(hub_heartbeat(run, kNodesAtTablePeriod), run);  // 128 agents in groups of 16: unchanged
  EXPECT_EQ(hub_heartbeat(run, 24), 2 * run);
  EXPECT_EQ(hub_heartbeat(run, 131), std::chrono::microseconds(6550 * 131 / 12));  // 71.5 ms
}

TEST(ParticipantBudget, ARunOfMoreThan119IndicesReachesTheNextDomainsPorts) {
  EXPECT_EQ(domains_spanned(7), 1);
  EXPECT_EQ(domains_spanned(112), 1);  // indices 0..119: data port 7400 + 250 d + 249, the domain's last
  EXPECT_EQ(domains_spanned(113), 2);  // index 120: 7400 + 250 (d + 1) + 1, the next domain's multicast ports
  EXPECT_EQ(domains_spanned(131), 2);  // 128 agents one per process: indices 0..138
  EXPECT_EQ(domains_spanned(256 + 3), 3);
}

TEST(ParticipantBudget, FixedIndicesStayBelowTheEphemeralPorts) {
  // 131 participants: indices 0..138, the highest port 7411 + 250 d + 276.
  EXPECT_EQ(highest_domain_below_ephemeral(131, 32768), 100);  // 32687; domain 101 reaches 32937
  EXPECT_EQ(ephemeral_port_overlap(100, 131, 32768), "");
  const std::string why = ephemeral_port_overlap(151, 131, 32768);
  EXPECT_NE(why.find("domain 151: the ports of 131 DDS participants reach 45437, into the kernel's ephemeral ports "
                     "(from 32768"),
            std::string::npos)
      << why;
  EXPECT_NE(why.find("use --domain 100 or lower, or leave --domain out"), std::string::npos) << why;
  EXPECT_EQ(highest_domain_below_ephemeral(131, 7000), -1);
  EXPECT_EQ(ephemeral_port_overlap(0, 131, 7000).find("use --domain"), std::string::npos);
}

TEST(RepairTiming, AHubServesTheRunsOwnParticipantsNotItsOutsiders) {
  TransportOptions options;
  options.participant_index_limit = participant_index_limit(7 + 6);  // the flagship and three rogue outsiders
  options.run_participants = {"coordinator", "plant", "attacker", "agent-1", "agent-2", "agent-3", "agent-4"};
  EXPECT_EQ(hub_served_participants(options), 7);  // the table's heartbeat: unchanged
  options.run_participants.clear();                // not told: the participants of the index limit
  EXPECT_EQ(hub_served_participants(options), 13);
}

TEST(RepairTiming, ARunSizesFromItsNodesOrElseFromItsParticipants) {
  TransportOptions options;
  options.participant_index_limit = participant_index_limit(12);  // 8 agent processes of 16 agents, 2 middleboxes, ...
  options.run_nodes = 132;
  EXPECT_EQ(repair_run_size(options), 132);
  options.participant_index_limit = participant_index_limit(7 + 6);  // the flagship and three rogue outsiders
  options.run_nodes = 7;
  EXPECT_EQ(repair_run_size(options), 7);  // the table's periods: outsiders are not the run
  options.participant_index_limit = participant_index_limit(12);
  options.run_nodes = 0;  // not told (a test, a tool): the participants
  EXPECT_EQ(repair_run_size(options), 12);
  options.participant_index_limit = kDefaultParticipantIndexLimit;
  EXPECT_EQ(repair_run_size(options), kDefaultParticipantIndexLimit - kParticipantIndexHeadroom);
}

}  // namespace
}  // namespace resbed

// ------------------------------------------------------ DDS Security material
// (security_material.hpp): what a secured run's processes configure their
// plugins from. Beside the network options: both are how a process's DDS
// traffic is set up, and neither needs DDS to be checked.

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// The text between `<tag>` and `</tag>` of the first such element after `from`.
std::string element(const std::string& xml, const std::string& tag, const std::string& from = "") {
  const std::size_t start = xml.find(from);
  const std::size_t open = xml.find("<" + tag + ">", start == std::string::npos ? 0 : start);
  if (open == std::string::npos) return "";
  const std::size_t begin = open + tag.size() + 2;
  return xml.substr(begin, xml.find("</" + tag + ">", begin) - begin);
}

std::string fresh_dir(const std::string& name) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("resbed-security-" + name + "-" +
                                                                    std::to_string(::getpid()))).string();
  std::filesystem::remove_all(dir);
  return dir;
}

mode_t mode_of(const std::string& path) {
  struct stat st {};
  EXPECT_EQ(::stat(path.c_str(), &st), 0) << path;
  return st.st_mode & 0777;
}

}  // namespace

TEST(SecurityMaterial, EveryRoleIsGrantedExactlyTheTopicsItOpens) {
  const std::vector<resbed::ParticipantGrant> grants = resbed::run_grants(2);
  ASSERT_EQ(grants.size(), 5u);
  auto grant = [&](const std::string& name) {
    for (const auto& g : grants)
      if (g.name == name) return g;
    ADD_FAILURE() << "no grant for " << name;
    return resbed::ParticipantGrant{};
  };
  using Topics = std::vector<std::string>;
  EXPECT_EQ(grant("plant").publish, (Topics{"resbed_frame_sent", "resbed_progress", "resbed_ready"}));
  EXPECT_EQ(grant("plant").subscribe, (Topics{"resbed_control", "resbed_frame_delivered_to_plant"}));
  EXPECT_EQ(grant("agent-2").subscribe, (Topics{"resbed_control", "resbed_frame_delivered_to_2"}));
  EXPECT_EQ(grant("attacker").publish, (Topics{"resbed_frame_delivered_to_plant", "resbed_progress", "resbed_ready",
                                               "resbed_frame_delivered_to_1", "resbed_frame_delivered_to_2"}));
  EXPECT_EQ(grant("attacker").subscribe, (Topics{"resbed_control", "resbed_frame_sent"}));
  EXPECT_EQ(grant("coordinator").publish, (Topics{"resbed_control"}));
}

TEST(SecurityMaterial, DocumentsFollowTheModeAndTheGrant) {
  const std::string sign = resbed::governance_xml(7, resbed::SecurityMode::kSign);
  EXPECT_EQ(element(sign, "id"), "7");
  EXPECT_EQ(element(sign, "allow_unauthenticated_participants"), "false");
  EXPECT_EQ(element(sign, "enable_join_access_control"), "true");
  EXPECT_EQ(element(sign, "rtps_protection_kind"), "SIGN");
  EXPECT_EQ(element(sign, "metadata_protection_kind"), "SIGN");
  EXPECT_EQ(element(sign, "data_protection_kind"), "NONE");  // the submessage MAC covers the payload
  const std::string encrypt = resbed::governance_xml(7, resbed::SecurityMode::kEncrypt);
  EXPECT_EQ(element(encrypt, "rtps_protection_kind"), "ENCRYPT");
  EXPECT_EQ(element(encrypt, "data_protection_kind"), "ENCRYPT");
  EXPECT_THROW(resbed::governance_xml(7, resbed::SecurityMode::kNone), resbed::SecurityError);

  const resbed::ParticipantGrant grant{"agent-1", {"resbed_frame_sent"}, {"resbed_frame_delivered_to_1"}};
  const auto validity = resbed::Validity::from_now(30);
  const std::string permissions = resbed::permissions_xml(grant, "CN=agent-1", 9, validity);
  EXPECT_EQ(element(permissions, "subject_name"), "CN=agent-1");
  EXPECT_EQ(element(permissions, "topics", "<publish>"), "<topic>resbed_frame_sent</topic>");
  EXPECT_EQ(element(permissions, "topics", "<subscribe>"), "<topic>resbed_frame_delivered_to_1</topic>");
  EXPECT_EQ(element(permissions, "default"), "DENY");
  EXPECT_EQ(element(permissions, "id"), "9");
}

TEST(SecurityMaterial, WritesSignedDocumentsAndPrivateKeys) {
  const std::string dir = fresh_dir("write");
  resbed::write_security_material(dir, 5, resbed::SecurityMode::kEncrypt, resbed::run_grants(1),
                                  resbed::Validity::from_now(1));
  EXPECT_EQ(mode_of(dir), 0700u);
  EXPECT_EQ(mode_of(dir + "/identity_ca_key.pem"), 0600u);
  for (const std::string name : {"coordinator", "plant", "attacker", "agent-1"}) {
    const resbed::SecurityFiles files = resbed::security_files(dir, name, resbed::SecurityMode::kEncrypt);
    EXPECT_EQ(mode_of(files.private_key), 0600u) << name;
    EXPECT_EQ(mode_of(dir + "/" + name), 0700u) << name;
    EXPECT_NE(read_text(files.identity_certificate).find("BEGIN CERTIFICATE"), std::string::npos) << name;
    const std::string permissions = read_text(files.permissions);
    // S/MIME clear-signed: the document itself, then the CA's signature.
    EXPECT_NE(permissions.find("Content-Type: multipart/signed"), std::string::npos) << name;
    EXPECT_NE(permissions.find("<subject_name>CN=" + name + "</subject_name>"), std::string::npos) << name;
    EXPECT_NE(permissions.find("application/x-pkcs7-signature"), std::string::npos) << name;
  }
  EXPECT_NE(read_text(dir + "/governance.p7s").find("<rtps_protection_kind>ENCRYPT</rtps_protection_kind>"),
            std::string::npos);
  // Never over an earlier run's material.
  EXPECT_THROW(resbed::write_security_material(dir, 5, resbed::SecurityMode::kSign, resbed::run_grants(1),
                                               resbed::Validity::from_now(1)),
               resbed::SecurityError);
  std::filesystem::remove_all(dir);
}

TEST(SecurityMaterial, AChangedOrExpiredDocumentIsRefusedByName) {
  const std::string dir = fresh_dir("verify");
  resbed::write_security_material(dir, 5, resbed::SecurityMode::kSign, resbed::run_grants(1),
                                  resbed::Validity::from_now(1));
  const auto now = std::chrono::system_clock::now();
  const resbed::SecurityFiles plant = resbed::security_files(dir, "plant", resbed::SecurityMode::kSign);
  EXPECT_NO_THROW(resbed::verify_security_files(plant, now));
  // Two days later: past the grant's not_after (and the certificate's); the grant is named.
  try {
    resbed::verify_security_files(plant, now + std::chrono::hours(48));
    ADD_FAILURE() << "accepted two days after not_after";
  } catch (const resbed::SecurityError& e) {
    EXPECT_NE(std::string(e.what()).find("plant/permissions.p7s: the grant for CN=plant expired at"), std::string::npos)
        << e.what();
  }
  // Another participant's certificate in place of the plant's: no grant for it.
  resbed::SecurityFiles swapped = plant;
  swapped.identity_certificate = dir + "/agent-1/cert.pem";
  try {
    resbed::verify_security_files(swapped, now);
    ADD_FAILURE() << "accepted a certificate the permissions do not name";
  } catch (const resbed::SecurityError& e) {
    EXPECT_NE(std::string(e.what()).find("no grant for CN=agent-1"), std::string::npos) << e.what();
  }
  // The governance changed after signing: named, with the CA it does not verify against.
  {
    std::string text = read_text(dir + "/governance.p7s");
    const std::size_t at = text.find("<rtps_protection_kind>SIGN");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, std::string("<rtps_protection_kind>SIGN").size(), "<rtps_protection_kind>NONE");
    std::ofstream(dir + "/governance.p7s", std::ios::trunc) << text;
  }
  try {
    resbed::verify_security_files(plant, now);
    ADD_FAILURE() << "accepted a changed governance document";
  } catch (const resbed::SecurityError& e) {
    EXPECT_NE(std::string(e.what()).find("governance.p7s: its signature does not verify against"), std::string::npos)
        << e.what();
  }
  std::filesystem::remove_all(dir);
}
