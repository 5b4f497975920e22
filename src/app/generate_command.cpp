// TEMPORARY: replaced by the sequences module's generate command in this same change.
#include "commands.hpp"
#include "seqsim/core/error.hpp"
namespace seqsim::app {
int generate_command(const std::vector<std::string>&) { throw OptionError("generate: not built yet"); }
}  // namespace seqsim::app
