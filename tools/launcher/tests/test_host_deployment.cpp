// The launcher's placement of processes on hosts (host_deployment.hpp): the
// child it supervises for a remote process, against hand-written command
// lines.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "host_deployment.hpp"
#include "middlebox_merge.hpp"
#include "run_directory.hpp"

namespace resbed {
namespace {

HostSpec host_b() {
  HostSpec host;
  host.name = "B";
  host.address = "10.77.0.2";
  host.spawn = "ssh -tt lab-{host} {cmd}";
  host.processes = {"agent-1"};
  return host;
}

ChildSpec local_agent() {
  return {"agent-1", "/work/build/bin/resbed-agent", {"--id", "1", "--out", "/runs/it's here"}, "/runs/logs/agent-1.log"};
}

TEST(RemoteChild, RunsTheSpawnTemplateWithTheQuotedCommandLine) {
  const ChildSpec remote = remote_child(host_b(), local_agent());
  EXPECT_EQ(remote.name, "agent-1");  // named and logged like the local process
  EXPECT_EQ(remote.log_path, "/runs/logs/agent-1.log");
  EXPECT_EQ(remote.executable, "/bin/sh");
  ASSERT_EQ(remote.args.size(), 2u);
  EXPECT_EQ(remote.args[0], "-c");
  EXPECT_EQ(remote.args[1], "exec ssh -tt lab-B /work/build/bin/resbed-agent --id 1 --out '/runs/it'\\''s here'");
}

TEST(RemoteChild, TakesTheExecutableFromTheHostsBinDir) {
  HostSpec host = host_b();
  host.bin_dir = "/opt/resbed/bin";
  const ChildSpec remote = remote_child(host, local_agent());
  ASSERT_EQ(remote.args.size(), 2u);
  EXPECT_EQ(remote.args[1], "exec ssh -tt lab-B /opt/resbed/bin/resbed-agent --id 1 --out '/runs/it'\\''s here'");
}

std::string read_all(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(HostOutputs, TheScenarioGoesOutTheOutputsComeBackAndNothingStale) {
  // A "host" that is this machine: spawn runs the command as it is, copy is
  // cp. The folders' names hold a space and a quote: every path reaches the
  // shell quoted ({cmd}, {remote}, {local}).
  namespace fs = std::filesystem;
  const fs::path root = fs::temp_directory_path() / ("resbed host's outputs-" + std::to_string(::getpid()));
  fs::remove_all(root);
  const fs::path remote = root / "remote", local = root / "run";
  fs::create_directories(remote / "stats");
  fs::create_directories(local);
  std::ofstream(remote / ".resbed-run") << "";  // the marker an earlier run left (run_directory.hpp)
  std::ofstream(remote / "stats" / "agent-9.json") << "{\"steps_completed\": 600001}";  // an earlier run's
  HostSpec host = host_b();
  host.spawn = "{cmd}";
  host.copy = "cp -r {remote}/. {local}";
  host.out_dir = remote.string();
  push_scenario(host, "name: pushed\n");
  EXPECT_EQ(read_all(remote / "scenario.yaml"), "name: pushed\n");
  EXPECT_FALSE(fs::exists(remote / "stats" / "agent-9.json"));
  for (const char* sub : {"logs", "traces", "stats"}) EXPECT_TRUE(fs::is_directory(remote / sub)) << sub;
  std::ofstream(remote / "stats" / "agent-1.json") << "{}";
  EXPECT_EQ(collect_outputs(host, local.string()), "");
  EXPECT_TRUE(fs::exists(local / "stats" / "agent-1.json"));
  // A copy that fails is reported, naming the host.
  host.copy = "false {remote} {local}";
  EXPECT_NE(collect_outputs(host, local.string()).find("B"), std::string::npos);
  fs::remove_all(root);
}

TEST(HostOutputs, AnOutDirThatIsNoRunDirectoryIsRefusedAndLeftAlone) {
  namespace fs = std::filesystem;
  const fs::path root = fs::temp_directory_path() / ("resbed-host-refusal-" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root / "data" / "stats");
  std::ofstream(root / "data" / "stats" / "measured.json") << "{}";  // somebody's, not a run's
  HostSpec host = host_b();
  host.spawn = "{cmd}";
  host.copy = "cp -r {remote}/. {local}";
  host.out_dir = (root / "data").string();
  try {
    push_scenario(host, "name: pushed\n");
    ADD_FAILURE() << "a directory that is no run directory was accepted";
  } catch (const DirectoryRefused& e) {
    EXPECT_NE(std::string(e.what()).find("hosts.B.out_dir: host B refused"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::exists(root / "data" / "stats" / "measured.json"));
  EXPECT_FALSE(fs::exists(root / "data" / "scenario.yaml"));
  host.out_dir = "/";
  EXPECT_THROW(push_scenario(host, "name: pushed\n"), DirectoryRefused);
  fs::remove_all(root);
}


namespace {
std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}
void write_text(const std::filesystem::path& path, const std::string& text) { std::ofstream(path) << text; }
}  // namespace

TEST(MiddleboxMerge, InterleavesThePartsInCanonicalOrderAndSumsTheCounters) {
  namespace fs = std::filesystem;
  const fs::path root = fs::temp_directory_path() / ("resbed-middlebox-merge-" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root / "traces");
  fs::create_directories(root / "stats");
  // Step 0: middlebox 1 owns sensor 2 (two attacks acted: two rows of one
  // sample), middlebox 2 sensor 1; step 1: agent samples of both.
  write_text(root / "traces/attack_log.part-1.csv",
             "step,action,order\n"
             "0,drop,0 0 2 0 0 0 0\n0,alter,0 0 2 0 0 0 0\n0,m1-agent,0 1 0 1 2 0 0\n1,m1,1 1 0 3 2 0 0\n");
  write_text(root / "traces/attack_log.part-2.csv",
             "step,action,order\n0,sensor1,0 0 1 0 0 0 0\n0,m2-agent,0 1 0 2 1 0 0\n1,m2-act,1 1 1 0 1 0 0\n");
  write_text(root / "traces/transmissions.part-1.csv", "step,outcome,order\n");
  write_text(root / "stats/attacker.part-1.json",
             R"({"steps_completed": 5, "links": [{"from": "plant", "to": "agent-1", "sent": 0, "dropped": 0}, {"from": "plant", "to": "agent-2", "sent": 5, "dropped": 1}], "attacks": [{"name": "a", "dropped": 1, "active_windows": [[0.0, 1.0]]}]})");
  write_text(root / "stats/attacker.part-2.json",
             R"({"steps_completed": 4, "links": [{"from": "plant", "to": "agent-1", "sent": 5, "dropped": 2}, {"from": "plant", "to": "agent-2", "sent": 0, "dropped": 0}], "attacks": [{"name": "a", "dropped": 2, "active_windows": [[0.0, 1.0]]}]})");
  ASSERT_EQ(merge_middlebox_outputs(root.string(), 2), "");
  EXPECT_EQ(read_text(root / "traces/attack_log.csv"),
            "step,action\n0,sensor1\n0,drop\n0,alter\n0,m1-agent\n0,m2-agent\n1,m1\n1,m2-act\n");
  EXPECT_EQ(read_text(root / "traces/transmissions.csv"), "step,outcome\n");
  EXPECT_FALSE(fs::exists(root / "traces/attack_log.part-1.csv"));
  const std::string stats = read_text(root / "stats/attacker.json");
  for (const char* want : {"\"steps_completed\": 4", "\"sent\": 5", "\"dropped\": 3"})
    EXPECT_NE(stats.find(want), std::string::npos) << want << " in " << stats;
  EXPECT_EQ(stats.find("\"sent\": 10"), std::string::npos) << stats;  // per link, not over links
  fs::remove_all(root);
}

TEST(MiddleboxMerge, OneMiddleboxHasNothingToMerge) {
  EXPECT_EQ(merge_middlebox_outputs("/nonexistent-resbed-dir", 1), "");
}

}  // namespace
}  // namespace resbed
