#pragma once
// A static file server on the loopback interface, for `seqsim view --serve`.

#include <string>

namespace seqsim::app {

/// Serves \p directory's files on http://127.0.0.1:PORT/ until the process is stopped; \p port 0
/// lets the system choose. Prints the address to stdout once listening.
/// \throw Error when the port cannot be bound.
void serve_directory(const std::string& directory, int port);

}  // namespace seqsim::app
