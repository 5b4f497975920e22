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
#endif

#include "commands.hpp"
#include "seqsim/core/error.hpp"
#include "seqsim/pipeline/distributed_run.hpp"

namespace {

/// A frame's descriptors allocate and free blocks of one to thirty megabytes (eigenbases and their
/// Lanczos subspace, sample sets, voxel grids), frame after frame. By default glibc gives blocks
/// above its dynamic mmap threshold back to the kernel on free, and trims the heap above 128 KB
/// of free space, so each frame faults the same memory in again (page faults were 10% of a
/// default run's CPU time, docs/benchmarks.md). Blocks up to 32 MB (glibc's largest mmap
/// threshold) now come from the heap, and up to 256 MB of free heap is kept for the next frame.
/// The outputs are unchanged; GLIBC_TUNABLES settings are overridden.
void keep_freed_memory_for_reuse() {
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
}

}  // namespace

int main(int argc, char** argv) {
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
