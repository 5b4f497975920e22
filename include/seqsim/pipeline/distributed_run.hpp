#pragma once
/// \file
/// One run shared by the processes of an MPI job (`mpirun -np P seqsim ...`), with the outputs of
/// the single-process run, bit for bit.
///
/// How the work is split (docs/scaling.md):
/// 1. Rank 0 fixes the frame list (reading standard input to its end first, when the paths come
///    from there) and reads the run's first frame that reads; both are broadcast, and every rank
///    builds the run context (units, reference frame) from that one mesh. Rank 0 describes that
///    frame first and broadcasts the run-level products it made (dictionaries, templates), which
///    the other ranks take instead of making them.
/// 2. Each rank reads and describes a contiguous block of the frames (rank r the r-th of P
///    near-equal blocks, in input order) with the usual flow graph and its own threads.
/// 3. The frames' records and vectors are exchanged (every rank receives every vector, float32,
///    exactly as features.npy stores them), and every rank takes the frames in input order as the
///    single-process run's serial stage does (on_error, the memory limit, matrix rows).
/// 4. Dense: each rank measures its share of the lower triangle's rows (bands of rows with
///    near-equal pair counts) and sends them to rank 0. Exact --neighbors: each rank finds the
///    lists of a share of the rows, each row against every other (exact_neighbor_rows), and sends
///    them to rank 0. Approximate --neighbors: rank 0 runs the search itself, as one process
///    would (its graph is built in row order).
/// 5. Rank 0 assembles the RunResult that run_sequence would have given; only rank 0 writes.

#include <memory>
#include <string>

#include "seqsim/pipeline/run.hpp"

namespace seqsim {

/// The processes of the MPI job this process belongs to. MPI is initialised by the constructor
/// and finalised by the destructor; make one per process, in main().
class ProcessGroup {
 public:
  /// Whether this build of seqsim has MPI.
  static bool available();
  /// Whether this process was started by an MPI launcher (mpirun, mpiexec, srun): the
  /// launchers' variables in the environment (OMPI_COMM_WORLD_SIZE, PMI_SIZE, PMIX_RANK).
  static bool launched_by_mpi();

  /// Initialises MPI. \throw Error when the build has no MPI.
  ProcessGroup(int& argc, char**& argv);
  ~ProcessGroup();
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  /// Whether rank 0 may have the other ranks' progress sent to it while their threads work
  /// (MPI gave at least MPI_THREAD_SERIALIZED).
  bool threads_may_call() const { return threads_may_call_; }

  /// Ends every process of the job with exit status \p code (MPI_Abort), after \p message on
  /// stderr (prefixed with this rank) when it is not empty.
  [[noreturn]] void abort(int code, const std::string& message) const;
  /// Rank 0's \p text, on every rank.
  std::string broadcast(std::string text) const;

 private:
  int rank_ = 0, size_ = 1;
  bool threads_may_call_ = false;
};

/// run_sequence over the processes of \p group (see the file comment). Collective: every rank
/// calls it with the same config, except that path_stream is read on rank 0 only, show_progress
/// counts on rank 0 only (the progress of the whole job is drawn there), and feature_rows is
/// called on rank 0 only. config.threads are each rank's threads. Not for a continued run
/// (config.continuation). On rank 0 the result run_sequence(config) would give (timings and
/// pair counts aside; RunResult::processes = P); on the other ranks an empty result.
/// An error on any rank after the start ends the whole job (ProcessGroup::abort), naming the rank.
RunResult run_sequence_distributed(const RunConfig& config, const ProcessGroup& group);

}  // namespace seqsim
