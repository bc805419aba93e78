// Failure modes of the generic parts (issue 15, docs/failure-modes.md):
// checked output files (a full disk is never silent), atomic files, traces
// cut back to whole completed steps, signal names, and discovery that ends
// at once when the node's inbox is closed.
#include <gtest/gtest.h>

#include <limits>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "inproc/inproc_transport.hpp"
#include "resbed/csv_trace.hpp"
#include "resbed/lockstep.hpp"
#include "resbed/output_file.hpp"
#include "resbed/signals.hpp"

namespace resbed {
namespace {

namespace fs = std::filesystem;

std::string temp_folder() {
  std::string pattern = (fs::temp_directory_path() / "resbed_failure_XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr) ADD_FAILURE() << "mkdtemp failed";
  return pattern;
}

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_raw(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

/// The message of the OutputError `f` throws ("" if it throws none).
template <class F>
std::string output_error(F&& f) {
  try {
    f();
  } catch (const OutputError& e) {
    return e.what();
  }
  return "";
}

// /dev/full fails every write with ENOSPC: the full disk of issue 15.1.
TEST(CheckedOutput, TraceRowOnAFullDiskThrowsNamingTheFileAndTheOsError) {
  EXPECT_EQ(output_error([] { CsvTrace trace("/dev/full", {"step", "t", "x"}); }),
            "/dev/full: write failed: No space left on device");
}

TEST(CheckedOutput, WriteFileOnAFullDiskThrows) {
  EXPECT_EQ(output_error([] { write_file("/dev/full", "{}\n"); }), "/dev/full: write failed: No space left on device");
  EXPECT_EQ(output_error([] { write_file("/nonexistent-dir/x.json", "{}"); }),
            "/nonexistent-dir/x.json: cannot create: No such file or directory");
}

TEST(CheckedOutput, TraceRowsAreWrittenWholeAndAtOnce) {
  const std::string dir = temp_folder();
  const std::string path = dir + "/t.csv";
  {
    CsvTrace trace(path, {"step", "t", "x"});
    trace.row(0, 0.0, Eigen::VectorXd::Constant(1, 0.5));
    // Visible before the trace is closed (no stdio buffer): a killed process keeps it.
    EXPECT_EQ(read(path), "step,t,x\n0,0,0.5\n");
    trace.row(1, 0.1, Eigen::VectorXd::Constant(1, -2.0));
  }
  EXPECT_EQ(read(path), "step,t,x\n0,0,0.5\n1,0.10000000000000001,-2\n");
  fs::remove_all(dir);
}

// A process stages its rows before it changes the values and commits them
// after its frame is out: nothing reaches the file before the committed rows
// are written (write_committed(), before a Progress report), the rows come
// out in staging order and formatted as row() formats them, rows never
// committed (a step that did not complete) are dropped, and committed rows
// still in memory go out when the trace is closed.
TEST(CheckedOutput, StagedRowsReachTheFileOnlyOnceCommittedAndWrittenInOrder) {
  const std::string dir = temp_folder();
  const std::string path = dir + "/t.csv";
  {
    CsvTrace trace(path, {"step", "t", "x"});
    Eigen::VectorXd x = Eigen::VectorXd::Constant(1, 0.5);
    trace.stage(7, 0.007, x);
    x[0] = -1e-300;  // the row holds the staged value, not the vector
    trace.stage({"8", "a b", "c"});
    trace.write_committed();  // nothing committed yet: nothing written
    EXPECT_EQ(read(path), "step,t,x\n");
    trace.commit();
    EXPECT_EQ(read(path), "step,t,x\n");  // committed, kept in memory
    trace.stage(9, 0.009, x);
    trace.commit();
    trace.write_committed();
    EXPECT_EQ(read(path), "step,t,x\n7,0.0070000000000000001,0.5\n8,a b,c\n9,0.0089999999999999993,-1e-300\n");
    trace.commit();  // nothing staged: nothing written
    trace.write_committed();
    trace.stage(10, 0.01, x);
    trace.commit();
    trace.stage(11, 0.011, x);  // never committed: dropped
  }
  EXPECT_EQ(read(path),
            "step,t,x\n7,0.0070000000000000001,0.5\n8,a b,c\n9,0.0089999999999999993,-1e-300\n10,0.01,-1e-300\n");
  fs::remove_all(dir);
}

// Committed rows do not pile up: once kWriteBatchBytes are committed they
// are written at once, whole rows only, in order.
TEST(CheckedOutput, CommittedRowsAreWrittenOnceABatchIsFull) {
  const std::string dir = temp_folder();
  const std::string path = dir + "/t.csv";
  CsvTrace trace(path, {"step", "t", "x"});
  const std::string header = "step,t,x\n";
  std::string expected = header;
  uint32_t k = 0;
  while (expected.size() - header.size() < CsvTrace::kWriteBatchBytes) {
    EXPECT_EQ(read(path), header) << "written before a batch was full, at step " << k;
    trace.stage(k, 0.25, Eigen::VectorXd::Constant(3, 1.0 / 3.0));
    expected += std::to_string(k) + ",0.25,0.33333333333333331,0.33333333333333331,0.33333333333333331\n";
    trace.commit();
    ++k;
  }
  EXPECT_EQ(read(path), expected);
  fs::remove_all(dir);
}

// Cells formatted without strings of their own are the cells the string
// path gives: CellText::integer is std::to_string, CellText::real is
// format_double (%.17g), whatever the value.
TEST(CheckedOutput, StagedCellsAreFormattedAsTheStringCells) {
  const std::string dir = temp_folder();
  const std::string a = dir + "/a.csv", b = dir + "/b.csv";
  {
    CsvTrace strings(a, {"step", "t", "who", "channel"}), cells(b, {"step", "t", "who", "channel"});
    const std::vector<double> times{0.0, 0.001, 1e-300, -2.5e17, 1.0 / 3.0, std::numeric_limits<double>::max()};
    const std::vector<int64_t> steps{0, 7, -1, 4294967295LL, -9223372036854775807LL};
    for (double t : times) {
      for (int64_t k : steps) {
        strings.stage({std::to_string(k), format_double(t), "agent-3", std::to_string(-k)});
        cells.stage_cells({CellText::integer(k).view(), CellText::real(t).view(), "agent-3", CellText::integer(-k).view()});
      }
    }
    strings.commit();
    cells.commit();
  }
  EXPECT_EQ(read(a), read(b));
  EXPECT_NE(read(a).find("\n7,0.001,agent-3,-7\n"), std::string::npos);
  fs::remove_all(dir);
}

TEST(AtomicOutput, ReplacesTheFileWholeAndLeavesNoTemporary) {
  const std::string dir = temp_folder();
  const std::string path = dir + "/summary.json";
  write_raw(path, "old");
  reserve_file(path, 4096);
  struct stat st {};
  ASSERT_EQ(::stat((path + ".tmp").c_str(), &st), 0);
  EXPECT_GE(st.st_size, 4096);  // the reservation (tmpfs and ext4 support fallocate)
  write_file_atomically(path, "{\"success\": true}\n");
  EXPECT_EQ(read(path), "{\"success\": true}\n");  // cut to size: nothing of the reservation left
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  // A failed rename (the target is a non-empty folder) leaves no temporary file.
  fs::create_directory(dir + "/busy");
  write_raw(dir + "/busy/x", "x");
  const std::string error = output_error([&] { write_file_atomically(dir + "/busy", "x"); });
  EXPECT_EQ(error.rfind(dir + "/busy: rename failed: ", 0), 0u) << error;
  EXPECT_FALSE(fs::exists(dir + "/busy.tmp"));
  fs::remove_all(dir);
}

TEST(TraceCut, RemovesRowsOfUnfinishedStepsAndARowCutShort) {
  const std::string dir = temp_folder();
  const std::string path = dir + "/t.csv";
  // Step 3 did not complete; its row and a piece of a row (a full disk) go.
  write_raw(path, "step,t,x\n0,0,1\n1,0.1,2\n2,0.2,3\n3,0.3,4\n3,0.3,5\n4,0.");
  cut_trace_to_steps(path, 3);
  EXPECT_EQ(read(path), "step,t,x\n0,0,1\n1,0.1,2\n2,0.2,3\n");
  // Nothing to cut: untouched.
  cut_trace_to_steps(path, 3);
  EXPECT_EQ(read(path), "step,t,x\n0,0,1\n1,0.1,2\n2,0.2,3\n");
  // Sparse recording (every 2nd step): the rows of completed steps stay.
  write_raw(path, "step,t,x\n0,0,1\n2,0.2,3\n4,0.4,5\n");
  cut_trace_to_steps(path, 4);
  EXPECT_EQ(read(path), "step,t,x\n0,0,1\n2,0.2,3\n");
  // No step completed: the header alone.
  write_raw(path, "step,t,x\n0,0,1\n");
  cut_trace_to_steps(path, 0);
  EXPECT_EQ(read(path), "step,t,x\n");
  // A header cut short is left alone (not a trace of ours to judge).
  write_raw(path, "step,t");
  cut_trace_to_steps(path, 0);
  EXPECT_EQ(read(path), "step,t");
  // A file whose rows do not start with a step is left alone.
  write_raw(path, "a,b\nx,1\n");
  cut_trace_to_steps(path, 0);
  EXPECT_EQ(read(path), "a,b\nx,1\n");
  // Longer than one read-back chunk (64 KiB): rows of step 5000 and after go.
  {
    std::ofstream out(path, std::ios::binary);
    out << "step,t,x\n";
    for (int k = 0; k < 6000; ++k) out << k << ",0.5,1234567890.0123456789\n";
  }
  cut_trace_to_steps(path, 5000);
  const std::string kept = read(path);
  EXPECT_EQ(kept.size(), std::string("step,t,x\n").size() + [] {
              std::size_t n = 0;
              for (int k = 0; k < 5000; ++k) n += std::to_string(k).size() + std::string(",0.5,1234567890.0123456789\n").size();
              return n;
            }());
  EXPECT_EQ(kept.substr(kept.size() - 31), "4999,0.5,1234567890.0123456789\n");
  EXPECT_EQ(output_error([&] { cut_trace_to_steps(dir + "/missing.csv", 1); }),
            dir + "/missing.csv: open failed: No such file or directory");
  fs::remove_all(dir);
}

TEST(Signals, NamesAreTheUsualAbbreviations) {
  EXPECT_EQ(signal_name(SIGINT), "SIGINT");
  EXPECT_EQ(signal_name(SIGKILL), "SIGKILL");
  EXPECT_EQ(signal_name(SIGTERM), "SIGTERM");
  EXPECT_EQ(signal_name(1000), "signal 1000");
}

// Issue 15.4: a closed inbox (a signal, or the launcher seeing a child die)
// ends discovery within its 100 ms slice, not after the whole timeout.
TEST(Discovery, AClosedInboxEndsTheWaitAtOnce) {
  InprocBus bus;
  InprocTransport coordinator(bus, "coordinator");
  const auto start = std::chrono::steady_clock::now();
  std::thread closer([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    coordinator.inbox().close();
  });
  // Nobody else joins: without the close this waits 30 s.
  EXPECT_THROW(join_run(coordinator, Role::kCoordinator, 0, 2, std::chrono::seconds(30)), StopRequested);
  closer.join();
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(took, 2.0);
  EXPECT_GE(took, 0.2);
}

TEST(Discovery, ATimeoutNamesTheWholeWait) {
  InprocBus bus;
  InprocTransport coordinator(bus, "coordinator");
  try {
    join_run(coordinator, Role::kCoordinator, 0, 2, std::chrono::milliseconds(350));
    FAIL() << "no timeout";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("timed out after 350 ms"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace resbed
