#include "pursuit/sim/ode_handles.hpp"

#include <mutex>

namespace pursuit::sim::ode {

void EnsureInitialised() {
  static std::once_flag init_flag;
  std::call_once(init_flag, [] { dInitODE2(0); });
  // ODE keeps some data per thread; allocating it again on the same thread is harmless but we
  // do it once. dCloseODE is never called: the process owns ODE until it exits.
  thread_local bool thread_ready = false;
  if (!thread_ready) {
    dAllocateODEDataForThread(dAllocateMaskAll);
    thread_ready = true;
  }
}

}  // namespace pursuit::sim::ode
