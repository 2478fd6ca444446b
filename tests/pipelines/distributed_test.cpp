// A run spread over three MPI ranks on this machine (mpirun --oversubscribe, loopback), on the
// tiny synthetic survey with the CI pipeline: its tiles are the tiles of one process byte for byte,
// a job killed mid-run resumes on rerun with the same tiles, and an interrupt of one rank stops
// every rank with the run recorded by rank 0 (docs/distributed.md). Then two ranks on two "hosts"
// (network namespaces joined by a veth pair) that talk over TCP only, as on a cluster.

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/pipelines/fault_harness.h"

namespace utx::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;

const fs::path kPipeline = fs::path(UTEXGEN_SOURCE_DIR) / "pipelines" / "ci.json";
constexpr int kRanks = 3;

class Distributed : public ::testing::Test {
 protected:
  static fs::path root() { return fs::temp_directory_path() / ("utexgen_distributed_" + std::to_string(::getpid())); }
  static fs::path scene() { return root() / "scene"; }
  static fs::path reference() { return root() / "reference"; }

  static void SetUpTestSuite() {
    fs::remove_all(root());
    fs::create_directories(root());
    const Outcome synth = run_utexgen({{"synth", "--preset", "tiny", "--seed", "5", "--out", scene().string()}, root() / "synth.log"});
    ASSERT_EQ(synth.exit_code, 0) << synth.log;
    Spawn one;
    one.args = run_args(reference());
    one.log = root() / "reference.log";
    const Outcome ref = run_utexgen(one);
    ASSERT_EQ(ref.exit_code, 0) << ref.log;
  }
  static void TearDownTestSuite() { fs::remove_all(root()); }

  static std::vector<std::string> run_args(const fs::path& out) {
    // One tile in flight per rank, so that the four tiles spread over the ranks.
    return {"run", kPipeline.string(), "--scene", scene().string(), "--out", out.string(),
            "--set", "scene_index.resolution=256", "--tiles-in-flight", "1", "--progress", "json"};
  }

  // `mpirun -np 3 utexgen run ...` into `out`. The kill escalation is stretched so that an
  // interrupt is answered by the ranks themselves, not by mpirun's SIGKILL (docs/distributed.md).
  // Shared-memory messages are copied twice instead of read across processes, which containers
  // without ptrace rights refuse.
  static Spawn mpi_run(const fs::path& out) {
    Spawn s;
    s.program = UTEXGEN_MPIEXEC;
    s.args = {"--allow-run-as-root", "--oversubscribe", "--mca", "odls_base_sigkill_timeout", "3",
              "--mca", "btl_vader_single_copy_mechanism", "none",
              "-np", std::to_string(kRanks), utexgen_binary().string()};
    for (const auto& a : run_args(out)) s.args.push_back(a);
    s.log = out.string() + ".log";
    return s;
  }

  // The tiles' files, byte for byte, except the timings in faces.json's "stats".
  static std::map<std::string, std::string> tiles_of(const fs::path& out) { return read_tree(out / "tiles"); }

  // The process of rank `rank` of the job writing into `out`, found by its command line and its
  // launcher's environment; 0 when there is none.
  static pid_t rank_process(int rank, const fs::path& out) {
    for (const auto& entry : fs::directory_iterator("/proc")) {
      const std::string name = entry.path().filename().string();
      if (name.find_first_not_of("0123456789") != std::string::npos) continue;
      const std::string cmdline = read_text(entry.path() / "cmdline");
      if (cmdline.rfind(utexgen_binary().string(), 0) != 0 || cmdline.find(out.string()) == std::string::npos) continue;
      const std::string environ = read_text(entry.path() / "environ");
      if (environ.find(std::string("OMPI_COMM_WORLD_RANK=") + std::to_string(rank) + '\0') != std::string::npos)
        return static_cast<pid_t>(std::stol(name));
    }
    return 0;
  }
};

