// The driver interfaces: what an arm driver and a SAH hand driver offer the
// controller. A driver is a plain object with these member functions
//
//   HalStatus transition(Transition t) noexcept;
//   LifecycleState lifecycle() const noexcept;
//   HalStatus info(DeviceInfo* out) const noexcept;
//   HalStatus read(State* out) noexcept;          // ArmState / HandState
//   HalStatus write(const Command* cmd) noexcept; // ArmCommand / HandCommand
//
// Templates call them directly (static dispatch). Code that cannot be a
// template over the driver type (the C firmware API's one static context)
// binds them into a DriverTable: four plain function pointers and a context
// pointer, one indirect call per device per cycle, no virtual dispatch.
//
// read(): Ok (fresh values), NoReply (nothing new this cycle; *out keeps the
// last good values), DriverFault (in Fault: *out filled for diagnosis),
// WrongState (unconfigured / finalized: *out untouched), InvalidArgument (null).
// write(): Ok, NoReply, InvalidCommand / OutOfLimits (rejected, the device
// holds its last accepted setpoint), WrongState (not Active), DriverFault,
// InvalidArgument (null, wrong joint count).
#pragma once

#include "handplan/hal/devices.hpp"
#include "handplan/hal/lifecycle.hpp"
#include "handplan/hal/status.hpp"

namespace handplan::hal {

template <class State, class Command>
struct DriverTable {
  using StateType = State;
  using CommandType = Command;

  // Not noexcept-typed, so functions declared in C headers can be bound too
  // (the core is built without exceptions either way).
  void* self = nullptr;
  HalStatus (*transition)(void* self, Transition t) = nullptr;
  LifecycleState (*lifecycle)(const void* self) = nullptr;
  HalStatus (*info)(const void* self, DeviceInfo* out) = nullptr;
  HalStatus (*read)(void* self, State* out) = nullptr;
  HalStatus (*write)(void* self, const Command* cmd) = nullptr;

  bool valid() const noexcept {
    return self != nullptr && transition != nullptr && lifecycle != nullptr && info != nullptr &&
           read != nullptr && write != nullptr;
  }
};

using ArmDriverTable = DriverTable<ArmState, ArmCommand>;
using HandDriverTable = DriverTable<HandState, HandCommand>;

// Binds a driver object (which must outlive the table) into a table.
template <class State, class Command, class Driver>
DriverTable<State, Command> make_driver_table(Driver& d) noexcept {
  DriverTable<State, Command> t;
  t.self = &d;
  t.transition = [](void* s, Transition tr) noexcept { return static_cast<Driver*>(s)->transition(tr); };
  t.lifecycle = [](const void* s) noexcept { return static_cast<const Driver*>(s)->lifecycle(); };
  t.info = [](const void* s, DeviceInfo* out) noexcept { return static_cast<const Driver*>(s)->info(out); };
  t.read = [](void* s, State* out) noexcept { return static_cast<Driver*>(s)->read(out); };
  t.write = [](void* s, const Command* c) noexcept { return static_cast<Driver*>(s)->write(c); };
  return t;
}
template <class Driver>
ArmDriverTable make_arm_driver_table(Driver& d) noexcept { return make_driver_table<ArmState, ArmCommand>(d); }
template <class Driver>
HandDriverTable make_hand_driver_table(Driver& d) noexcept { return make_driver_table<HandState, HandCommand>(d); }

// The e-stop input (a safety relay's read-back, a digital input).
struct EStopInput {
  void* self = nullptr;
  HalStatus (*read)(void* self, bool* pressed) = nullptr;
  bool valid() const noexcept { return self != nullptr && read != nullptr; }
};

template <class Source>
EStopInput make_estop_input(Source& s) noexcept {
  EStopInput in;
  in.self = &s;
  in.read = [](void* p, bool* pressed) noexcept { return static_cast<Source*>(p)->read_estop(pressed); };
  return in;
}

}  // namespace handplan::hal
