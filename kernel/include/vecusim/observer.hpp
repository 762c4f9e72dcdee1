// Observer: what watches a run from outside the simulation, added to a System before it
// initializes (System::add_observer). The recorders of signals.csv and signals.mf4 are
// observers (recording/), and a library user's own can be added the same way, without
// touching the kernel (README.md, "Observing a run").
//
// The system calls, in the kernel's global order:
//   start(system)        once, in System::initialize(), after the connections are made and
//                        before the components initialize: the signals are known;
//   sample(t, signals)   at each macro-step boundary t that is on the observer's interval,
//                        in the commit phase, after the connections copied their values
//                        (Jacobi) and the trace hash took the samples: the values every
//                        component sees at t;
//   event(t, who, what)  when a component traces an event (ComponentContext::trace: a task
//                        overrun, a vECU's log line, ...);
//   finish()             once, after the components' finish(), when the run has ended;
//   flush()              when the process is about to end abnormally: what the observer
//                        buffers goes to its file, as far as it can (never throws).
// Frames are observed on their bus (bus::CanBus::add_observer), in the bus's own types.
//
// An observer sees; it does not act: it must not write signals or schedule events (a
// stimulus is a component). Its cost is one virtual call at each of its sampling instants,
// none per signal.
#pragma once

#include <string_view>

#include "vecusim/time.hpp"

namespace vecusim {

class System;
class SignalStore;

class Observer {
 public:
  Observer() = default;
  virtual ~Observer() = default;
  Observer(const Observer&) = delete;
  Observer& operator=(const Observer&) = delete;

  /// False for an observer that needs no samples (it watches frames, or only the end of the
  /// run): the system then makes no call at each macro step.
  virtual bool samples() const { return true; }
  virtual void start(const System& /*system*/) {}
  virtual void sample(TimePoint /*t*/, const SignalStore& /*signals*/) {}
  virtual void event(TimePoint /*t*/, std::string_view /*component*/, std::string_view /*what*/) {}
  virtual void finish() {}
  virtual void flush() noexcept {}
};

}  // namespace vecusim
