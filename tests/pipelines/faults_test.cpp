// Faults a long run meets, on the tiny synthetic survey with the CI pipeline: bad tile ids, output
// folders that cannot be written, file-size limits at each kind of write (a full disk fails the
// same way), damaged caches, a second run on the same folder, kill -9 at several points, broken
// meshes, out-of-range options. Every one must end in a message naming the file and the cause,
// exit 1 or 2 (never an abort), leave outputs complete or absent, and let the next run finish
// with tiles byte-identical to an undisturbed run. docs/errors.md lists the same messages.

#include <algorithm>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>

#include <csignal>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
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
using ::testing::Not;

const fs::path kPipeline = fs::path(UTEXGEN_SOURCE_DIR) / "pipelines" / "ci.json";

class Faults : public ::testing::Test {
 protected:
  static fs::path root() { return fs::temp_directory_path() / ("utexgen_faults_" + std::to_string(::getpid())); }
  static fs::path scene() { return root() / "scene"; }
  static fs::path reference() { return root() / "reference"; }

  static void SetUpTestSuite() {
    fs::remove_all(root());
    fs::create_directories(root());
    // Readable by the unprivileged user some tests run as.
    fs::permissions(root(), fs::perms::all, fs::perm_options::add);
    const Outcome synth = run_utexgen({{"synth", "--preset", "tiny", "--seed", "3", "--out", scene().string()}, root() / "synth.log"});
    ASSERT_EQ(synth.exit_code, 0) << synth.log;
    const Outcome ref = run_utexgen({run_args(reference()), root() / "reference.log"});
    ASSERT_EQ(ref.exit_code, 0) << ref.log;
  }
  static void TearDownTestSuite() { fs::remove_all(root()); }

