#pragma once
// The Fast DDS XML profile a process runs under: one of the profiles shipped in deploy/dds/
// (built into the binaries, so a moved binary keeps them) or a user's own XML file. Chosen by
// the option --dds-profile of every command and service, which sets PURSUIT_DDS_PROFILE so that
// the services a command starts run under the same profile.
//
// A profile's text may name environment variables as ${NAME}; they are filled in before Fast DDS
// reads it (Fast DDS 2.9 has no such substitution), and a missing one is a usage error that
// names the profile and the variable.

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace pursuit::transport {

inline constexpr const char* kDdsProfileEnv = "PURSUIT_DDS_PROFILE";
inline constexpr const char* kDefaultDdsProfile = "local";
// Every profile names its participant profile so.
inline constexpr const char* kParticipantProfileName = "pursuit";

struct DdsProfile {
  std::string name;    // "local", "udp", ... or the file's path
  std::string source;  // where the text came from, for messages
  std::string xml;     // with every ${NAME} filled in
};

// The names of the built-in profiles, in the order --help lists them.
std::vector<std::string> BuiltinDdsProfileNames();

using Lookup = std::function<std::optional<std::string>(const std::string& name)>;

// The environment, plus what Pursuit derives for the profiles: PURSUIT_DISCOVERY_SERVER_ADDRESS
// and _PORT from PURSUIT_DISCOVERY_SERVER ("host[:port]", port 11811 by default, a host name
// resolved to IPv4), PURSUIT_PARTICIPANT, the participant's name ("pursuit-simulator"), and
// PURSUIT_IDENTITY, the DDS Security identity ($PURSUIT_IDENTITY, else the participant's name).
Lookup ProfileVariables(const std::string& participant_name);

// Replaces each ${NAME} in `text` by lookup(NAME). Throws core::UsageError naming `source` and
// the variable when one is unset, or when a ${ is not closed.
std::string ExpandVariables(const std::string& text, const std::string& source,
                            const Lookup& lookup);

// `choice` is a built-in name or a path to an XML file; "" means kDefaultDdsProfile. Throws
// core::UsageError when it is neither (listing the built-in names), a variable is missing, or
// (with `check_files`) a file://PATH the profile names, such as a certificate, does not exist.
DdsProfile ResolveDdsProfile(const std::string& choice, const Lookup& lookup,
                             bool check_files = true);

// $PURSUIT_DDS_PROFILE, or kDefaultDdsProfile.
std::string DdsProfileFromEnvironment();

}  // namespace pursuit::transport
