// The launcher's placement of processes on hosts (host_deployment.hpp): the
// child it supervises for a remote process, against hand-written command
// lines.
#include <gtest/gtest.h>

#include "host_deployment.hpp"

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
  EXPECT_EQ(remote.args[1],
            "exec ssh -tt lab-B '/work/build/bin/resbed-agent' '--id' '1' '--out' '/runs/it'\\''s here'");
}

TEST(RemoteChild, TakesTheExecutableFromTheHostsBinDir) {
  HostSpec host = host_b();
  host.bin_dir = "/opt/resbed/bin";
  const ChildSpec remote = remote_child(host, local_agent());
  ASSERT_EQ(remote.args.size(), 2u);
  EXPECT_EQ(remote.args[1], "exec ssh -tt lab-B '/opt/resbed/bin/resbed-agent' '--id' '1' '--out' '/runs/it'\\''s here'");
}

}  // namespace
}  // namespace resbed
