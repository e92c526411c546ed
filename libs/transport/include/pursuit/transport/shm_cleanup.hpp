#pragma once
// Fast DDS's shared-memory transport keeps one segment per participant ("fastrtps_<16 hex>") and
// one per listening port ("fastrtps_port<N>") in /dev/shm, each with a lock file ("<name>_el" or
// "<name>_sl") that its owner holds with flock() while it lives. A process killed with SIGKILL
// leaves them behind; a lock file that nobody holds marks a zombie (the rule of Fast DDS's own
// `fastdds shm clean`).
//
// Zombie *ports* are dangerous rather than wasteful. A process that starts on the dead one's
// participant id takes its port, and Fast DDS 2.9 then removes and recreates the zombie port's
// segment while live peers keep writing into the old one (fixed upstream later,
// eProsima/Fast-DDS#4728): the newcomer hears nobody over shared memory. A restarted learner
// never got a restore request. So participants choose an id whose ports have no lock file at
// all (ChooseParticipantId), and zombie ports are left in place; zombie participant segments
// (0.5 MiB each, never reused: their names are random) are removed.

#include <string>
#include <vector>

namespace pursuit::transport {

struct ShmCleanup {
  std::vector<std::string> removed;  // file names removed (segment and lock files)
  int zombies = 0;                   // participant segments whose owner is gone
  int in_use = 0;                    // participant segments still held by a live process
};

// Removes the zombie Fast DDS participant segments in `directory` (Linux: /dev/shm). Files of
// live processes are left alone, and so are lock files younger than `min_age_s`: a process that
// is starting creates its lock file an instant before it takes the lock, and services are often
// started together. Files that cannot be removed are skipped without error.
ShmCleanup CleanStaleSharedMemory(const std::string& directory = "/dev/shm",
                                  double min_age_s = 5.0);

// Whether the lock file at `path` is held by a live process (flock would block).
bool LockFileHeld(const std::string& path);

// The first participant id from `first` on (0-119, wrapping) on `domain` whose two unicast ports
// (Fast DDS's default port mapping: 7400 + 250 domain + 10 + 2 id, and + 1) have no
// shared-memory lock file in `directory`, live or zombie, and are free for UDP; -1 when there is
// none (then Fast DDS chooses, as by default). Processes start from different ids (their pid) so
// that services started together rarely pick the same one; when they do, Fast DDS moves the
// second to another port, as it always does for a busy port.
int ChooseParticipantId(int domain, const std::string& directory = "/dev/shm", int first = 0);

}  // namespace pursuit::transport
