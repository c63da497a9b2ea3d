// Who is on the bus: this host's name and the default name of a person sending requests (the
// operator tools), for client ids, provenance and bag metadata.
#pragma once

#include <string>

namespace dvpf::transport {

/// gethostname(), or "" when it fails.
std::string host_name();

/// "$USER@host" ("operator@host" without $USER): who sends an operator tool's request when
/// --operator is not given.
std::string default_operator_name();

}  // namespace dvpf::transport
