#include "pursuit/services/child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace pursuit::services {

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const std::string& log_file) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_file.c_str(),
                                   O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  // The child learns who started it, so that it can end with its parent (see main_support).
  std::vector<std::string> env_strings;
  for (char** e = environ; *e != nullptr; ++e) {
    if (std::strncmp(*e, "PURSUIT_PARENT_PID=", 19) != 0) env_strings.emplace_back(*e);
  }
  env_strings.push_back("PURSUIT_PARENT_PID=" + std::to_string(::getpid()));
  std::vector<char*> env;
  env.reserve(env_strings.size() + 1);
  for (auto& e : env_strings) env.push_back(e.data());
  env.push_back(nullptr);
  // Its own process group: a Ctrl-C in the terminal reaches only the parent, which can still
  // talk to its services (e.g. `pursuit train` writes a last checkpoint) before stopping them.
  // The child still ends with the parent (PR_SET_PDEATHSIG, see main_support).
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  const int rc = posix_spawn(&pid_, args[0], &actions, &attr, args.data(), env.data());
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(rc));
  }
}

ChildProcess::ChildProcess(ChildProcess&& other) noexcept
    : pid_(other.pid_), status_(other.status_), reaped_(other.reaped_) {
  other.pid_ = -1;
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 && !reaped_) Stop(3.0);
}

bool ChildProcess::Running() {
  if (pid_ <= 0 || reaped_) return false;
  const pid_t r = ::waitpid(pid_, &status_, WNOHANG);
  if (r == pid_) reaped_ = true;
  return !reaped_;
}

int ChildProcess::Stop(double grace_s) {
  if (pid_ <= 0) return 0;
  if (Running()) ::kill(pid_, SIGTERM);
  return WaitOrKill(grace_s);
}

int ChildProcess::WaitOrKill(double grace_s) {
  if (pid_ <= 0) return 0;
  if (Running()) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
    while (Running() && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (Running()) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &status_, 0);
      reaped_ = true;
    }
  }
  if (WIFEXITED(status_)) return WEXITSTATUS(status_);
  if (WIFSIGNALED(status_)) return -WTERMSIG(status_);
  return 0;
}

std::optional<int> ChildProcess::Wait(double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (Running()) {
    if (std::chrono::steady_clock::now() > until) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (WIFEXITED(status_)) return WEXITSTATUS(status_);
  if (WIFSIGNALED(status_)) return -WTERMSIG(status_);
  return 0;
}

void ChildProcess::Signal(int signal) {
  if (pid_ > 0 && !reaped_) ::kill(pid_, signal);
}

void StopAll(std::vector<ChildProcess*> children, double grace_s) {
  for (ChildProcess* c : children) c->Signal(SIGTERM);
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
  for (ChildProcess* c : children) {
    const double left =
        std::chrono::duration<double>(until - std::chrono::steady_clock::now()).count();
    c->WaitOrKill(std::max(0.0, left));  // not Stop: a second SIGTERM means "now" to a service
  }
}

void StopAll(std::vector<ChildProcess>& children, double grace_s) {
  std::vector<ChildProcess*> all;
  for (auto& c : children) all.push_back(&c);
  StopAll(std::move(all), grace_s);
}

std::string ExecutableDirectory() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return ".";
  return exe.parent_path().string();
}

std::vector<ServiceCommand> LocalServiceCommands(const LocalServices& what, int domain,
                                                 const std::string& log_dir,
                                                 const std::string& log_level) {
  const std::string bin = ExecutableDirectory();
  const std::string d = std::to_string(domain);
  std::vector<ServiceCommand> commands;
  const auto add = [&](const std::string& program, const std::string& name,
                       const std::vector<std::string>& extra) {
    std::vector<std::string> argv{bin + "/" + program, "--domain", d, "--log-level", log_level};
    argv.insert(argv.end(), extra.begin(), extra.end());
    commands.push_back({name, argv, log_dir + "/" + name + ".log"});
  };
  for (int i = 0; i < what.simulators; ++i) {
    std::vector<std::string> extra{"--slots", std::to_string(what.slots)};
    if (what.stepping_threads > 0) {
      extra.insert(extra.end(), {"--stepping-threads", std::to_string(what.stepping_threads)});
    }
    if (what.lanes > 0) extra.insert(extra.end(), {"--lanes", std::to_string(what.lanes)});
    add("pursuit-simulator", "simulator-" + std::to_string(i), extra);
  }
  if (what.perception) {
    std::vector<std::string> extra;
    if (what.extracting_threads > 0) {
      extra = {"--extracting-threads", std::to_string(what.extracting_threads)};
    }
    add("pursuit-perception", "perception", extra);
  }
  if (what.learner) add("pursuit-learner", "learner", what.learner_args);
  if (what.evaluator) add("pursuit-evaluator", "evaluator", {});
  return commands;
}

std::vector<ChildProcess> StartLocalServices(const LocalServices& what, int domain,
                                             const std::string& log_dir,
                                             const std::string& log_level) {
  std::filesystem::create_directories(log_dir);
  std::vector<ChildProcess> children;
  for (const auto& c : LocalServiceCommands(what, domain, log_dir, log_level)) {
    children.emplace_back(c.argv, c.log_file);
  }
  return children;
}

}  // namespace pursuit::services
