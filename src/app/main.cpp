// seqsim: the command line. Parses options into the library's config structs, calls the
// library, and turns any error into one clear line on stderr and a non-zero exit.

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <map>
#include <memory>
#include <string>
#include <vector>
#ifdef __GLIBC__
#include <malloc.h>
#include <unistd.h>

#include <fstream>
#endif

#include "commands.hpp"
#include "seqsim/core/error.hpp"
#include "seqsim/pipeline/distributed_run.hpp"

namespace {

/// A frame's descriptors allocate and free blocks of one to a hundred megabytes (eigenbases and
/// their Lanczos subspace, sample sets, voxel grids), frame after frame. By default glibc gives
/// blocks above its dynamic mmap threshold back to the kernel on free, and trims the heap above
/// 128 KB of free space, so each frame faults the same memory in again, 4 KB at a time (system
/// time, most of it these faults, was 7% of a default crane run's CPU time, docs/benchmarks.md).
/// Blocks up to 32 MB (glibc's largest mmap threshold) now come from the heap, and up to 256 MB
/// of free heap is kept for the next frame. Larger blocks (the Lanczos basis of a 42k-vertex
/// frame is 75 MB) are still mapped and returned, so that a long run's memory is not held by
/// blocks it no longer uses. The outputs are unchanged; GLIBC_TUNABLES settings are overridden.
void keep_freed_memory_for_reuse() {
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
}

/// Where the kernel gives transparent huge pages only to memory that asks for them (Debian's
/// default, "madvise"), glibc asks for them when started with glibc.malloc.hugetlb=1 in
/// GLIBC_TUNABLES, which it reads only at start-up. So seqsim starts itself again, once, with
/// that setting added: a mapped block then faults in 2 MB at a time (a default run on 10
/// elephant-gallop frames, 42k vertices: 88.3 -> 67.7 s wall, 4.3M -> 0.23M page faults; crane's
/// blocks are under 32 MB, and its time did not change beyond noise). Not done when
/// GLIBC_TUNABLES already names glibc.malloc.hugetlb (glibc.malloc.hugetlb=0 keeps the kernel's
/// 4 KB pages), under AddressSanitizer (its own allocator ignores glibc's tunables), or when the
/// program cannot be started again (it then goes on as it is).
void restart_with_huge_pages(char** argv) {
#if defined(__GLIBC__) && defined(__linux__) && !defined(__SANITIZE_ADDRESS__)
  const char* current = std::getenv("GLIBC_TUNABLES");
  const std::string before = current ? current : "";
  if (before.find("glibc.malloc.hugetlb") != std::string::npos) return;
  std::string mode;
  std::getline(std::ifstream("/sys/kernel/mm/transparent_hugepage/enabled"), mode);
  if (mode.find("[madvise]") == std::string::npos) return;  // "always" needs no asking, "never" refuses
  const std::string tunables = before + (before.empty() ? "" : ":") + "glibc.malloc.hugetlb=1";
  if (setenv("GLIBC_TUNABLES", tunables.c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);
  // Not restarted: go on with the environment as it was.
  if (current) setenv("GLIBC_TUNABLES", before.c_str(), 1);
  else unsetenv("GLIBC_TUNABLES");
#else
  (void)argv;
#endif
}

}  // namespace

int main(int argc, char** argv) {
  restart_with_huge_pages(argv);
  keep_freed_memory_for_reuse();
  // Started by mpirun (or srun): the processes share one run (docs/scaling.md).
  std::unique_ptr<seqsim::ProcessGroup> group;
  // srun without an MPI plugin starts every task as a process of its own: they would all run
  // the whole job into one directory.
  if (const char* tasks = std::getenv("SLURM_STEP_NUM_TASKS");
      tasks && std::getenv("SLURM_PROCID") && std::atoi(tasks) > 1 && !seqsim::ProcessGroup::launched_by_mpi()) {
    if (std::string(std::getenv("SLURM_PROCID")) == "0")
      std::fprintf(stderr, "seqsim: started by srun as %s tasks without MPI (no PMI in the environment): use srun "
                   "--mpi=pmix (or pmi2), or mpirun; see docs/scaling.md\n", tasks);
    return 2;
  }
  if (seqsim::ProcessGroup::launched_by_mpi()) {
    try {
      group = std::make_unique<seqsim::ProcessGroup>(argc, argv);
    } catch (const std::exception& error) {
      std::fprintf(stderr, "seqsim: %s\n", error.what());
      return 1;
    }
  }
  const bool shared = group && group->size() > 1;
  const bool speaks = !shared || group->rank() == 0;  // rank 0 reports what every rank would
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    // The subcommands on a finished run or of their own; anything else is a run.
    using Command = int (*)(const std::vector<std::string>&);
    static const std::map<std::string, Command> commands = {
        {"generate", seqsim::app::generate_command}, {"eval", seqsim::app::eval_command},
        {"transitions", seqsim::app::transitions_command}, {"plot", seqsim::app::plot_command},
        {"view", seqsim::app::view_command}, {"path", seqsim::app::path_command},
        {"export", seqsim::app::export_command}, {"perturb", seqsim::app::perturb_command},
        {"learn-fusion", seqsim::app::learn_fusion_command}};
    if (!args.empty())
      if (const auto command = commands.find(args.front()); command != commands.end()) {
        if (shared)
          throw seqsim::OptionError("seqsim " + args.front() + " is one process's work; only a run (seqsim FRAMES "
                                    "...) is shared among MPI processes: run it without mpirun");
        args.erase(args.begin());
        return command->second(args);
      }
    if (!args.empty() && args.front() == "run") args.erase(args.begin());
    return seqsim::app::run_command(args, argc, argv, group.get());
  } catch (const seqsim::OptionError& error) {
    // Options are the same on every rank, and so is their error: said once, and every rank ends.
    if (speaks) std::fprintf(stderr, "seqsim: %s\nTry 'seqsim --help'.\n", error.what());
    return 2;
  } catch (const std::exception& error) {
    // Other ranks may be waiting for this one: under MPI the whole job ends, naming the rank.
    if (shared) group->abort(1, error.what());
    std::fprintf(stderr, "seqsim: %s\n", error.what());
    return 1;
  }
}
