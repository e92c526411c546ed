#pragma once
// RAII for the ODE objects the snake world adds to ode_handles.hpp: geoms and joint groups.

#include <ode/ode.h>

#include <memory>
#include <type_traits>

#include "ode_handles.hpp"

namespace pursuit::sim::ode {

struct GeomDeleter {
  void operator()(dGeomID geom) const { dGeomDestroy(geom); }
};
struct JointGroupDeleter {
  void operator()(dJointGroupID group) const { dJointGroupDestroy(group); }
};

using Geom = std::unique_ptr<std::remove_pointer_t<dGeomID>, GeomDeleter>;
using JointGroup = std::unique_ptr<std::remove_pointer_t<dJointGroupID>, JointGroupDeleter>;

// A simple space that does not destroy its geoms (their owners do).
inline Space MakeSimpleSpace() {
  Space space(dSimpleSpaceCreate(nullptr));
  dSpaceSetCleanup(space.get(), 0);
  return space;
}
inline JointGroup MakeJointGroup() { return JointGroup(dJointGroupCreate(0)); }

}  // namespace pursuit::sim::ode
