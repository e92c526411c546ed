// DDS profiles (transport/dds_profile.hpp): the built-in ones, a user's file, ${NAME}
// substitution and its errors, and the discovery server's address.
#include "pursuit/transport/dds_profile.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

#include "pursuit/core/errors.hpp"

namespace pursuit::transport {
namespace {

Lookup From(std::map<std::string, std::string> values) {
  return [values](const std::string& name) -> std::optional<std::string> {
    auto it = values.find(name);
    if (it == values.end()) return std::nullopt;
    return it->second;
  };
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(DdsProfile, EveryBuiltinProfileNamesItsParticipantProfile) {
  const auto vars = From({{"PURSUIT_DISCOVERY_SERVER_ADDRESS", "10.0.0.1"},
                          {"PURSUIT_DISCOVERY_SERVER_PORT", "11811"},
                          {"PURSUIT_SECURITY_DIR", "/nowhere"},
                          {"PURSUIT_IDENTITY", "pursuit-learner"}});
  for (const auto& name : BuiltinDdsProfileNames()) {
    const DdsProfile p = ResolveDdsProfile(name, vars, /*check_files=*/false);
    EXPECT_EQ(p.name, name);
    EXPECT_NE(p.xml.find("profile_name=\"pursuit\""), std::string::npos) << name;
    EXPECT_EQ(p.xml.find("${"), std::string::npos) << name << " kept a variable";
  }
  EXPECT_EQ(ResolveDdsProfile("", vars).name, "local");
}

TEST(DdsProfile, UdpTurnsSharedMemoryOff) {
  const std::string xml = ResolveDdsProfile("udp", From({})).xml;
  EXPECT_NE(xml.find("<useBuiltinTransports>false</useBuiltinTransports>"), std::string::npos);
  EXPECT_NE(xml.find("<type>UDPv4</type>"), std::string::npos);
}

TEST(DdsProfile, TheDiscoveryClientTakesTheServerFromTheEnvironment) {
  const std::string xml =
      ResolveDdsProfile("discovery-client", From({{"PURSUIT_DISCOVERY_SERVER_ADDRESS", "10.7.0.3"},
                                                  {"PURSUIT_DISCOVERY_SERVER_PORT", "12000"}}))
          .xml;
  EXPECT_NE(xml.find("<address>10.7.0.3</address>"), std::string::npos);
  EXPECT_NE(xml.find("<port>12000</port>"), std::string::npos);
  const std::string missing = ErrorOf([] { ResolveDdsProfile("discovery-client", From({})); });
  EXPECT_NE(missing.find("deploy/dds/discovery-client.xml"), std::string::npos) << missing;
  EXPECT_NE(missing.find("PURSUIT_DISCOVERY_SERVER"), std::string::npos) << missing;
}

TEST(DdsProfile, TheServerVariableIsSplitIntoAddressAndPort) {
  ::setenv("PURSUIT_DISCOVERY_SERVER", "127.0.0.1:12345", 1);
  const Lookup vars = ProfileVariables("pursuit-learner");
  EXPECT_EQ(vars("PURSUIT_DISCOVERY_SERVER_ADDRESS"), "127.0.0.1");
  EXPECT_EQ(vars("PURSUIT_DISCOVERY_SERVER_PORT"), "12345");
  EXPECT_EQ(vars("PURSUIT_PARTICIPANT"), "pursuit-learner");
  ::setenv("PURSUIT_DISCOVERY_SERVER", "localhost", 1);  // a name, and the default port
  EXPECT_EQ(vars("PURSUIT_DISCOVERY_SERVER_ADDRESS"), "127.0.0.1");
  EXPECT_EQ(vars("PURSUIT_DISCOVERY_SERVER_PORT"), "11811");
  ::setenv("PURSUIT_DISCOVERY_SERVER", "10.0.0.1:port", 1);
  EXPECT_NE(ErrorOf([&] { vars("PURSUIT_DISCOVERY_SERVER_PORT"); }).find("host[:port]"),
            std::string::npos);
  ::unsetenv("PURSUIT_DISCOVERY_SERVER");
  EXPECT_EQ(vars("PURSUIT_DISCOVERY_SERVER_ADDRESS"), std::nullopt);
}

TEST(DdsProfile, TheSecureProfileNamesTheIdentitysCredentialsAndChecksThem) {
  const auto dir = std::filesystem::temp_directory_path() / "pursuit-dds-profile-credentials";
  std::filesystem::create_directories(dir / "pursuit-learner");
  for (const char* f : {"ca.pem", "governance.p7s", "permissions.p7s", "pursuit-learner/cert.pem",
                        "pursuit-learner/key.pem"}) {
    std::ofstream(dir / f) << "x";
  }
  ::unsetenv("PURSUIT_IDENTITY");
  ::setenv("PURSUIT_SECURITY_DIR", dir.c_str(), 1);
  const DdsProfile p = ResolveDdsProfile("secure", ProfileVariables("pursuit-learner"));
  EXPECT_NE(p.xml.find("file://" + dir.string() + "/pursuit-learner/cert.pem"), std::string::npos);
  // Another participant's identity has no credentials there: the error names the file.
  const std::string e = ErrorOf([] { ResolveDdsProfile("secure", ProfileVariables("pursuit-eval")); });
  EXPECT_NE(e.find("pursuit-eval/cert.pem"), std::string::npos) << e;
  EXPECT_NE(e.find("make-credentials.sh"), std::string::npos) << e;
  ::unsetenv("PURSUIT_SECURITY_DIR");
  const std::string unset = ErrorOf([] { ResolveDdsProfile("secure", ProfileVariables("x")); });
  EXPECT_NE(unset.find("PURSUIT_SECURITY_DIR"), std::string::npos) << unset;
  std::filesystem::remove_all(dir);
}

TEST(DdsProfile, AUsersFileIsReadAndExpanded) {
  const auto path = std::filesystem::temp_directory_path() / "pursuit-dds-profile-test.xml";
  std::ofstream(path) << "<dds><profiles><participant profile_name=\"pursuit\"><rtps><name>"
                         "${WHO}</name></rtps></participant></profiles></dds>";
  const DdsProfile p = ResolveDdsProfile(path.string(), From({{"WHO", "me"}}));
  EXPECT_NE(p.xml.find("<name>me</name>"), std::string::npos);
  const std::string missing = ErrorOf([&] { ResolveDdsProfile(path.string(), From({})); });
  EXPECT_NE(missing.find(path.string()), std::string::npos) << missing;
  EXPECT_NE(missing.find("WHO"), std::string::npos) << missing;
  std::filesystem::remove(path);
}

TEST(DdsProfile, AnUnknownNameListsTheBuiltinProfiles) {
  const std::string e = ErrorOf([] { ResolveDdsProfile("udpp", From({})); });
  EXPECT_NE(e.find("'udpp'"), std::string::npos) << e;
  EXPECT_NE(e.find("local, udp, discovery-client, secure"), std::string::npos) << e;
}

TEST(DdsProfile, AnUnclosedVariableIsAnError) {
  const std::string e = ErrorOf([] { ExpandVariables("a ${B", "test.xml", From({})); });
  EXPECT_NE(e.find("test.xml"), std::string::npos) << e;
  EXPECT_EQ(ExpandVariables("x${A}y${A}", "t", From({{"A", "1"}})), "x1y1");
}

}  // namespace
}  // namespace pursuit::transport