TEST_F(Distributed, ThreeRanksWriteTheTilesOfOneProcessByteForByte) {
  const fs::path out = root() / "three";
  const Outcome r = run_utexgen(mpi_run(out));
  ASSERT_EQ(r.exit_code, 0) << r.log;
  EXPECT_TRUE(tiles_of(out) == tiles_of(reference())) << "tiles differ from the single-process run";
  EXPECT_EQ(leftovers(out), std::vector<std::string>{});
  const json run = json::parse(read_text(out / "run.json"));
  EXPECT_EQ(run["ranks"], kRanks);
  EXPECT_TRUE(run["ok"].get<bool>()) << run.dump(1);
  for (const auto& tile : run["tiles"]) {
    EXPECT_EQ(tile["status"], "done") << tile.dump();
    EXPECT_GE(tile["rank"].get<int>(), 0);
    EXPECT_LT(tile["rank"].get<int>(), kRanks);
  }
  // The depth maps were rendered in batches handed to the ranks, and assembled into the same set.
  EXPECT_EQ(read_tree(out / "global" / "depth").count("manifest.json"), 1u);
  for (const auto& [name, content] : read_tree(reference() / "global" / "depth"))
    if (name != "manifest.json") EXPECT_TRUE(fs::exists(out / "global" / "depth" / name)) << name;
  // Rank 0 alone wrote the run's record, report and tileset.
  EXPECT_TRUE(fs::exists(out / "report" / "index.html"));
  EXPECT_TRUE(fs::exists(out / "3dtiles" / "tileset.json"));

  // A second distributed run finds every tile unchanged.
  const Outcome again = run_utexgen(mpi_run(out));
  EXPECT_EQ(again.exit_code, 0) << again.log;
  EXPECT_THAT(again.log, HasSubstr("tile(s) skipped: unchanged since the last run"));
}

TEST_F(Distributed, JobKilledMidRunResumesOnRerunWithTheSameTiles) {
  const fs::path out = root() / "killed";
  Spawn s = mpi_run(out);
  bool killed = false;
  // kill -9 of rank 0 once a tile is done, as when its machine goes down: mpirun ends the job.
  s.on_stdout_line = [&](const std::string& line) {
    const json e = json::parse(line, nullptr, false);
    if (!killed && !e.is_discarded() && e.value("event", "") == "tile_finished") {
      const pid_t rank0 = rank_process(0, out);
      if (rank0 > 0) killed = ::kill(rank0, SIGKILL) == 0;
    }
    return false;
  };
  const Outcome first = run_utexgen(s);
  ASSERT_TRUE(killed) << "no tile finished before the end\n" << first.log;
  EXPECT_NE(first.exit_code, 0) << first.log;

  const Outcome again = run_utexgen(mpi_run(out));
  ASSERT_EQ(again.exit_code, 0) << again.log;
  EXPECT_THAT(again.log, HasSubstr("took over the lock of a run that is no longer running"));
  EXPECT_TRUE(tiles_of(out) == tiles_of(reference())) << "tiles differ from the undisturbed run";
  EXPECT_EQ(leftovers(out), std::vector<std::string>{});
  const json run = json::parse(read_text(out / "run.json"));
  EXPECT_TRUE(run["ok"].get<bool>()) << run.dump(1);
}

TEST_F(Distributed, InterruptOfOneRankStopsEveryRankAndRankZeroRecordsTheRun) {
  const fs::path out = root() / "interrupted";
  Spawn s = mpi_run(out);
  bool signalled = false;
  // SIGTERM to rank 1 alone, as a scheduler stopping one node's task, when rank 0 starts a tile.
  s.on_stdout_line = [&](const std::string& line) {
    const json e = json::parse(line, nullptr, false);
    if (!signalled && !e.is_discarded() && e.value("event", "") == "node_started" && e.value("tile", "") != "") {
      const pid_t rank1 = rank_process(1, out);
      if (rank1 > 0) signalled = ::kill(rank1, SIGTERM) == 0;
    }
    return false;
  };
  const Outcome r = run_utexgen(s);
  ASSERT_TRUE(signalled) << r.log;
  EXPECT_EQ(r.exit_code, 130) << r.log;
  ASSERT_TRUE(fs::exists(out / "run.json")) << r.log;
  const json run = json::parse(read_text(out / "run.json"));
  EXPECT_TRUE(run["cancelled"].get<bool>()) << run.dump(1);
  EXPECT_EQ(leftovers(out), std::vector<std::string>{});
  for (const auto& tile : run["tiles"]) {
    if (tile["status"] != "done") {
      EXPECT_FALSE(fs::exists(out / "tiles" / tile["tile"].get<std::string>() / ".utexgen-key"));
    }
  }

  const Outcome again = run_utexgen(mpi_run(out));
  ASSERT_EQ(again.exit_code, 0) << again.log;
  EXPECT_TRUE(tiles_of(out) == tiles_of(reference())) << "tiles differ from the undisturbed run";
}

