// Fault test: a run killed with SIGKILL at points drawn from a fixed-seed generator leaves an
// output directory that holds only complete files, and a later run into it succeeds.
//
// What a kill may leave: the files a run writes under their final names (each complete: written
// to a temporary name and renamed, io/atomic_file.hpp), and the temporary files of the writes
// the kill interrupted. Those are accepted, by this rule: a temporary is a hidden file named
// ".<name>.tmp.<pid>" (AtomicFile's, or the output-directory probe ".seqsim-write-probe.tmp.<pid>")
// whose pid is that of a killed run, and no reader opens it: eval, transitions, path and the
// viewer read run.json, frames.csv, transitions.json and the files run.json names, never a
// hidden file. So is a killed run's staging folder, ".staging.tmp.<pid>", where a run writes its
// matrices and transitions before it renames them into place: it holds only plain files. A later
// run removes every such leftover of a process that no longer runs.

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <thread>

#include "seqsim/core/random.hpp"
#include "seqsim/io/csv_table.hpp"
#include "seqsim/io/npy.hpp"
#include "seqsim/io/run_directory.hpp"
#include "test_support.hpp"

using namespace seqsim;
namespace fs = std::filesystem;

namespace {

constexpr int frame_count = 24;
const std::vector<std::string> descriptor_names = {"d2", "d1"};

/// Starts `seqsim FRAMES -o OUT` (two fast descriptors, and the transition search, which writes
/// transitions.json, transitions.csv and motion_graph.dot before run.json; output discarded) and
/// returns its pid.
pid_t start_run(const std::string& frames, const std::string& out) {
  const pid_t child = ::fork();
  if (child == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, STDOUT_FILENO);
    ::dup2(null, STDERR_FILENO);
    ::execl(SEQSIM_CLI_PATH, SEQSIM_CLI_PATH, frames.c_str(), "-o", out.c_str(), "-q", "-j", "2", "-d", "d2,d1",
            "-p", "d2.samples=20000,d1.samples=20000", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return child;
}

/// What a directory held after a kill, for the summary line.
enum class Outcome { empty, partial, complete };

/// Checks that \p out holds only complete files (see the rule at the top of this file); the pid
/// of any temporary must be among \p killed.
Outcome check_directory(const std::string& out, const std::set<pid_t>& killed) {
  const std::regex temporary(R"(\..+\.tmp\.([0-9]+))");
  const std::set<std::string> transitions = {"transitions.json", "transitions.csv", "motion_graph.dot"};
  std::set<std::string> outputs = transitions;
  outputs.insert({"frames.csv", "run.json"});
  for (const std::string& d : descriptor_names) outputs.insert({d + ".npy", d + ".features.npy"});
  std::size_t present = 0;
  for (const auto& entry : fs::directory_iterator(out)) {
    const std::string name = entry.path().filename().string();
    INFO(out << "/" << name);
    std::smatch match;
    if (entry.is_directory() && std::regex_match(name, match, temporary) && name.rfind(".staging.tmp.", 0) == 0) {
      CHECK(killed.count(static_cast<pid_t>(std::stol(match[1].str()))) == 1);
      for (const auto& staged : fs::directory_iterator(entry.path())) CHECK(staged.is_regular_file());
      continue;
    }
    REQUIRE(entry.is_regular_file());
    if (std::regex_match(name, match, temporary)) {
      CHECK(killed.count(static_cast<pid_t>(std::stol(match[1].str()))) == 1);
      continue;
    }
    REQUIRE(outputs.count(name) == 1);  // nothing else, a temporary least of all, under another name
    ++present;
    if (entry.path().extension() == ".npy") {
      MatrixXfRowMajor matrix;
      REQUIRE_NOTHROW(matrix = read_npy(entry.path().string()));  // header valid, size matches shape
      CHECK(matrix.rows() == frame_count);
    }
    if (name == "frames.csv") {
      CsvTable table;
      REQUIRE_NOTHROW(table = read_csv(entry.path().string()));
      CHECK(table.records.size() == static_cast<std::size_t>(frame_count));
    }
    if (name == "transitions.csv") CHECK_NOTHROW(read_csv(entry.path().string()));
    if (name == "transitions.json") CHECK_NOTHROW(nlohmann::json::parse(test::read_text(entry.path().string())));
    if (name == "motion_graph.dot") {
      const std::string dot = test::read_text(entry.path().string());
      CHECK(dot.rfind("digraph", 0) == 0);
      CHECK(dot.size() >= 2);
      CHECK(dot.substr(dot.size() - 2) == "}\n");
    }
  }
  if (!fs::exists(out + "/run.json")) return present == 0 ? Outcome::empty : Outcome::partial;
  // run.json is written last: whatever it lists exists and is complete, and the transitions,
  // which it does not list, were written before it.
  for (const std::string& name : transitions) CHECK(fs::exists(out + "/" + name));
  RunIndex run;
  REQUIRE_NOTHROW(run = read_run_index(out));
  CHECK(run.rows() == static_cast<std::size_t>(frame_count));
  REQUIRE(run.descriptors.size() == descriptor_names.size());
  for (std::size_t d = 0; d < run.descriptors.size(); ++d) {
    CHECK_NOTHROW(read_run_matrix(run, d));
    CHECK(read_npy(out + "/" + run.descriptors[d].features).rows() == frame_count);
  }
  return Outcome::complete;
}

}  // namespace

TEST_CASE("a run killed with SIGKILL at random points leaves only complete files, and the next run succeeds") {
  const std::string frames = test::fresh_directory("sigkill-frames");
  test::write_breathing_sequence(frames, frame_count);
  const std::string out = test::fresh_directory("sigkill-out");

  // One run to the end: its duration spreads the kills, and its outputs are what the first
  // killed run finds (and removes) in the directory.
  const auto start = std::chrono::steady_clock::now();
  const pid_t whole = start_run(frames, out);
  REQUIRE(whole > 0);
  int status = 0;
  REQUIRE(::waitpid(whole, &status, 0) == whole);
  const auto duration = std::chrono::steady_clock::now() - start;
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 0);
  std::set<pid_t> killed;
  REQUIRE(check_directory(out, killed) == Outcome::complete);

