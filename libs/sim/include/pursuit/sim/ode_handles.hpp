#pragma once
// RAII for ODE objects: every dWorldID, dSpaceID, dBodyID, dJointID, dGeomID and dJointGroupID
// is owned by a unique_ptr
// whose deleter destroys it. Declare owners in creation order (world, bodies, joints) so they are
// destroyed in reverse, before the world that holds them.

#include <ode/ode.h>

#include <memory>
#include <type_traits>

namespace pursuit::sim::ode {

// Initialises ODE once per process (dInitODE2, thread-safe) and allocates ODE's per-thread data
// for the calling thread. Call before creating any ODE object on a thread.
void EnsureInitialised();

// A world owns the threading implementation it steps with (MakeWorld).
struct WorldDeleter {
  dThreadingImplementationID threading = nullptr;
  void operator()(dWorldID world) const {
    dWorldDestroy(world);
    if (threading != nullptr) dThreadingFreeImplementation(threading);
  }
};
struct SpaceDeleter {
  void operator()(dSpaceID space) const { dSpaceDestroy(space); }
};
struct BodyDeleter {
  void operator()(dBodyID body) const { dBodyDestroy(body); }
};
struct JointDeleter {
  void operator()(dJointID joint) const { dJointDestroy(joint); }
};
struct GeomDeleter {
  void operator()(dGeomID geom) const { dGeomDestroy(geom); }
};
struct JointGroupDeleter {
  void operator()(dJointGroupID group) const { dJointGroupDestroy(group); }
};

using World = std::unique_ptr<std::remove_pointer_t<dWorldID>, WorldDeleter>;
using Space = std::unique_ptr<std::remove_pointer_t<dSpaceID>, SpaceDeleter>;
using Body = std::unique_ptr<std::remove_pointer_t<dBodyID>, BodyDeleter>;
using Joint = std::unique_ptr<std::remove_pointer_t<dJointID>, JointDeleter>;
using Geom = std::unique_ptr<std::remove_pointer_t<dGeomID>, GeomDeleter>;
using JointGroup = std::unique_ptr<std::remove_pointer_t<dJointGroupID>, JointGroupDeleter>;

// Each world steps with a self-threaded implementation of its own: without one, ODE steps every
// world with one default implementation shared by the process, and worlds stepped on two threads
// at once (a simulator's slots, services/simulator) failed ODE's assertions in it.
inline World MakeWorld() {
  EnsureInitialised();
  dThreadingImplementationID threading = dThreadingAllocateSelfThreadedImplementation();
  World world(dWorldCreate(), WorldDeleter{threading});
  dWorldSetStepThreadingImplementation(world.get(), dThreadingImplementationGetFunctions(threading),
                                       threading);
  return world;
}
inline Body MakeBody(dWorldID world) { return Body(dBodyCreate(world)); }
// A hinge in no joint group (destroyed individually by its owner).
inline Joint MakeHinge(dWorldID world) { return Joint(dJointCreateHinge(world, nullptr)); }
// A simple space that does not destroy its geoms (their owners do).
inline Space MakeSimpleSpace() {
  Space space(dSimpleSpaceCreate(nullptr));
  dSpaceSetCleanup(space.get(), 0);
  return space;
}
inline JointGroup MakeJointGroup() { return JointGroup(dJointGroupCreate(0)); }

}  // namespace pursuit::sim::ode