  static std::vector<std::string> run_args(const fs::path& out, std::vector<std::string> extra = {}) {
    // A coarser scene index than the CI pipeline's keeps each run short (its 18 MB index is most
    // of a tiny run); every write kind is still there.
    std::vector<std::string> a = {"run", kPipeline.string(), "--scene", scene().string(), "--out", out.string(),
                                  "--set", "scene_index.resolution=256", "--progress", "none"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  // A run into `out`; the log is kept beside it.
  static Outcome run(const fs::path& out, std::vector<std::string> extra = {}, Spawn spawn = {}) {
    spawn.args = run_args(out, std::move(extra));
    spawn.log = out.string() + ".log";
    return run_utexgen(spawn);
  }
  // The tiles' files, byte for byte (timings are in run.json and the records, not in the tiles).
  static std::map<std::string, std::string> tiles_of(const fs::path& out) { return read_tree(out / "tiles"); }
  static std::vector<std::string> tile_ids() {
    std::vector<std::string> ids;
    const json run = json::parse(read_text(reference() / "run.json"));
    for (const auto& t : run["tiles"]) ids.push_back(t["tile"]);
    return ids;
  }
  static fs::path fresh(const std::string& name) {
    const fs::path out = root() / name;
    fs::remove_all(out);
    return out;
  }
  // A copy of the scene whose tiles.json is edited by `edit`.
  static fs::path scene_copy(const std::string& name, const std::function<void(json&)>& edit) {
    const fs::path copy = root() / name;
    fs::remove_all(copy);
    fs::copy(scene(), copy, fs::copy_options::recursive);
    json tiles = json::parse(read_text(copy / "tiles.json"));
    edit(tiles);
    write_text(copy / "tiles.json", tiles.dump(1));
    return copy;
  }
  // The next run after a fault: succeeds, removes what the fault left, and its tiles are the
  // undisturbed run's, byte for byte.
  static void expect_clean_recovery(const fs::path& out, const std::string& why) {
    const Outcome again = run(out);
    EXPECT_EQ(again.exit_code, 0) << why << "\n" << again.log;
    EXPECT_EQ(leftovers(out), std::vector<std::string>{}) << why;
    const auto tiles = tiles_of(out), undisturbed = tiles_of(reference());
    EXPECT_TRUE(tiles == undisturbed) << why << ": tiles differ from the undisturbed run" << differing_files(tiles, undisturbed);
  }
};

// --- item 4: tile ids, nothing outside --out -------------------------------------------------

TEST_F(Faults, TileIdThatLeavesTheOutputFolderIsRefusedAtLoad) {
  const fs::path bad = scene_copy("scene_escape", [](json& t) { t["tiles"][0]["id"] = "../../escaped"; });
  const fs::path out = root() / "nest" / "a" / "out";
  fs::remove_all(root() / "nest");
  const Outcome r = run_utexgen({{"run", kPipeline.string(), "--scene", bad.string(), "--out", out.string()}, root() / "escape.log"});
  EXPECT_EQ(r.exit_code, 2) << r.log;
  EXPECT_THAT(r.log, HasSubstr("tiles.json: tiles[0] (tile '../../escaped'): id starts with '.'"));
  EXPECT_THAT(r.log, HasSubstr("nothing was run"));
  EXPECT_FALSE(fs::exists(root() / "nest")) << "a refused run wrote something";
  EXPECT_FALSE(fs::exists(root() / "escaped"));
}

// --- item 3: aborts become messages -------------------------------------------------------------

TEST_F(Faults, OutNamingARegularFileIsAnError) {
  const fs::path file = root() / "a_file";
  write_text(file, "x");
  const Outcome r = run(file);
  EXPECT_EQ(r.exit_code, 2) << r.log;
  EXPECT_THAT(r.log, HasSubstr("'" + file.string() + "' is a file, not a folder"));
  EXPECT_EQ(read_text(file), "x");
}

TEST_F(Faults, OutNamingADanglingSymbolicLinkIsAnError) {
  const fs::path link = root() / "dangling_out";
  fs::remove_all(link);
  fs::create_symlink(root() / "no_such_folder", link);
  const Outcome r = run(link);
  EXPECT_EQ(r.exit_code, 2) << r.log;
  EXPECT_THAT(r.log, HasSubstr("'" + link.string() + "' is a symbolic link to '" + (root() / "no_such_folder").string() +
                               "', which does not exist"));
  EXPECT_THAT(r.log, Not(HasSubstr("File exists")));
  EXPECT_FALSE(fs::exists(root() / "no_such_folder"));
}

TEST_F(Faults, LockFileThatIsAFolderIsNamed) {
  const fs::path out = fresh("lock_is_a_folder");
  fs::create_directories(out / ".utexgen.lock");
  const Outcome r = run(out);
  EXPECT_EQ(r.exit_code, 2) << r.log;
  EXPECT_THAT(r.log, HasSubstr("the lock file '" + (out / ".utexgen.lock").string() + "' is a folder"));
  EXPECT_THAT(r.log, HasSubstr("nothing was run"));
  EXPECT_THAT(r.log, Not(HasSubstr("cannot write in the output folder")));
  EXPECT_FALSE(fs::exists(out / "tiles"));
}

TEST_F(Faults, OutputFolderThatCannotBeWrittenIsAnError) {
  if (!running_as_root() && ::access("/", W_OK) == 0) GTEST_SKIP() << "permissions are not enforced for this user";
  const fs::path locked = root() / "locked";
  fs::create_directories(locked);
  fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read | fs::perms::group_exec |
                              fs::perms::others_read | fs::perms::others_exec);
  Spawn as_user;
  as_user.unprivileged = true;  // root writes anywhere; nobody does not
  Spawn probe = as_user;
  probe.args = {"--version"};
  probe.log = root() / "probe.log";
  if (run_utexgen(probe).exit_code != 0) GTEST_SKIP() << "the unprivileged user cannot run the binary here";
  // The pipeline file and the one it extends, where the unprivileged user can read them.
  const fs::path pipeline = root() / "ci.json";
  fs::copy_file(kPipeline, pipeline, fs::copy_options::overwrite_existing);
  fs::copy_file(kPipeline.parent_path() / "utexgen.json", root() / "utexgen.json", fs::copy_options::overwrite_existing);
  const Outcome inside = run_utexgen({{"run", pipeline.string(), "--scene", scene().string(), "--out", (locked / "out").string()},
                                      root() / "locked_inside.log", std::nullopt, true});
  EXPECT_EQ(inside.exit_code, 1) << inside.log;
  EXPECT_THAT(inside.log, HasSubstr("cannot create the folder '" + (locked / "out").string() + "': Permission denied"));
  EXPECT_FALSE(fs::exists(locked / "out"));
  const Outcome itself = run_utexgen({{"run", pipeline.string(), "--scene", scene().string(), "--out", locked.string()},
                                      root() / "locked_itself.log", std::nullopt, true});
  EXPECT_EQ(itself.exit_code, 1) << itself.log;
  EXPECT_THAT(itself.log, HasSubstr("cannot write in the output folder '" + locked.string() + "': Permission denied"));
  EXPECT_FALSE(fs::exists(locked / ".utexgen.lock"));
  EXPECT_FALSE(fs::exists(locked / "tiles"));
}

TEST_F(Faults, ReadOnlyFileSystemIsAnError) {
  if (!can_mount_tmpfs()) GTEST_SKIP() << "needs root and mount namespaces";
  const fs::path ro = fresh("readonly");
  fs::create_directories(ro);
  Spawn mounted;
  mounted.mount_setup = "mount -t tmpfs -o ro,size=1m tmpfs '" + ro.string() + "'";
  const Outcome r = run(ro / "out", {}, mounted);
  EXPECT_EQ(r.exit_code, 1) << r.log;
  EXPECT_THAT(r.log, HasSubstr("cannot create the folder '" + (ro / "out").string() + "': Read-only file system"));
}

TEST_F(Faults, RunRecordThatCannotBeWrittenIsAnError) {
  const fs::path out = fresh("run_json_blocked");
  fs::create_directories(out / "run.json");  // a folder where run.json goes: the rename fails
  const Outcome r = run(out, {"--no-report"});
  EXPECT_EQ(r.exit_code, 1) << r.log;
  EXPECT_THAT(r.log, HasSubstr("cannot write '" + (out / "run.json").string() + "'"));
  EXPECT_THAT(r.log, HasSubstr("Is a directory"));
  EXPECT_EQ(leftovers(out), std::vector<std::string>{});
}

TEST_F(Faults, NumberTooLargeForADoubleInAPipelineIsAnError) {
  const fs::path pipeline = root() / "huge_number.json";
  std::string text = read_text(kPipeline);
  text.replace(text.find("\"max_page_size\": 2048"), 21, "\"max_page_size\": 1e999");
  write_text(pipeline, text);
  const fs::path out = fresh("huge_number");
  const Outcome r = run_utexgen({{"run", pipeline.string(), "--scene", scene().string(), "--out", out.string()}, root() / "huge.log"});
  EXPECT_EQ(r.exit_code, 2) << r.log;
  EXPECT_THAT(r.log, HasSubstr(pipeline.string() + ": error: invalid JSON: "));
  EXPECT_THAT(r.log, HasSubstr("number overflow parsing '1e999'"));
  EXPECT_FALSE(fs::exists(out));
  const Outcome v = run_utexgen({{"validate", pipeline.string()}, root() / "huge_validate.log"});
  EXPECT_EQ(v.exit_code, 2) << v.log;
  EXPECT_THAT(v.log, HasSubstr("number overflow parsing '1e999'"));
}

// --- items 2, 3, 9: a file-size limit at each kind of write, then a clean rerun -----------------

TEST_F(Faults, FileSizeLimitAtEachKindOfWriteFailsCleanlyAndTheRerunRecovers) {
  // The smallest file of each kind the reference run wrote: a limit one byte below it makes that
  // write (and every larger one) fail with EFBIG, as a full disk fails it with ENOSPC.
  std::map<std::string, std::uintmax_t> smallest;
  for (const auto& e : fs::recursive_directory_iterator(reference())) {
    if (!e.is_regular_file()) continue;
    const std::string name = e.path().filename().string();
    std::string kind = e.path().extension().string();
    if (name == "scene_index.vdb" || name == "run.json" || name == "index.html") kind = name;
    if (e.path().parent_path().filename() == "depth" && kind == ".exr") kind = "depth map";
    const auto size = e.file_size();
    if (size > 1 && (!smallest.count(kind) || size < smallest[kind])) smallest[kind] = size;
  }
  // One folder, each limit in turn (every run resumes what the last one left), then no limit.
  const fs::path out = fresh("fsize");
  for (const std::string kind : {"depth map", "scene_index.vdb", ".png", ".obj", ".glb", "run.json", "index.html"}) {
    ASSERT_TRUE(smallest.count(kind)) << kind;
    Spawn limited;
    limited.file_size_limit = static_cast<long long>(smallest[kind]) - 1;
    const Outcome r = run(out, {}, limited);
    EXPECT_EQ(r.exit_code, 1) << kind << "\n" << r.log;
    EXPECT_THAT(r.log, HasSubstr("File too large")) << kind;
    EXPECT_THAT(r.log, HasSubstr("cannot write '" + out.string())) << kind;
    EXPECT_EQ(leftovers(out), std::vector<std::string>{}) << kind;
    // Whatever is in tiles/ is a finished tile: complete or absent.
    for (const std::string& id : tile_ids())
      if (fs::exists(out / "tiles" / id / (id + ".obj"))) {
        auto files = read_tree(out / "tiles" / id);
        auto expected = read_tree(reference() / "tiles" / id);
        if (!files.count(".utexgen-key")) expected.erase(".utexgen-key");
        EXPECT_TRUE(files == expected) << kind << " " << id << differing_files(files, expected);
      }
  }
  expect_clean_recovery(out, "after every file-size limit");
}

TEST_F(Faults, FullDiskWhileDepthMapsAreWrittenEndsWithAMessage) {
  if (!can_mount_tmpfs()) GTEST_SKIP() << "needs root and mount namespaces";
  const fs::path disk = fresh("full_disk");
  fs::create_directories(disk);
  std::uintmax_t depth_bytes = 0;
  for (const auto& e : fs::directory_iterator(reference() / "global" / "depth")) depth_bytes += e.file_size();
  Spawn small;
  small.mount_setup = "mount -t tmpfs -o size=" + std::to_string(depth_bytes / 2 / 1024) + "k tmpfs '" + disk.string() + "'";
  const Outcome r = run(disk / "out", {}, small);
  EXPECT_EQ(r.exit_code, 1) << r.log;
  EXPECT_THAT(r.log, HasSubstr("No space left on device"));
  EXPECT_THAT(r.log, HasSubstr("global/depth"));
}

TEST_F(Faults, FullDiskDuringTheTilesetPrintsItsErrorBeforeTheRunRecordsOne) {
  // Every tile unchanged, the tileset to rebuild: its first file fails, then run.json does.
  const fs::path out = fresh("tileset_full");
  fs::copy(reference(), out, fs::copy_options::recursive);
  fs::remove_all(out / "3dtiles");
  Spawn limited;
  limited.file_size_limit = 3072;  // above the lock and the mesh check record, below a tileset level and run.json
  const Outcome r = run(out, {"--no-report"}, limited);
  EXPECT_EQ(r.exit_code, 1) << r.log;
  EXPECT_THAT(r.log, HasSubstr("run failed: after-tiles node 'tileset' failed: cannot write '" + (out / "3dtiles").string()));
  EXPECT_THAT(r.log, HasSubstr("utexgen run: cannot write '" + (out / "run.json").string() + "': File too large"));
  EXPECT_LT(r.log.find("node 'tileset' failed"), r.log.find("cannot write '" + (out / "run.json").string()));
  EXPECT_EQ(leftovers(out), std::vector<std::string>{});
}

// --- item 2: a damaged cache is rebuilt with a warning ------------------------------------------

TEST_F(Faults, DamagedSceneIndexAndDepthMapAreRebuiltWithAWarning) {
  const fs::path out = fresh("poisoned");
  fs::copy(reference(), out, fs::copy_options::recursive);
  const fs::path vdb = out / "global" / "scene_index.vdb";
  fs::resize_file(vdb, fs::file_size(vdb) / 2);  // what a short write left before
  fs::path depth_map;
  for (const auto& e : fs::directory_iterator(out / "global" / "depth"))
    if (e.path().extension() == ".exr") depth_map = e.path();
  fs::resize_file(depth_map, fs::file_size(depth_map) - 100);
  const Outcome r = run(out, {"--force"});
  EXPECT_EQ(r.exit_code, 0) << r.log;
  EXPECT_THAT(r.log, HasSubstr("warning: scene_index: " + vdb.string() + " does not match its completion record"));
  EXPECT_THAT(r.log, HasSubstr("rebuilding the scene index"));
  EXPECT_THAT(r.log, HasSubstr("warning: depth_render: " + depth_map.string()));
  EXPECT_THAT(r.log, HasSubstr("rendering the depth maps again"));
  EXPECT_TRUE(tiles_of(out) == tiles_of(reference()));

  // Same size, one byte changed: only the checksum tells.
  std::string bytes = read_text(vdb);
  bytes[bytes.size() / 2] ^= 0x5a;
  write_text(vdb, bytes);
  std::string map_bytes = read_text(depth_map);
  map_bytes[map_bytes.size() / 2] ^= 0x5a;
  write_text(depth_map, map_bytes);
  const Outcome flipped = run(out, {"--force"});
  EXPECT_EQ(flipped.exit_code, 0) << flipped.log;
  EXPECT_THAT(flipped.log, HasSubstr("does not match its completion record"));
  EXPECT_THAT(flipped.log, HasSubstr("warning: depth_render: " + depth_map.string() +
                                     " does not have the checksum its manifest records"));
  // The rebuilt products verify: the next run reuses them without a word.
  const Outcome reused = run(out, {"--force", "--no-report"});
  EXPECT_EQ(reused.exit_code, 0) << reused.log;
  EXPECT_THAT(reused.log, Not(HasSubstr("warning")));
  EXPECT_TRUE(tiles_of(out) == tiles_of(reference()));
}

// A finished tile is skipped on a rerun only while its files are those its record lists: a
// deleted OBJ, a truncated page or an edited sidecar makes that tile run again, the others not.
TEST_F(Faults, DamagedTileResultsAreRepairedOnRerunWithoutForce) {
  const fs::path out = fresh("damaged_tiles");
  fs::copy(reference(), out, fs::copy_options::recursive);
  const std::vector<std::string> ids = tile_ids();
  ASSERT_GE(ids.size(), 3u);
  const fs::path obj = out / "tiles" / ids[0] / (ids[0] + ".obj");
  fs::path page;
  for (const auto& e : fs::directory_iterator(out / "tiles" / ids[1]))
    if (e.path().extension() == ".png") page = e.path();
  ASSERT_FALSE(page.empty());
  const fs::path sidecar = out / "tiles" / ids[2] / (ids[2] + ".faces.json");
  fs::remove(obj);
  fs::resize_file(page, fs::file_size(page) / 2);
  std::string edited = read_text(sidecar);
  edited[edited.size() / 2] = edited[edited.size() / 2] == '1' ? '2' : '1';
  write_text(sidecar, edited);

  const Outcome r = run(out, {"--no-report"});
  EXPECT_EQ(r.exit_code, 0) << r.log;
  EXPECT_THAT(r.log, HasSubstr("warning: tile '" + ids[0] + "': " + obj.string() + " is missing; the tile runs again"));
  EXPECT_THAT(r.log, HasSubstr("warning: tile '" + ids[1] + "': " + page.string() + " is "));
  EXPECT_THAT(r.log, HasSubstr("warning: tile '" + ids[2] + "': " + sidecar.string() + " is not the file written"));
  if (ids.size() > 3) EXPECT_THAT(r.log, HasSubstr(std::to_string(ids.size() - 3) + " tile(s) skipped"));
  const auto tiles = tiles_of(out), undisturbed = tiles_of(reference());
  EXPECT_TRUE(tiles == undisturbed) << differing_files(tiles, undisturbed);
  // Repaired: the next run skips every tile without a word.
  const Outcome again = run(out, {"--no-report"});
  EXPECT_EQ(again.exit_code, 0) << again.log;
  EXPECT_THAT(again.log, Not(HasSubstr("warning")));
  EXPECT_THAT(again.log, HasSubstr(std::to_string(ids.size()) + " tile(s) skipped"));
}

// --- item 5: one run per output folder ----------------------------------------------------------

TEST_F(Faults, SecondRunOnAFolderInUseStopsNamingTheHolder) {
  const fs::path out = fresh("locked_by_other");
  fs::create_directories(out);
  const int fd = ::open((out / ".utexgen.lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const std::string holder = "pid 4242 on host survey-7 since 2026-01-01T00:00:00Z\n";
  ASSERT_EQ(::write(fd, holder.data(), holder.size()), static_cast<ssize_t>(holder.size()));
  const Outcome r = run(out);
  ::close(fd);
  EXPECT_EQ(r.exit_code, 2) << r.log;
  EXPECT_THAT(r.log, HasSubstr("the output folder '" + out.string() + "' is in use by another utexgen run "
                               "(pid 4242 on host survey-7 since 2026-01-01T00:00:00Z"));
  EXPECT_FALSE(fs::exists(out / "tiles"));
}

TEST_F(Faults, StaleLockOfADeadRunIsTakenOver) {
  const fs::path out = fresh("stale_lock");
  write_text(out / ".utexgen.lock", "pid 999999 on host survey-7 since 2026-01-01T00:00:00Z\n");  // no flock held
  const Outcome r = run(out, {"--no-report"});
  EXPECT_EQ(r.exit_code, 0) << r.log;
  EXPECT_THAT(r.log, HasSubstr("took over the lock of a run that is no longer running (pid 999999 on host survey-7"));
  EXPECT_FALSE(fs::exists(out / ".utexgen.lock"));
}

TEST_F(Faults, TwoConcurrentRunsOnOneFolderNeverCollide) {
  const fs::path out = fresh("concurrent");
  // The first run is stopped at its first progress line (it holds the lock by then) while the
  // second one runs; then the first goes on.
  Outcome second;
  Spawn first;
  first.while_stopped = [&] { second = run(out, {"--no-report"}); };
  first.args = run_args(out, {"--no-report"});
  first.args[std::find(first.args.begin(), first.args.end(), "none") - first.args.begin()] = "json";
  first.log = root() / "concurrent_first.log";
  const Outcome one = run_utexgen(first);
  EXPECT_EQ(one.exit_code, 0) << one.log;
  EXPECT_EQ(second.exit_code, 2) << second.log;
  EXPECT_THAT(second.log, HasSubstr("is in use by another utexgen run (pid "));
  EXPECT_EQ(leftovers(out), std::vector<std::string>{});
  EXPECT_TRUE(tiles_of(out) == tiles_of(reference()));
}

// --- items 6, 9: kill -9 at several points, then rerun -------------------------------------------

TEST_F(Faults, KillAtSeveralPointsThenRerunLeavesNoLeftoversAndIdenticalTiles) {
  struct Point {
    std::string name;
    std::function<bool(const json&)> at;
  };
  const std::vector<Point> points = {
      {"first event", [](const json&) { return true; }},
      {"depth maps done", [](const json& e) { return e["event"] == "node_finished" && e["node"] == "depth_render"; }},
      {"first bake started", [](const json& e) { return e["event"] == "node_started" && e["node"] == "bake"; }},
      {"first tile done", [](const json& e) { return e["event"] == "tile_finished"; }},
      {"run finished", [](const json& e) { return e["event"] == "run_finished"; }},
  };
  // One folder, killed at each point in turn: every run resumes from what the last one left.
  const fs::path out = fresh("killed");
  for (const Point& point : points) {
    Spawn s;
    s.args = run_args(out);
    s.args[std::find(s.args.begin(), s.args.end(), "none") - s.args.begin()] = "json";
    s.log = root() / "killed.log";
    s.on_stdout_line = [&](const std::string& line) {
      const json e = json::parse(line, nullptr, false);
      return !e.is_discarded() && point.at(e);
    };
    const Outcome r = run_utexgen(s);
    ASSERT_TRUE(r.killed_by_test) << point.name << ": the event never came\n" << r.log;
    // A tile folder that holds results holds all of them (its key may not be stored yet, and the
    // temporary of a key being written when the kill came may be there: the next run removes it,
    // which expect_clean_recovery checks).
    for (const std::string& id : tile_ids())
      if (fs::exists(out / "tiles" / id / (id + ".obj"))) {
        auto files = read_tree(out / "tiles" / id);
        std::erase_if(files, [](const auto& file) { return is_leftover_name(fs::path(file.first).filename().string()); });
        auto expected = read_tree(reference() / "tiles" / id);
        if (!files.count(".utexgen-key")) expected.erase(".utexgen-key");
        EXPECT_TRUE(files == expected) << point.name << " " << id << differing_files(files, expected);
      }
  }
  expect_clean_recovery(out, "after kill -9 at every point");
}

// --- items 1, 11: SIGINT and SIGTERM are respected, and never cut the writing of the record ----

TEST_F(Faults, InterruptStopsTheRunCleanlyAtEveryStage) {
  struct Point {
    std::string name;
    int signal;
    std::function<bool(const json&)> at;
  };
  const std::vector<Point> points = {
      {"SIGTERM while the depth maps are rendered", SIGTERM,
       [](const json& e) { return e["event"] == "node_started" && e["node"] == "depth_render"; }},
      {"SIGINT after the first tile", SIGINT, [](const json& e) { return e["event"] == "tile_finished"; }},
      {"SIGINT while the run record and report are written", SIGINT, [](const json& e) { return e["event"] == "run_finished"; }},
  };
  const fs::path out = fresh("interrupted");
  for (const Point& point : points) {
    Spawn s;
    s.args = run_args(out);
    s.args[std::find(s.args.begin(), s.args.end(), "none") - s.args.begin()] = "json";
    s.log = root() / "interrupted.log";
    s.signal = point.signal;
    s.on_stdout_line = [&](const std::string& line) {
      const json e = json::parse(line, nullptr, false);
      return !e.is_discarded() && point.at(e);
    };
    const Outcome r = run_utexgen(s);
    ASSERT_TRUE(r.killed_by_test) << point.name << ": the event never came\n" << r.log;
    EXPECT_EQ(r.exit_code, 130) << point.name << "\n" << r.log;
    EXPECT_THAT(r.log, HasSubstr("run record: ")) << point.name;
    EXPECT_TRUE(fs::exists(out / "run.json")) << point.name;
    EXPECT_EQ(leftovers(out), std::vector<std::string>{}) << point.name;
    for (const std::string& id : tile_ids())
      if (fs::exists(out / "tiles" / id))
        EXPECT_TRUE(fs::exists(out / "tiles" / id / (id + ".obj"))) << point.name << ": a tile folder without results";
  }
  EXPECT_TRUE(fs::exists(out / "report" / "index.html"));
  expect_clean_recovery(out, "after the interrupts");
}

TEST_F(Faults, StagingLeftBehindIsRemovedAndNeverScored) {
  const fs::path out = fresh("staging_left");
  fs::copy(reference(), out, fs::copy_options::recursive);
  const std::string id = tile_ids().front();
  const fs::path staging = out / "tiles" / ("." + id + ".bake-99999-0");
  fs::copy(out / "tiles" / id, staging, fs::copy_options::recursive);
  write_text(out / "tiles" / id / (id + ".tmp99999_3.obj"), "partial");
  write_text(out / "tiles" / "old" / "old.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");  // not a tile of this run
  const Outcome eval = run_utexgen({{"eval", "--scene", scene().string(), "--result", out.string()}, root() / "staging_eval.log"});
  EXPECT_EQ(eval.exit_code, 0) << eval.log;
  const json scored = json::parse(read_text(out / "eval" / "eval.json"));
  EXPECT_EQ(scored.value("meshes", 0u), tile_ids().size()) << scored.dump();
  const Outcome r = run(out, {"--no-report"});
  EXPECT_EQ(r.exit_code, 0) << r.log;
  EXPECT_THAT(r.log, HasSubstr("removed 2 leftover(s) of an interrupted run"));
  EXPECT_FALSE(fs::exists(staging));
  EXPECT_EQ(leftovers(out), std::vector<std::string>{});
}

// --- items 9, 12: a broken mesh fails its tile only; nothing of it looks like a result ---------

TEST_F(Faults, BrokenMeshFailsItsTileOnlyAndLeavesNoResultBehind) {
  const fs::path out = fresh("broken_mesh");
  fs::copy(reference(), out, fs::copy_options::recursive);  // the old results of every tile
  const std::string broken_id = tile_ids().back();
  const fs::path bad_scene = scene_copy("scene_broken", [&](json& t) {
    for (auto& tile : t["tiles"])
      if (tile["id"] == broken_id) tile["mesh"] = "broken.ply";
  });
  write_text(bad_scene / "broken.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                       "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                                       "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n");
  const Outcome r = run_utexgen({{"run", kPipeline.string(), "--scene", bad_scene.string(), "--out", out.string(), "--progress",
                                  "none", "--no-report"},
                                 root() / "broken.log"});
  EXPECT_EQ(r.exit_code, 1) << r.log;
  EXPECT_THAT(r.log, HasSubstr("tile " + broken_id + " failed in node <mesh check>: "));
  EXPECT_THAT(r.log, HasSubstr("broken.ply"));
  const json record = json::parse(read_text(out / "run.json"));
  std::size_t done = 0;
  for (const auto& t : record["tiles"]) done += t["status"] == "done";
  EXPECT_EQ(done, tile_ids().size() - 1) << record.dump();
  // The old textures of the failed tile are gone; its record is kept outside tiles/.
  EXPECT_FALSE(fs::exists(out / "tiles" / broken_id));
  EXPECT_EQ(json::parse(read_text(out / "records" / (broken_id + ".json")))["status"], "failed");
  // The meshes that loaded are remembered (not read again while unchanged); the broken one is not.
  const json checked = json::parse(read_text(out / "global" / "mesh_check.json"));
  EXPECT_EQ(checked.size(), tile_ids().size() - 1) << checked.dump();
  EXPECT_FALSE(checked.contains((bad_scene / "broken.ply").string())) << checked.dump();
  EXPECT_EQ(leftovers(out), std::vector<std::string>{});

  // eval scores what there is, and says which tile has no result.
  const Outcome eval = run_utexgen({{"eval", "--scene", bad_scene.string(), "--result", out.string()}, root() / "broken_eval.log"});
  EXPECT_EQ(eval.exit_code, 1) << eval.log;
  EXPECT_THAT(eval.log, HasSubstr("eval: warning: 1 tile(s) of the scene have no result"));
  EXPECT_THAT(eval.log, HasSubstr(": " + broken_id));
}

// A stray vertex far above the rest would stretch the scene index and every depth range: the
// tile is refused before the global stage, named, and the others finish. One reaching a little
// beyond its box is an overlap: it runs, with a warning.
TEST_F(Faults, MeshReachingFarBeyondItsTileBoxFailsThatTileBeforeTheGlobalStage) {
  const fs::path out = fresh("stray_vertex");
  const std::vector<std::string> ids = tile_ids();
  ASSERT_GE(ids.size(), 3u);
  const std::string far_id = ids.back(), near_id = ids.front(), huge_id = ids[1];
  json box_of_far, box_of_near, box_of_huge;
  const fs::path bad_scene = scene_copy("scene_stray", [&](json& t) {
    for (auto& tile : t["tiles"]) {
      if (tile["id"] == far_id) {
        tile["mesh"] = "stray.ply";
        box_of_far = tile["box"];
      }
      if (tile["id"] == near_id) {
        tile["mesh"] = "reaching.ply";
        box_of_near = tile["box"];
      }
      if (tile["id"] == huge_id) {
        tile["mesh"] = "huge.ply";
        box_of_huge = tile["box"];
      }
    }
  });
  // A quad inside the box and one triangle up to a vertex `up` above the box's top.
  auto quad_with_peak = [](const json& box, double up) {
    const double x0 = box["min"][0], y0 = box["min"][1], x1 = box["max"][0], y1 = box["max"][1];
    const double z = box["min"][2].get<double>() + 0.5, top = box["max"][2].get<double>() + up;
    std::ostringstream ply;
    ply.precision(17);
    ply << "ply\nformat ascii 1.0\nelement vertex 5\nproperty double x\nproperty double y\nproperty double z\n"
           "element face 3\nproperty list uchar int vertex_indices\nend_header\n"
        << x0 + 1 << ' ' << y0 + 1 << ' ' << z << '\n' << x1 - 1 << ' ' << y0 + 1 << ' ' << z << '\n'
        << x1 - 1 << ' ' << y1 - 1 << ' ' << z << '\n' << x0 + 1 << ' ' << y1 - 1 << ' ' << z << '\n'
        << 0.5 * (x0 + x1) << ' ' << 0.5 * (y0 + y1) << ' ' << top << '\n'
        << "3 0 1 2\n3 0 2 3\n3 1 2 4\n";
    return ply.str();
  };
  write_text(bad_scene / "stray.ply", quad_with_peak(box_of_far, 100.0));
  write_text(bad_scene / "reaching.ply", quad_with_peak(box_of_near, 0.5));
  write_text(bad_scene / "huge.ply", quad_with_peak(box_of_huge, 3e38));  // near the largest float
  const Outcome r = run_utexgen({{"run", kPipeline.string(), "--scene", bad_scene.string(), "--out", out.string(),
                                  "--set", "scene_index.resolution=256", "--progress", "none", "--no-report"},
                                 root() / "stray.log"});
  EXPECT_EQ(r.exit_code, 1) << r.log;
  EXPECT_THAT(r.log, HasSubstr("tile " + far_id + " failed in node <mesh check>: mesh '"));
  EXPECT_THAT(r.log, HasSubstr("stray.ply' reaches 100"));
  EXPECT_THAT(r.log, HasSubstr("a stray vertex, or the wrong box"));
  EXPECT_THAT(r.log, HasSubstr("warning: tile '" + near_id + "': mesh '"));
  EXPECT_THAT(r.log, HasSubstr("reaching.ply' reaches 0.5"));
  const json record = json::parse(read_text(out / "run.json"));
  EXPECT_THAT(r.log, HasSubstr("tile " + huge_id + " failed in node <mesh check>: mesh '"));
  EXPECT_THAT(r.log, HasSubstr("huge.ply' reaches 3e+38"));
  EXPECT_THAT(r.log, Not(HasSubstr("max_size")));
  for (const auto& t : record["tiles"])
    EXPECT_EQ(t["status"], t["tile"] == far_id || t["tile"] == huge_id ? "failed" : "done") << t.dump();
  // A rerun refuses the tile again; the mesh that loaded is not read again, its recorded bounds
  // still warn.
  const Outcome again = run_utexgen({{"run", kPipeline.string(), "--scene", bad_scene.string(), "--out", out.string(),
                                      "--set", "scene_index.resolution=256", "--progress", "none", "--no-report"},
                                     root() / "stray_again.log"});
  EXPECT_EQ(again.exit_code, 1) << again.log;
  EXPECT_THAT(again.log, HasSubstr("stray.ply' reaches 100"));
  EXPECT_THAT(again.log, HasSubstr("reaching.ply' reaches 0.5"));
}

// The tileset names only contents that exist: after a rerun in which every tile failed (and
// their old results went), the earlier tileset is gone too, not left naming deleted GLBs.
TEST_F(Faults, RerunInWhichEveryTileFailsLeavesNoTilesetNamingDeletedContents) {
  const fs::path out = fresh("every_tile_fails");
  fs::copy(reference(), out, fs::copy_options::recursive);
  ASSERT_TRUE(fs::exists(out / "3dtiles" / "tileset.json"));
  const fs::path bad_scene = scene_copy("scene_all_broken", [&](json& t) {
    for (auto& tile : t["tiles"]) tile["mesh"] = "broken.ply";
  });
  write_text(bad_scene / "broken.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n");
  const Outcome r = run_utexgen({{"run", kPipeline.string(), "--scene", bad_scene.string(), "--out", out.string(), "--progress",
                                  "none", "--no-report"},
                                 root() / "every_tile_fails.log"});
  EXPECT_EQ(r.exit_code, 1) << r.log;
  EXPECT_THAT(r.log, HasSubstr("nothing to build a tileset from (the earlier run's tileset, which named them, was removed)"));
  EXPECT_FALSE(fs::exists(out / "3dtiles" / "tileset.json"));
  for (const std::string& id : tile_ids()) EXPECT_FALSE(fs::exists(out / "tiles" / id / (id + ".glb"))) << id;
}

// eval scores only what a run recorded: a utexgen output folder without run.json (a run killed
// before the end, or the record removed) is refused, not scored with its staging folders.
TEST_F(Faults, EvalRefusesAUtexgenOutputWithoutItsRunRecord) {
  const fs::path out = fresh("no_run_record");
  fs::copy(reference(), out, fs::copy_options::recursive);
  fs::remove(out / "run.json");
  const Outcome r = run_utexgen({{"eval", "--scene", scene().string(), "--result", out.string()}, root() / "no_record.log"});
  EXPECT_EQ(r.exit_code, 2) << r.log;
  EXPECT_THAT(r.log, HasSubstr(out.string() + " is a utexgen output folder without run.json: its run did not finish"));
  EXPECT_FALSE(fs::exists(out / "eval" / "eval.json"));
}

// The photos eval holds out must be those the run left out: scoring a run that saw them would
// score its own input.
TEST_F(Faults, EvalHoldoutThatDoesNotMatchTheRunsHeldOutPhotosIsRefused) {
  const Outcome r = run_utexgen({{"eval", "--holdout", "3", "--scene", scene().string(), "--result", reference().string(),
                                  "--report", (root() / "holdout_mismatch_report").string()},
                                 root() / "holdout_mismatch.log"});
  EXPECT_EQ(r.exit_code, 2) << r.log;
  EXPECT_THAT(r.log, HasSubstr((reference() / "run.json").string() + ": the run held out none, not the photos these --holdout"));
  EXPECT_THAT(r.log, HasSubstr("; the run saw "));
  EXPECT_FALSE(fs::exists(root() / "holdout_mismatch_report" / "eval.json"));
}

// A copy of the scene whose COLMAP images.txt has each image's pose line replaced by `edit`
// (the fields as read) and its points line kept.
fs::path scene_with_poses(const fs::path& root_dir, const fs::path& scene_dir, const std::string& name,
                          const std::function<std::string(std::vector<std::string>)>& edit) {
  const fs::path copy = root_dir / name;
  fs::remove_all(copy);
  fs::copy(scene_dir, copy, fs::copy_options::recursive);
  std::istringstream in(read_text(copy / "colmap" / "images.txt"));
  std::string out, line;
  bool pose_line = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') {
      out += line + "\n";
      continue;
    }
    if (pose_line) {
      std::istringstream fields(line);
      std::vector<std::string> f;
      for (std::string x; fields >> x;) f.push_back(x);
      const std::string edited = edit(f);
      if (!edited.empty()) out += edited + "\n" + "\n";
    }
    pose_line = !pose_line;
  }
  write_text(copy / "colmap" / "images.txt", out);
  return copy;
}

// A scene with no photo at all is refused before any work; one whose cameras all look away runs,
// but says that no face got a photo and does not end as a success.
TEST_F(Faults, SceneWithoutUsablePhotosIsNotASilentSuccess) {
  const fs::path empty = scene_with_poses(root(), scene(), "scene_no_photos", [](auto) { return std::string(); });
  const Outcome none = run_utexgen({{"run", kPipeline.string(), "--scene", empty.string(), "--out", fresh("no_photos").string(),
                                     "--progress", "none"},
                                    root() / "no_photos.log"});
  EXPECT_EQ(none.exit_code, 2) << none.log;
  EXPECT_THAT(none.log, HasSubstr("has no photos"));
  EXPECT_THAT(none.log, HasSubstr("nothing was run"));

  // Each camera turned half a turn about its own x axis: same centre, looking up into the sky.
  // q' = (0, 1, 0, 0) * q, t' = diag(1, -1, -1) t.
  const fs::path away = scene_with_poses(root(), scene(), "scene_looking_away", [](std::vector<std::string> f) {
    const double w = std::stod(f[1]), x = std::stod(f[2]), y = std::stod(f[3]), z = std::stod(f[4]);
    std::ostringstream line;
    line.precision(17);
    line << f[0] << ' ' << -x << ' ' << w << ' ' << -z << ' ' << y << ' ' << f[5] << ' ' << -std::stod(f[6]) << ' '
         << -std::stod(f[7]) << ' ' << f[8] << ' ' << f[9];
    return line.str();
  });
  const fs::path out = fresh("looking_away");
  const Outcome r = run_utexgen({{"run", kPipeline.string(), "--scene", away.string(), "--out", out.string(), "--set",
                                  "scene_index.resolution=256", "--progress", "none", "--no-report"},
                                 root() / "looking_away.log"});
  EXPECT_EQ(r.exit_code, 1) << r.log;
  for (const std::string& id : tile_ids()) EXPECT_THAT(r.log, HasSubstr("warning: tile " + id + ": no face got a photo"));
  EXPECT_THAT(r.log, HasSubstr("no face of the " + std::to_string(tile_ids().size()) + " tile(s) baked got a photo"));
}

// --- item 8: options --------------------------------------------------------------------------

TEST_F(Faults, OptionsOutOfRangeAreRefusedReadably) {
  const fs::path out = fresh("options");
  const std::string digits309(309, '9');
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--cache-mib", "1e999"}, "--cache-mib: must be a whole number from 16 to 1048576, not '1e999'"},
      {{"--cache-mib", digits309}, "not '999999999999999999999999...' (309 characters)"},
      {{"--cache-mib", "100000000"}, "--cache-mib: must be a whole number from 16 to 1048576"},
      {{"--tiles-in-flight", "0"}, "--tiles-in-flight: must be a whole number from 1 to 4096, not '0'"},
      {{"--threads", "-1"}, "--threads: must be a whole number from 1 to 4096, not '-1'"},
      {{"--holdout", "1"}, "--holdout: must be 0 (off) or a whole number from 2 to 1000"},
  };
  for (const auto& [args, message] : cases) {
    const Outcome r = run(out, args);
    EXPECT_EQ(r.exit_code, 2) << args[0] << "\n" << r.log;
    EXPECT_THAT(r.log, HasSubstr(message));
    EXPECT_LT(r.log.size(), 600u) << "a readable message, not a flood:\n" << r.log;
    EXPECT_FALSE(fs::exists(out));
  }
  const Outcome eval = run_utexgen({{"eval", "--holdout", "1", "--scene", scene().string(), "--result", reference().string()},
                                    root() / "eval_options.log"});
  EXPECT_EQ(eval.exit_code, 2) << eval.log;
  EXPECT_THAT(eval.log, HasSubstr("--holdout: must be 0 (off) or a whole number from 2 to 1000"));
}

