#include "can_attachment.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "host_state.hpp"
#include "vecusim/error.hpp"

namespace vecusim::vecu {
namespace {

Vecu_CanFrame to_abi(const bus::CanFrame& f) noexcept {
  Vecu_CanFrame out{};
  out.struct_size = sizeof(Vecu_CanFrame);
  out.id = f.id.value;
  out.flags = (f.id.extended ? VECU_CAN_EXTENDED : 0u) | (f.fd ? VECU_CAN_FD : 0u) | (f.brs ? VECU_CAN_BRS : 0u) |
              (f.remote ? VECU_CAN_RTR : 0u) | (f.esi ? VECU_CAN_ESI : 0u);
  out.dlc = f.dlc;
  std::copy_n(f.data.begin(), f.length(), out.data);
  return out;
}

bus::CanFrame from_abi(const Vecu_CanFrame& f) noexcept {
  bus::CanFrame out;
  out.id = {f.id, (f.flags & VECU_CAN_EXTENDED) != 0};
  out.fd = (f.flags & VECU_CAN_FD) != 0;
  out.brs = (f.flags & VECU_CAN_BRS) != 0;
  out.remote = (f.flags & VECU_CAN_RTR) != 0;
  out.esi = (f.flags & VECU_CAN_ESI) != 0;
  out.dlc = f.dlc;
  std::copy_n(f.data, out.length(), out.data.begin());
  return out;
}

}  // namespace

CanAttachment::CanAttachment(HostState& host, std::uint32_t index, CanControllerSettings settings)
    : host_(&host), index_(index), settings_(std::move(settings)) {}

void CanAttachment::attach(bus::CanBusComponent& bus, const std::vector<bus::CanId>& accepted,
                           std::shared_ptr<ExactValueStore> exact_values) {
  bus::DeviceOptions o;
  o.on_receive = bus::FrameHandler::member<&CanAttachment::on_receive>(this);
  o.on_confirm = bus::FrameHandler::member<&CanAttachment::on_confirm>(this);
  o.on_error_state = bus::ErrorStateHandler::member<&CanAttachment::on_error_state>(this);
  o.single_shot = settings_.single_shot;
  o.recovery = settings_.recovery_on_request ? bus::BusOffRecovery::on_request : bus::BusOffRecovery::automatic;
  for (bus::CanId id : accepted) o.filters.push_back(bus::AcceptanceFilter::exact(id));
  if (o.filters.empty())  // an empty list accepts everything; this one matches no identifier
    o.filters.push_back({0xFFFF'FFFFu, 0xFFFF'FFFFu, bus::AcceptanceFilter::Format::any});
  if (settings_.layer == CanControllerSettings::Layer::protocol) {
    o.layer = bus::Layer::protocol;
    o.queue.order = settings_.fifo ? bus::QueueOrder::fifo : bus::QueueOrder::priority;
    o.queue.capacity = settings_.queue_size;
  } else {
    o.layer = bus::Layer::driver;
    o.source = bus::FrameSource::member<&CanAttachment::next_frame>(this);
    using K = bus::MessageSelector::Kind;
    constexpr K kinds[] = {K::any, K::id, K::highest, K::lowest};
    o.selector.kind = kinds[static_cast<int>(settings_.selector)];
    o.selector.id = {settings_.selector_id, settings_.selector_extended};
  }
  fd_ = bus.bus().config().fd;
  exact_ = std::move(exact_values);
  nic_ = &bus.attach(host_->vecu_name, std::move(o));
}

Vecu_Status CanAttachment::write(const Vecu_CanFrame& frame, std::string& why) {
  if (settings_.layer != CanControllerSettings::Layer::protocol) {
    why = fmt::format("can_write: the controller on '{}' is at the driver layer (use can_request_transmission)",
                      settings_.bus);
    return VECU_E_STATE;
  }
  if (frame.struct_size < VECU_CAN_FRAME_BASE_SIZE) {
    why = "can_write: the frame's struct_size is smaller than any SDK's";
    return VECU_E_PARAM;
  }
  try {
    const bus::CanFrame wire = from_abi(frame);
    const std::uint64_t tag = keep_exact(frame);  // 0 when the frame brings no exact values
    std::uint64_t removed = 0;
    const auto result = nic_->add(wire, tag, &removed);
    exact_->release(removed);
    if (result == bus::TransmitQueue::Push::dropped_newest || result == bus::TransmitQueue::Push::dropped_oldest) {
      ++dropped_;
      why = fmt::format("can_write: the transmit queue on '{}' is full", settings_.bus);
      return result == bus::TransmitQueue::Push::dropped_newest ? VECU_E_LIMIT : VECU_OK;
    }
  } catch (const std::exception& e) {
    why = fmt::format("can_write: {}", e.what());
    return VECU_E_PARAM;
  }
  return VECU_OK;
}

Vecu_Status CanAttachment::request_transmission(std::string& why) {
  if (settings_.layer != CanControllerSettings::Layer::driver) {
    why = fmt::format("can_request_transmission: the controller on '{}' is at the protocol layer (use can_write)",
                      settings_.bus);
    return VECU_E_STATE;
  }
  nic_->request_transmission();
  return VECU_OK;
}

void CanAttachment::plugin_failed(const char* what, Vecu_Status status) const {
  const char* message = api_->last_error(instance_);
  const std::string text = message != nullptr && *message != '\0' ? message : fmt::format("status {}", status);
  throw Error::in_component(host_->vecu_name, host_->ctx->now(),
                            fmt::format("{} on '{}': {}", what, settings_.bus, text));
}

std::uint64_t CanAttachment::keep_exact(const Vecu_CanFrame& frame) {
  if (frame.struct_size < sizeof(Vecu_CanFrame) || frame.exact_count == 0 || frame.exact == nullptr) return 0;
  return exact_->put({frame.exact, frame.exact_count});
}

void CanAttachment::on_receive(const bus::Transmission& t) {
  Vecu_CanFrame frame = to_abi(t.frame);
  if (t.user != 0) {
    const auto values = exact_->find(t.user);
    frame.exact_count = static_cast<std::uint32_t>(values.size());
    frame.exact = values.empty() ? nullptr : values.data();
  }
  const Vecu_Status s = api_->rx_indication(instance_, index_, &frame, t.end.time_since_epoch().count());
  if (s != VECU_OK) plugin_failed("rx indication", s);
}

void CanAttachment::on_confirm(const bus::Transmission& t) {
  exact_->release(t.user);  // every receiver has had the frame
  const Vecu_CanFrame frame = to_abi(t.frame);
  const Vecu_Status s = api_->tx_confirmation(instance_, index_, &frame, t.end.time_since_epoch().count());
  if (s != VECU_OK) plugin_failed("tx confirmation", s);
}

namespace {

Vecu_CanErrorState to_abi(bus::ErrorState state, int transmit_errors, int receive_errors) {
  constexpr std::uint32_t states[] = {VECU_CAN_ERROR_ACTIVE, VECU_CAN_ERROR_PASSIVE, VECU_CAN_BUS_OFF};
  return {sizeof(Vecu_CanErrorState), states[static_cast<int>(state)], static_cast<std::uint32_t>(transmit_errors),
          static_cast<std::uint32_t>(receive_errors)};
}

}  // namespace

void CanAttachment::on_error_state(const bus::ErrorStateChange& change) {
  // A plug-in of an earlier SDK has no such function: its controller changes state all the same.
  if (api_->struct_size < sizeof(Vecu_PluginApi) || api_->can_error_state_changed == nullptr) return;
  const Vecu_CanErrorState state = to_abi(change.state, change.transmit_errors, change.receive_errors);
  const Vecu_Status s =
      api_->can_error_state_changed(instance_, index_, &state, change.time.time_since_epoch().count());
  if (s != VECU_OK) plugin_failed("CAN error state indication", s);
}

Vecu_Status CanAttachment::error_state(Vecu_CanErrorState& state, std::string& /*why*/) const {
  if (nic_ == nullptr) {
    state = to_abi(bus::ErrorState::active, 0, 0);
    return VECU_OK;
  }
  state = to_abi(nic_->error_state(), nic_->transmit_error_count(), nic_->receive_error_count());
  return VECU_OK;
}

Vecu_Status CanAttachment::request_recovery(std::string& why) {
  if (nic_ == nullptr) {
    why = "can_request_recovery: the controller is not on a bus";
    return VECU_E_STATE;
  }
  nic_->request_recovery();
  return VECU_OK;
}

bool CanAttachment::next_frame(bus::MessageSelector selector, bus::CanFrame& frame, TimePoint& queued,
                               std::uint64_t& user) {
  constexpr std::uint32_t kinds[] = {VECU_SELECT_ANY, VECU_SELECT_ID, VECU_SELECT_HIGHEST, VECU_SELECT_LOWEST};
  const Vecu_CanSelector s{sizeof(Vecu_CanSelector), kinds[static_cast<int>(selector.kind)], selector.id.value,
                           selector.id.extended ? VECU_CAN_EXTENDED : 0u};
  Vecu_CanFrame out{};
  out.struct_size = sizeof(Vecu_CanFrame);
  Vecu_TimeNs when = queued.time_since_epoch().count();
  std::uint32_t available = 0;
  const Vecu_Status status = api_->get_next_message(instance_, index_, &s, &out, &when, &available);
  if (status != VECU_OK) plugin_failed("get_next_message", status);
  if (available == 0) return false;
  frame = from_abi(out);
  queued = TimePoint{Duration{when}};
  user = keep_exact(out);
  return true;
}

}  // namespace vecusim::vecu