// Two network namespaces joined by a veth pair, each a host with its own address: Open MPI starts
// the second rank through an rsh agent that enters the other namespace, and its ranks reach each
// other over TCP alone (no shared memory transport). Both see this machine's files, as the nodes
// of a cluster see a shared file system. Removed with the object.
class TwoHosts {
 public:
  explicit TwoHosts(const fs::path& dir) : dir_(dir) {
    const std::string id = std::to_string(::getpid() % 1000000);
    ns_ = {"utx" + id + "a", "utx" + id + "b"};
    const std::string a = ns_[0], b = ns_[1];
    ready_ = shell("ip netns add " + a + " && ip netns add " + b + " && ip link add " + a + " type veth peer name " + b +
                   " && ip link set " + a + " netns " + a + " && ip link set " + b + " netns " + b +
                   " && ip -n " + a + " addr add " + address(0) + "/24 dev " + a + " && ip -n " + b + " addr add " +
                   address(1) + "/24 dev " + b + " && ip -n " + a + " link set lo up && ip -n " + b +
                   " link set lo up && ip -n " + a + " link set " + a + " up && ip -n " + b + " link set " + b + " up");
    std::ofstream agent(agent_path());
    agent << "#!/bin/sh\n# Open MPI's rsh agent: $1 is the host, the rest its command line.\nhost=\"$1\"; shift\n"
          << "case \"$host\" in\n  " << address(0) << ") ns=" << a << " ;;\n  " << address(1) << ") ns=" << b
          << " ;;\n  *) echo \"agent: unknown host $host\" >&2; exit 1 ;;\nesac\nexec ip netns exec \"$ns\" /bin/sh -c \"$*\"\n";
    agent.close();
    fs::permissions(agent_path(), fs::perms::owner_all);
    std::ofstream(dir_ / "hosts") << address(0) << " slots=1\n" << address(1) << " slots=1\n";
  }
  ~TwoHosts() {
    for (const auto& ns : ns_) shell("ip netns del " + ns + " 2>/dev/null");
  }
  TwoHosts(const TwoHosts&) = delete;
  TwoHosts& operator=(const TwoHosts&) = delete;

  bool ready() const { return ready_; }
  static std::string address(int host) { return "10.213.0." + std::to_string(host + 1); }

  // mpirun, itself in the first host's namespace, with a rank on each host and TCP only.
  Spawn mpirun(const std::vector<std::string>& utexgen_args, const fs::path& log) const {
    Spawn s;
    s.program = "/usr/sbin/ip";
    if (!fs::exists(s.program)) s.program = "/sbin/ip";
    s.args = {"netns", "exec", ns_[0], UTEXGEN_MPIEXEC, "--allow-run-as-root", "-np", "2",
              "--hostfile", (dir_ / "hosts").string(), "--mca", "plm_rsh_agent", agent_path().string(),
              "--mca", "btl", "tcp,self", "--mca", "btl_tcp_if_include", "10.213.0.0/24",
              "--mca", "oob_tcp_if_include", "10.213.0.0/24", "-x", "PATH", utexgen_binary().string()};
    for (const auto& a : utexgen_args) s.args.push_back(a);
    s.log = log;
    return s;
  }

 private:
  static bool shell(const std::string& command) { return std::system(command.c_str()) == 0; }
  fs::path agent_path() const { return dir_ / "rsh_agent.sh"; }

  fs::path dir_;
  std::vector<std::string> ns_;
  bool ready_ = false;
};

TEST_F(Distributed, TwoHostsTalkingOnlyOverTcpWriteTheTilesOfOneProcessByteForByte) {
  if (::geteuid() != 0) GTEST_SKIP() << "network namespaces need root";
  const TwoHosts hosts(root());
  if (!hosts.ready()) GTEST_SKIP() << "network namespaces cannot be made here (no CAP_SYS_ADMIN, or no iproute2)";
  const fs::path out = root() / "two_hosts";
  const Outcome r = run_utexgen(hosts.mpirun(run_args(out), root() / "two_hosts.log"));
  ASSERT_EQ(r.exit_code, 0) << r.log;
  EXPECT_TRUE(tiles_of(out) == tiles_of(reference())) << "tiles differ from the single-process run";
  const json run = json::parse(read_text(out / "run.json"));
  EXPECT_EQ(run["ranks"], 2);
  EXPECT_TRUE(run["ok"].get<bool>()) << run.dump(1);
  std::set<int> ranks;
  for (const auto& tile : run["tiles"]) ranks.insert(tile["rank"].get<int>());
  EXPECT_EQ(ranks, (std::set<int>{0, 1})) << "both hosts ran tiles";
}

}  // namespace
}  // namespace utx::test