// --- item 10: messages that name the cause ------------------------------------------------------

TEST_F(Faults, MessagesNameTheRealCause) {
  const Outcome folder = run_utexgen({{"validate", root().string()}, root() / "validate_dir.log"});
  EXPECT_EQ(folder.exit_code, 2) << folder.log;
  EXPECT_THAT(folder.log, HasSubstr("is a folder, not a pipeline file"));
  EXPECT_THAT(folder.log, Not(HasSubstr("invalid JSON")));

  const fs::path empty = scene_copy("scene_no_tiles", [](json& t) { t["tiles"] = json::array(); });
  const fs::path out = fresh("no_tiles");
  const Outcome none = run_utexgen({{"run", kPipeline.string(), "--scene", empty.string(), "--out", out.string()}, root() / "none.log"});
  EXPECT_EQ(none.exit_code, 2) << none.log;
  EXPECT_THAT(none.log, HasSubstr("has no tiles"));
  EXPECT_THAT(none.log, Not(HasSubstr("unchanged since the last run")));

  // The report cannot be written (a file where its folder goes): the run says so and fails.
  const fs::path blocked = fresh("report_blocked");
  write_text(blocked / "report", "not a folder");
  const Outcome report = run(blocked);
  EXPECT_EQ(report.exit_code, 1) << report.log;
  EXPECT_THAT(report.log, HasSubstr("the report could not be written"));
  EXPECT_TRUE(tiles_of(blocked) == tiles_of(reference()));
}