  // Ten runs into the same directory, each killed after a delay drawn from a fixed-seed generator
  // (the same fractions every time): five uniformly over [0, 1.05) x the whole run's duration,
  // five over its last fifth, [0.8, 1.05), where the outputs are removed, written and renamed.
  Rng rng(20240611);
  int outcomes[3] = {0, 0, 0};
  for (int trial = 0; trial < 10; ++trial) {
    const double fraction = trial < 5 ? 1.05 * rng.uniform() : 0.8 + 0.25 * rng.uniform();
    INFO("trial " << trial << ": killed at " << fraction << " of the run");
    const pid_t child = start_run(frames, out);
    REQUIRE(child > 0);
    std::this_thread::sleep_for(std::chrono::duration_cast<std::chrono::microseconds>(duration * fraction));
    ::kill(child, SIGKILL);
    REQUIRE(::waitpid(child, &status, 0) == child);
    if (WIFSIGNALED(status)) {
      CHECK(WTERMSIG(status) == SIGKILL);
      killed.insert(child);
    } else {  // it finished first
      CHECK(WIFEXITED(status));
      CHECK(WEXITSTATUS(status) == 0);
    }
    const Outcome outcome = check_directory(out, killed);
    if (!WIFSIGNALED(status)) CHECK(outcome == Outcome::complete);
    ++outcomes[static_cast<int>(outcome)];
  }
  std::size_t temporaries = 0;
  for (const auto& entry : fs::directory_iterator(out)) temporaries += entry.path().filename().string()[0] == '.';
  WARN("whole run " << std::chrono::duration<double>(duration).count() << " s; after the kills the directory held "
                    << outcomes[0] << " x nothing, " << outcomes[1] << " x some complete files, " << outcomes[2]
                    << " x a complete run; " << killed.size() << " runs killed, " << temporaries
                    << " temporary files left");

  // A run into what the kills left succeeds and leaves a consistent directory.
  const pid_t last = start_run(frames, out);
  REQUIRE(last > 0);
  REQUIRE(::waitpid(last, &status, 0) == last);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  CHECK(check_directory(out, killed) == Outcome::complete);
  for (const auto& entry : fs::directory_iterator(out)) {  // the killed runs' leftovers are gone
    INFO(entry.path().string());
    CHECK(entry.path().filename().string()[0] != '.');
  }
}
