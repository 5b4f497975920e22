// End-to-end runs of the seqsim executable on sequences written by the tests.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "seqsim/io/npy.hpp"
#include "test_support.hpp"

using namespace seqsim;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

/// Waits (up to a minute) until process \p pid runs \p executable and has a handler installed for
/// \p signal_number, as Linux shows in /proc/PID (exe, and SigCgt in status: a hexadecimal mask
/// with bit signal_number - 1). Until the exec, a forked child shows the handlers it inherited
/// (Catch2 catches SIGINT). False when the process ends first or never installs one.
bool wait_until_catches(pid_t pid, const std::string& executable, int signal_number) {
  const std::string proc = "/proc/" + std::to_string(pid);
  const fs::path expected = fs::canonical(executable);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(1);
  while (std::chrono::steady_clock::now() < deadline) {
    std::error_code ec;
    if (fs::read_symlink(proc + "/exe", ec) == expected) {
      std::ifstream status(proc + "/status");
      std::string line;
      while (std::getline(status, line)) {
        if (line.rfind("State:", 0) == 0 && line.find('Z') != std::string::npos) return false;  // exited
        if (line.rfind("SigCgt:", 0) == 0 && (std::stoull(line.substr(7), nullptr, 16) >> (signal_number - 1)) & 1u)
          return true;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

const std::string fast = " -q --param d2.samples=20000,d1.samples=20000,surface-shell.samples=20000";
const std::string first_three = " -d d2,d1,surface-shell";

}  // namespace

TEST_CASE("seqsim on a directory writes matrices, features, frames.csv and run.json that load back") {
  const std::string frames = test::fresh_directory("cli-frames");
  const auto paths = test::write_breathing_sequence(frames, 12);
  const std::string out = test::fresh_directory("cli-out");
  std::string log;
  REQUIRE(test::run_cli(frames + " -o " + out + first_three + fast, &log) == 0);
  for (const char* name : {"d2", "d1", "surface-shell"}) {
    INFO(name);
    const MatrixXfRowMajor m = read_npy(out + "/" + name + ".npy");
    CHECK(m.rows() == 12);
    CHECK(m.cols() == 12);
    CHECK(m == m.transpose());
    CHECK(read_npy(out + "/" + name + ".features.npy").rows() == 12);
  }
  // Natural order: frame_2 before frame_10, whatever the directory listing says.
  const auto listed = test::csv_column(test::read_text(out + "/frames.csv"), "path");
  REQUIRE(listed.size() == 12);
  for (int k = 0; k < 12; ++k) CHECK(listed[k] == frames + "/frame_" + std::to_string(k) + ".obj");
  const auto run = nlohmann::json::parse(test::read_text(out + "/run.json"));
  CHECK(run["frames_ok"] == 12);
  CHECK(run["descriptors"].size() == 3);
  CHECK(run["descriptors"][0]["parameters"]["samples"] == 20000);
  CHECK(run["descriptors"][0]["metric"] == "l2");
  CHECK(run["seed"] == 1);
  // Nothing temporary is left behind.
  for (const auto& entry : fs::directory_iterator(out)) CHECK(entry.path().filename().string()[0] != '.');
}

TEST_CASE("seqsim sorts shell-glob order naturally and keeps the given order with --keep-order") {
  const std::string frames = test::fresh_directory("cli-order");
  const auto paths = test::write_breathing_sequence(frames, 11);
  const std::string shuffled = paths[10] + " " + paths[2] + " " + paths[1] + " " + paths[0];
  const std::string out = test::fresh_directory("cli-order-out");
  REQUIRE(test::run_cli(shuffled + " -o " + out + " -d d1" + fast) == 0);
  CHECK(test::csv_column(test::read_text(out + "/frames.csv"), "path") ==
        std::vector<std::string>{paths[0], paths[1], paths[2], paths[10]});
  REQUIRE(test::run_cli(shuffled + " --keep-order -o " + out + " -d d1" + fast) == 0);
  CHECK(test::csv_column(test::read_text(out + "/frames.csv"), "path") ==
        std::vector<std::string>{paths[10], paths[2], paths[1], paths[0]});
}

TEST_CASE("frames are grouped into clips by directory, or by --clip NAME PATTERN") {
  const std::string root = test::fresh_directory("cli-clips");
  std::filesystem::create_directories(root + "/walk");
  std::filesystem::create_directories(root + "/run");
  const auto walk = test::write_breathing_sequence(root + "/walk", 3);
  const auto run = test::write_breathing_sequence(root + "/run", 2);
  const std::string out = test::fresh_directory("cli-clips-out");
  REQUIRE(test::run_cli(root + "/walk " + root + "/run -o " + out + " -d d1" + fast) == 0);
  std::string csv = test::read_text(out + "/frames.csv");
  // Natural order of the full paths: run/ sorts before walk/.
  CHECK(test::csv_column(csv, "clip") ==
        std::vector<std::string>{root + "/run", root + "/run", root + "/walk", root + "/walk", root + "/walk"});
  CHECK(test::csv_column(csv, "frame_in_clip") == std::vector<std::string>{"0", "1", "0", "1", "2"});
  CHECK(read_npy(out + "/d1.npy").rows() == 5);

  REQUIRE(test::run_cli("--clip walk '" + root + "/walk/*.obj' --clip run " + root + "/run -o " + out + " -d d1" +
                        fast) == 0);
  csv = test::read_text(out + "/frames.csv");
  CHECK(test::csv_column(csv, "clip") == std::vector<std::string>{"walk", "walk", "walk", "run", "run"});
  CHECK(test::csv_column(csv, "path")[2] == walk[2]);
  const auto clips = nlohmann::json::parse(test::read_text(out + "/run.json"))["clips"];
  CHECK(clips.size() == 2);
  CHECK(clips[1]["name"] == "run");
  CHECK(clips[1]["frames"] == 2);
  std::string log;
  CHECK(test::run_cli("--clip walk -o " + out, &log) == 2);
  CHECK(test::run_cli("--clip walk '" + root + "/nothing*.obj' -o " + out, &log) == 1);
  CHECK_THAT(log, Contains("no frame files match"));
}

TEST_CASE("seqsim reads frame paths from standard input with -") {
  const std::string frames = test::fresh_directory("cli-stdin");
  test::write_breathing_sequence(frames, 3);
  const std::string out = test::fresh_directory("cli-stdin-out");
  std::string log;
  const int status = std::system(("ls " + frames + "/*.obj | " + SEQSIM_CLI_PATH + " - -o " + out + " -d d2" + fast).c_str());
  REQUIRE(WEXITSTATUS(status) == 0);
  CHECK(read_npy(out + "/d2.npy").rows() == 3);
  CHECK(nlohmann::json::parse(test::read_text(out + "/run.json"))["frame_source"] == "stdin");
}

TEST_CASE("on-error fail exits 1 keeping the finished frames, skip leaves the frame out") {
  const std::string frames = test::fresh_directory("cli-bad");
  const auto paths = test::write_breathing_sequence(frames, 5);
  test::write_text(paths[2], "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 nan\n");
  const std::string out = test::fresh_directory("cli-bad-out");
  std::string log;
  CHECK(test::run_cli(frames + " -o " + out + first_three + fast, &log) == 1);
  CHECK_THAT(log, Contains("frame 2 failed") && Contains(paths[2] + ":4: malformed face index 'nan'"));
  CHECK(read_npy(out + "/d2.npy").rows() == 2);
  const auto failed = nlohmann::json::parse(test::read_text(out + "/run.json"));
  CHECK(failed["stopped_on_error"] == true);
  CHECK(failed["failures"][0]["index"] == 2);

  CHECK(test::run_cli(frames + " -o " + out + " --on-error=skip" + first_three + fast, &log) == 0);
  CHECK(read_npy(out + "/d2.npy").rows() == 4);
  const std::string csv = test::read_text(out + "/frames.csv");
  CHECK_THAT(csv, Contains(",failed,") && Contains("malformed face index"));
  CHECK(test::csv_column(csv, "matrix_row") == std::vector<std::string>{"0", "1", "-1", "2", "3"});
}

TEST_CASE("bad options give one clear line and exit 2") {
  std::string log;
  CHECK(test::run_cli("x.obj -d d9", &log) == 2);
  CHECK_THAT(log, Contains("unknown descriptor 'd9'"));
  CHECK(test::run_cli("x.obj --metric d2=cosine", &log) == 2);
  CHECK_THAT(log, Contains("unknown metric 'cosine'"));
  CHECK(test::run_cli("x.obj --param d2.bins=-3", &log) == 2);
  CHECK_THAT(log, Contains("parameter d2.bins: '-3' is out of range (integer, at least 1)"));
  CHECK(test::run_cli("x.obj --on-error=maybe", &log) == 2);
  CHECK(test::run_cli("--frobnicate", &log) == 2);
  CHECK(test::run_cli("", &log) == 2);
  CHECK_THAT(log, Contains("no frames given"));
  CHECK(test::run_cli("--help", &log) == 0);
  CHECK_THAT(log, Contains("Usage: seqsim"));
  CHECK(test::run_cli("--list-descriptors", &log) == 0);
  CHECK_THAT(log, Contains("d2.samples = 1000000"));
}

TEST_CASE("a missing frame file fails with its name") {
  const std::string out = test::fresh_directory("cli-missing");
  std::string log;
  CHECK(test::run_cli("/no/such/frame.obj -o " + out + first_three + fast, &log) == 1);
  CHECK_THAT(log, Contains("/no/such/frame.obj: cannot open file"));
}

TEST_CASE("a killed run leaves no partial file under a final name, an interrupted one writes what finished") {
  const std::string frames = test::fresh_directory("cli-kill");
  test::write_breathing_sequence(frames, 40);
  for (int signal_number : {SIGKILL, SIGINT}) {
    INFO("signal " << signal_number);
    const std::string out = test::fresh_directory("cli-kill-out");
    const pid_t child = ::fork();
    REQUIRE(child >= 0);
    if (child == 0) {
      // Full sample counts: slow enough (about a second) to be interrupted mid-run.
      ::execl(SEQSIM_CLI_PATH, SEQSIM_CLI_PATH, frames.c_str(), "-o", out.c_str(), "-q", "-j", "1", "-d",
              "d2,d1,surface-shell", static_cast<char*>(nullptr));
      ::_exit(127);
    }
    // Signalled mid-run: once the run has installed its SIGINT handler (just before the first
    // frame is read), and a moment later. A fixed delay from fork raced with start-up, which
    // under a sanitizer or on a loaded machine takes longer than the delay.
    const bool started = wait_until_catches(child, SEQSIM_CLI_PATH, SIGINT);
    if (started) std::this_thread::sleep_for(std::chrono::milliseconds(300));
    ::kill(child, started ? signal_number : SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    REQUIRE(started);
    if (signal_number == SIGKILL) {
      CHECK(WIFSIGNALED(status));
    } else {
      REQUIRE(WIFEXITED(status));
      CHECK(WEXITSTATUS(status) == 130);
      const auto run = nlohmann::json::parse(test::read_text(out + "/run.json"));
      CHECK(run["interrupted"] == true);
      CHECK(read_npy(out + "/d2.npy").rows() == run["frames_ok"].get<long>());
    }
    // Whatever exists under a final name is complete.
    for (const auto& entry : fs::directory_iterator(out)) {
      const std::string name = entry.path().filename().string();
      if (name[0] == '.') continue;
      INFO(name);
      if (entry.path().extension() == ".npy") CHECK_NOTHROW(read_npy(entry.path().string()));
      if (name == "run.json") CHECK_NOTHROW(nlohmann::json::parse(test::read_text(entry.path().string())));
    }
  }
}

TEST_CASE("docs/cli.md holds the current --help texts") {
  const std::string doc = test::read_text(std::string(SEQSIM_SOURCE_DIR) + "/docs/cli.md");
  for (const char* command :
       {"--help", "generate --help", "eval --help", "transitions --help", "path --help", "export --help", "plot --help",
        "learn-fusion --help", "perturb --help", "view --help"}) {
    INFO(command << ": run bash docs/update-cli-md.sh to refresh docs/cli.md");
    std::string help;
    REQUIRE(test::run_cli(command, &help) == 0);
    CHECK(doc.find("```\n" + help + "```") != std::string::npos);
  }
}