// --- issue 36, item 10: input that is not what it claims ----------------------------------------

TEST_F(Faults, SceneInputThatIsNotARegularFileIsRefusedAtLoad) {
  // Photos: a FIFO (OpenImageIO's probe waited on it for ever), the zero device (read without end),
  // a folder ("Empty file"), a looping link (a raw filesystem error, exit 1). All in one list.
  const fs::path bad = scene_copy("scene_not_files", [](json&) {});
  const fs::path images = bad / "images";
  std::vector<fs::path> photos;
  for (const auto& e : fs::directory_iterator(images)) photos.push_back(e.path());
  std::sort(photos.begin(), photos.end());
  ASSERT_GE(photos.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) fs::remove(photos[i]);
  ASSERT_EQ(::mkfifo(photos[0].c_str(), 0600), 0);
  fs::create_symlink("/dev/zero", photos[1]);
  fs::create_directories(photos[2]);
  fs::create_symlink(photos[3], photos[3]);
  const fs::path out = fresh("not_files");
  const Outcome r = run_utexgen({{"run", kPipeline.string(), "--scene", bad.string(), "--out", out.string()}, root() / "not_files.log"});
  EXPECT_EQ(r.exit_code, 2) << r.log;
  EXPECT_THAT(r.log, HasSubstr("has 4 problem(s)"));
  EXPECT_THAT(r.log, HasSubstr("image '" + photos[0].string() + "': is a FIFO (named pipe), not a regular file"));
  EXPECT_THAT(r.log, HasSubstr("image '" + photos[1].string() + "': is a character device, not a regular file"));
  EXPECT_THAT(r.log, HasSubstr("image '" + photos[2].string() + "': is a folder, not a file"));
  EXPECT_THAT(r.log, HasSubstr("image '" + photos[3].string() + "': is a symbolic link that loops"));
  EXPECT_THAT(r.log, HasSubstr("nothing was run"));
  EXPECT_FALSE(fs::exists(out));

  // scene.json that is the zero device (it took gigabytes in seconds), tiles.json far too large.
  const fs::path zero_scene = scene_copy("scene_zero", [](json&) {});
  fs::remove(zero_scene / "scene.json");
  fs::create_symlink("/dev/zero", zero_scene / "scene.json");
  const Outcome zero = run_utexgen({{"run", kPipeline.string(), "--scene", zero_scene.string(), "--out", out.string()}, root() / "zero.log"});
  EXPECT_EQ(zero.exit_code, 2) << zero.log;
  EXPECT_THAT(zero.log, HasSubstr("scene '" + (zero_scene / "scene.json").string() + "': is a character device, not a regular file"));
  const fs::path huge_tiles = scene_copy("scene_huge_tiles", [](json&) {});
  fs::resize_file(huge_tiles / "tiles.json", (std::uintmax_t{1} << 30) + 1);  // sparse
  const Outcome huge = run_utexgen({{"run", kPipeline.string(), "--scene", huge_tiles.string(), "--out", out.string()}, root() / "huge_tiles.log"});
  EXPECT_EQ(huge.exit_code, 2) << huge.log;
  EXPECT_THAT(huge.log, HasSubstr("tiles.json: the tiles file is 1073741825 bytes, more than the limit of 1073741824 bytes"));
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace utx::test
