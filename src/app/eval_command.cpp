// TEMPORARY: replaced by the evaluation module's eval command in this same change.
#include "commands.hpp"
#include "seqsim/core/error.hpp"
namespace seqsim::app {
int eval_command(const std::vector<std::string>&) { throw OptionError("eval: not built yet"); }
}  // namespace seqsim::app
