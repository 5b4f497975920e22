// The seqsim program's allocator settings: where the kernel gives transparent huge pages on
// request, seqsim starts itself again once with glibc.malloc.hugetlb=1 in GLIBC_TUNABLES (seen
// in /proc/PID/environ, the environment of the running image), keeps its arguments and its
// standard input across the restart, and leaves a GLIBC_TUNABLES that already names the
// setting as it is.

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>

#include "test_support.hpp"

using namespace seqsim;
namespace fs = std::filesystem;

namespace {

std::string environment_of(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/environ", std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (char& c : text)
    if (c == '\0') c = '\n';
  return "\n" + text;
}

/// Whether the environment of \p pid comes to hold \p text within \p seconds. (glibc's own
/// parsing of GLIBC_TUNABLES may cut the variable's text in place at its separators, so a
/// setting is looked for as text, not as the whole variable.)
bool comes_to_hold(pid_t pid, const std::string& text, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (environment_of(pid).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

struct Child {
  pid_t pid = -1;
  int input = -1;  // the write end of its standard input
};

/// `seqsim - -o OUT -q -d d2 -p d2.samples=2000`, reading frame paths from a pipe, with
/// GLIBC_TUNABLES set to \p tunables (unset when empty).
Child start_seqsim(const std::string& out, const std::string& tunables) {
  int ends[2];
  REQUIRE(::pipe(ends) == 0);
  Child child;
  child.pid = ::fork();
  if (child.pid == 0) {
    ::dup2(ends[0], STDIN_FILENO);
    ::close(ends[0]);
    ::close(ends[1]);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, STDOUT_FILENO);
    ::dup2(null, STDERR_FILENO);
    if (tunables.empty()) ::unsetenv("GLIBC_TUNABLES");
    else ::setenv("GLIBC_TUNABLES", tunables.c_str(), 1);
    ::execl(SEQSIM_CLI_PATH, SEQSIM_CLI_PATH, "-", "-o", out.c_str(), "-q", "-d", "d2", "-p", "d2.samples=2000",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(ends[0]);
  child.input = ends[1];
  return child;
}

/// Writes \p paths to the child's input, closes it and returns its exit status.
int finish(Child& child, const std::vector<std::string>& paths) {
  std::string lines;
  for (const std::string& path : paths) lines += path + "\n";
  CHECK(::write(child.input, lines.data(), lines.size()) == static_cast<ssize_t>(lines.size()));
  ::close(child.input);
  int status = 0;
  ::waitpid(child.pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST_CASE("seqsim restarts itself with huge pages for its allocator and keeps its input, unless told not to") {
#if defined(__SANITIZE_ADDRESS__)
  // Built with AddressSanitizer (as every target of the build is): its allocator ignores glibc's
  // tunables, and seqsim does not restart.
  WARN("built with AddressSanitizer: seqsim does not restart itself");
  return;
#endif
  std::string mode;
  std::getline(std::ifstream("/sys/kernel/mm/transparent_hugepage/enabled"), mode);
  if (mode.find("[madvise]") == std::string::npos) {
    WARN("the kernel's transparent huge pages are not in madvise mode (" << mode << "): nothing to test");
    return;
  }
  const std::string dir = test::fresh_directory("memory-settings");
  fs::create_directories(dir + "/frames");
  const auto paths = test::write_breathing_sequence(dir + "/frames", 3);

  // Asked for: the running image's environment holds the setting, and the run reads the paths
  // written to its standard input after the restart.
  Child plain = start_seqsim(dir + "/plain", "");
  CHECK(comes_to_hold(plain.pid, "\nGLIBC_TUNABLES=glibc.malloc.hugetlb=1", 20.0));
  CHECK(finish(plain, paths) == 0);
  CHECK(fs::exists(dir + "/plain/run.json"));

  // Other tunables are kept beside it.
  Child other = start_seqsim(dir + "/other", "glibc.malloc.arena_max=4");
  CHECK(comes_to_hold(other.pid, "glibc.malloc.hugetlb=1", 20.0));
  CHECK(environment_of(other.pid).find("\nGLIBC_TUNABLES=glibc.malloc.arena_max=4") != std::string::npos);
  CHECK(finish(other, paths) == 0);

  // Told not to: no restart with the setting changed.
  Child refused = start_seqsim(dir + "/refused", "glibc.malloc.hugetlb=0");
  CHECK_FALSE(comes_to_hold(refused.pid, "glibc.malloc.hugetlb=1", 2.0));
  CHECK(environment_of(refused.pid).find("\nGLIBC_TUNABLES=glibc.malloc.hugetlb=0\n") != std::string::npos);
  CHECK(finish(refused, paths) == 0);
  CHECK(fs::exists(dir + "/refused/run.json"));
}
