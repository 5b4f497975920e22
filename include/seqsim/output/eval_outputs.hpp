#pragma once
/// \file
/// Writing what `seqsim eval` computed (evaluation/run_evaluation.hpp): groundtruth.npy,
/// roc/<descriptor>.csv, eval.json, and the table it prints. See docs/output-formats.md.

#include <string>

#include "seqsim/evaluation/run_evaluation.hpp"

namespace seqsim {

/// Writes groundtruth.npy, roc/<descriptor>.csv (threshold,tpr,fpr) and eval.json into the run
/// directory, each atomically, eval.json last. \throw OutputError.
void write_evaluation_outputs(const RunEvaluation& evaluation);

/// The human-readable summary `seqsim eval` prints.
std::string evaluation_table(const RunEvaluation& evaluation);

}  // namespace seqsim
