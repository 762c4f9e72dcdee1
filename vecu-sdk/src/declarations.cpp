// The constructors of the members an application declares: each registers itself with the
// instance the application belongs to.
#include "instance.hpp"
#include "vecu/error.hpp"
#include "vecu/os.hpp"
#include "vecu/random.hpp"

namespace vecu {

detail::PortBase::PortBase(Application* owner, const char* name, std::uint32_t type, std::uint32_t direction,
                           std::uint64_t initial, const char* unit)
    : slot_(&local_), local_(initial) {
  owner->instance().add_port(*this, name, type, direction, initial, unit);
}

detail::ParameterBase::ParameterBase(Application* owner, const char* name, std::uint32_t type,
                                     std::uint64_t default_bits, const char* description)
    : bits_(default_bits) {
  owner->instance().add_param(*this, name, type, default_bits, description);
}

Task::Task(Application* owner, const char* name, TaskOptions options)
    : owner_(owner), index_(owner->instance().add_task(name, options.period, options.offset, options.priority)) {}

void Task::activate() { owner_->instance().activate_task(index_); }

Runnable::Runnable(Application* owner, Task& task, const char* name, void (Application::*function)()) : index_(0) {
  if (&task.owner() != owner)
    throw Error(VECU_E_PARAM, std::string("runnable '") + name + "' names another application's task");
  index_ = owner->instance().add_runnable(task.index(), name, owner, function);
}

Alarm::Alarm(Application* owner, const char* name, Task& task)
    : owner_(owner), index_(owner->instance().add_alarm(name, task.index())) {}

void Alarm::set_relative(Duration offset, Duration cycle) { owner_->instance().set_alarm(index_, offset, cycle); }
void Alarm::cancel() { owner_->instance().cancel_alarm(index_); }

RandomStream::RandomStream(Application* owner, const char* name)
    : owner_(owner), stream_(owner->instance().add_random_stream(name)) {}

std::uint64_t RandomStream::next() { return owner_->instance().random_next(stream_); }
double RandomStream::uniform() { return owner_->instance().random_uniform(stream_); }
double RandomStream::normal(double mean, double stddev) {
  return owner_->instance().random_normal(stream_, mean, stddev);
}

Duration Application::now() const { return instance_->now(); }
void Application::log(LogLevel level, std::string_view message) const { instance_->log(level, message); }
CanControllerState Application::can_state(std::uint32_t controller) const { return instance_->can_state(controller); }
void Application::request_can_recovery(std::uint32_t controller) { instance_->request_can_recovery(controller); }

}  // namespace vecu
