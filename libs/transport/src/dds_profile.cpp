#include "pursuit/transport/dds_profile.hpp"

#include <arpa/inet.h>
#include <netdb.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "builtin_dds_profiles.hpp"  // generated from deploy/dds/*.xml
#include "pursuit/core/errors.hpp"

namespace pursuit::transport {

std::vector<std::string> BuiltinDdsProfileNames() {
  std::vector<std::string> names;
  for (const auto& p : kBuiltinDdsProfiles) names.emplace_back(p.name);
  return names;
}

namespace {

// "10.0.0.1" stays; "server.lab" becomes its first IPv4 address. Fast DDS 2.9 takes only
// literal addresses in a locator.
std::string ResolveIpv4(const std::string& host) {
  in_addr literal{};
  if (::inet_pton(AF_INET, host.c_str(), &literal) == 1) return host;
  addrinfo hints{};
  hints.ai_family = AF_INET;
  addrinfo* found = nullptr;
  if (::getaddrinfo(host.c_str(), nullptr, &hints, &found) != 0 || found == nullptr) {
    throw core::UsageError("PURSUIT_DISCOVERY_SERVER: cannot resolve host '" + host +
                           "' to an IPv4 address");
  }
  char text[INET_ADDRSTRLEN] = {};
  ::inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(found->ai_addr)->sin_addr, text,
              sizeof(text));
  ::freeaddrinfo(found);
  return text;
}

std::optional<std::string> Env(const std::string& name) {
  const char* value = std::getenv(name.c_str());
  if (value == nullptr) return std::nullopt;
  return std::string(value);
}

// "host[:port]" -> {address, port}.
std::pair<std::string, std::string> SplitServer(const std::string& server) {
  const auto colon = server.rfind(':');
  std::string host = colon == std::string::npos ? server : server.substr(0, colon);
  std::string port = colon == std::string::npos ? "11811" : server.substr(colon + 1);
  const bool numeric = !port.empty() && port.find_first_not_of("0123456789") == std::string::npos;
  if (host.empty() || !numeric || std::stoul(port) == 0 || std::stoul(port) > 65535) {
    throw core::UsageError("PURSUIT_DISCOVERY_SERVER='" + server +
                           "' is not accepted; expected host[:port], e.g. 10.0.0.1:11811");
  }
  return {ResolveIpv4(host), port};
}

}  // namespace

Lookup ProfileVariables(const std::string& participant_name) {
  return [participant_name](const std::string& name) -> std::optional<std::string> {
    if (name == "PURSUIT_PARTICIPANT") return participant_name;
    if (name == "PURSUIT_IDENTITY") return Env(name).value_or(participant_name);
    if (name == "PURSUIT_DISCOVERY_SERVER_ADDRESS" || name == "PURSUIT_DISCOVERY_SERVER_PORT") {
      if (auto explicit_value = Env(name)) return explicit_value;
      const auto server = Env("PURSUIT_DISCOVERY_SERVER");
      if (!server) return std::nullopt;
      const auto [address, port] = SplitServer(*server);
      return name == "PURSUIT_DISCOVERY_SERVER_ADDRESS" ? address : port;
    }
    return Env(name);
  };
}

std::string ExpandVariables(const std::string& text, const std::string& source,
                            const Lookup& lookup) {
  std::string out;
  size_t at = 0;
  for (;;) {
    const auto open = text.find("${", at);
    if (open == std::string::npos) break;
    const auto close = text.find('}', open);
    if (close == std::string::npos) {
      throw core::UsageError(source + ": '${' at offset " + std::to_string(open) +
                             " is not closed by '}'");
    }
    const std::string name = text.substr(open + 2, close - open - 2);
    const auto value = lookup(name);
    if (!value) {
      std::string hint;
      if (name.rfind("PURSUIT_DISCOVERY_SERVER", 0) == 0) {
        hint = " (set PURSUIT_DISCOVERY_SERVER=host[:port] to the discovery server)";
      } else if (name == "PURSUIT_SECURITY_DIR") {
        hint = " (make credentials with deploy/security/make-credentials.sh DIR, then set "
               "PURSUIT_SECURITY_DIR=DIR)";
      }
      throw core::UsageError(source + " needs the environment variable " + name + hint);
    }
    out.append(text, at, open - at);
    out += *value;
    at = close + 1;
  }
  out.append(text, at, std::string::npos);
  return out;
}

namespace {
// Every "file://PATH" the expanded profile names must exist: Fast DDS would only log that it
// cannot create the participant. (Fast DDS 2.9 takes no other form of file URI.)
void CheckNamedFiles(const DdsProfile& profile) {
  size_t at = 0;
  while ((at = profile.xml.find("file://", at)) != std::string::npos) {
    at += 7;
    const auto end = profile.xml.find_first_of("<\" \n", at);
    const std::string path = profile.xml.substr(at, end - at);
    if (!std::filesystem::is_regular_file(path)) {
      throw core::UsageError(profile.source + " names " + path +
                             ", which does not exist (credentials are made by "
                             "deploy/security/make-credentials.sh)");
    }
  }
}

DdsProfile Checked(DdsProfile profile, bool check_files) {
  if (check_files) CheckNamedFiles(profile);
  return profile;
}
}  // namespace

DdsProfile ResolveDdsProfile(const std::string& choice, const Lookup& lookup, bool check_files) {
  const std::string name = choice.empty() ? kDefaultDdsProfile : choice;
  for (const auto& p : kBuiltinDdsProfiles) {
    if (name == p.name) {
      const std::string source = "DDS profile '" + name + "' (deploy/dds/" + name + ".xml)";
      return Checked({name, source, ExpandVariables(p.xml, source, lookup)}, check_files);
    }
  }
  if (!std::filesystem::is_regular_file(name)) {
    throw core::UsageError("DDS profile '" + name + "' is neither a built-in profile (" +
                           core::JoinNames(BuiltinDdsProfileNames()) +
                           ") nor a readable XML file");
  }
  std::ifstream in(name);
  std::stringstream text;
  text << in.rdbuf();
  const std::string source = "DDS profile file " + name;
  return Checked({name, source, ExpandVariables(text.str(), source, lookup)}, check_files);
}

std::string DdsProfileFromEnvironment() {
  const auto value = Env(kDdsProfileEnv);
  return value && !value->empty() ? *value : kDefaultDdsProfile;
}

}  // namespace pursuit::transport
