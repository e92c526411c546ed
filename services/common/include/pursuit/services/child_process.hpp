#pragma once
// Local service processes for the embedded mode of `pursuit train` and `pursuit eval`: started
// with their output in a log file, stopped with SIGTERM (then SIGKILL) when the owner goes away.

#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

namespace pursuit::services {

class ChildProcess {
 public:
  // Starts `argv` (argv[0] is a path) with stdout and stderr appended to `log_file`.
  ChildProcess(const std::vector<std::string>& argv, const std::string& log_file);
  ~ChildProcess();
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&&) = delete;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t Pid() const { return pid_; }
  bool Running();
  // SIGTERM, wait up to `grace_s`, then SIGKILL. Returns the exit status (or -signal).
  int Stop(double grace_s = 5.0);
  // Waits up to `grace_s` for the process to end, then SIGKILL. Returns as Stop does.
  int WaitOrKill(double grace_s);
  // Waits up to `timeout_s` for the process to end by itself; its exit status, or nullopt.
  std::optional<int> Wait(double timeout_s);
  // Sends `signal` (e.g. SIGKILL, SIGSTOP) without waiting.
  void Signal(int signal);

 private:
  pid_t pid_ = -1;
  int status_ = 0;
  bool reaped_ = false;
};

// Stops every process of `children` at once: SIGTERM to all, then one shared grace period, then
// SIGKILL to those left. Stopping them one after another added their exit times up (4 services
// under AddressSanitizer took 4-5 s, past the 3 s a stop is allowed).
void StopAll(std::vector<ChildProcess*> children, double grace_s = 5.0);
void StopAll(std::vector<ChildProcess>& children, double grace_s = 5.0);

// Directory of the running executable, where the service binaries are installed beside it.
std::string ExecutableDirectory();

struct LocalServices {
  int simulators = 1;
  int slots = 2;
  int stepping_threads = 0;    // each simulator's --stepping-threads (0: its default)
  int lanes = 0;               // each simulator's --lanes (0: its default)
  int extracting_threads = 0;  // perception's --extracting-threads (0: its default)
  bool perception = true;
  bool learner = true;
  bool evaluator = true;
  std::vector<std::string> learner_args;  // e.g. --experiment <run>/config.yaml
};

struct ServiceCommand {
  std::string name;  // log name, e.g. simulator-0
  std::vector<std::string> argv;
  std::string log_file;
};

// The command lines of the services of `what` on `domain`, logs in `log_dir`/<name>.log.
std::vector<ServiceCommand> LocalServiceCommands(const LocalServices& what, int domain,
                                                 const std::string& log_dir,
                                                 const std::string& log_level);

// Starts the services of `what` on `domain`, logs in `log_dir`/<service>.log.
std::vector<ChildProcess> StartLocalServices(const LocalServices& what, int domain,
                                             const std::string& log_dir,
                                             const std::string& log_level);

}  // namespace pursuit::services
