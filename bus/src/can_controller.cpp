// The controller's side of arbitration. offer() and replace_candidate() are forced inline:
// they are most of the work per queued frame and per won arbitration.
#include "vecusim/bus/can_controller.hpp"

namespace vecusim::bus {

CanController::CanController(Medium& medium, NodeIndex index, Layer layer, TransmitQueue& queue, FrameSource source,
                             MessageSelector selector, bool single_shot, BusOffRecovery recovery) noexcept
    : medium_(&medium),
      queue_(&queue),
      index_(index),
      driver_(layer == Layer::driver),
      source_(source),
      selector_(selector),
      single_shot_(single_shot),
      confinement_(recovery) {}

[[gnu::always_inline]] inline void CanController::offer(QueuedFrame* frame, bool after_win) noexcept {
  candidate_ = frame;
  if (frame != nullptr) {
    frame->candidate = true;
    frame->joined = medium_->arbitrations();
    if (after_win)
      medium_->offer_after_win(frame->key);
    else
      medium_->offer(index_, frame->key);
  } else if (after_win) {
    medium_->withdraw_after_win();
  } else {
    medium_->withdraw(index_);
  }
}

void CanController::refresh_candidate() noexcept {
  QueuedFrame* front = best_frame();
  // The same frame is still offered (a frame was queued behind it): nothing to do. A slot
  // that was freed and reused does not hold the same frame: its `candidate` flag was cleared.
  if (front == candidate_ && (front == nullptr || front->candidate)) return;
  replace_candidate(front);
}

[[gnu::always_inline]] inline void CanController::replace_candidate(QueuedFrame* front) noexcept {
  QueuedFrame* old = candidate_;
  // A frame pushed back by a better one keeps the arbitrations it took part in.
  if (old != nullptr && old != front && old->candidate && old->ticket != 0) {
    old->attempts += static_cast<std::uint32_t>(medium_->arbitrations() - old->joined);
    old->candidate = false;
  }
  offer(front);
}

void CanController::queue_changed() {
  refresh_candidate();
  medium_->request_arbitration();
}

void CanController::queued_at_front() {
  if (special_ != 0) [[unlikely]]
    refresh_candidate();
  else
    replace_candidate(&queue_->front());
  medium_->request_arbitration();
}

void CanController::request_fetch() {
  wants_fetch_ = true;
  if (!buffer_full_ && !in_fetch_list_) {
    in_fetch_list_ = true;
    medium_->request_fetch(index_);
  }
  medium_->request_arbitration();
}

void CanController::transmit(Transmission& out, std::uint64_t arbitrations) noexcept {
  QueuedFrame& q = *candidate_;
  out.frame = q.frame;
  out.sender = index_;
  out.queued = q.queued;
  out.attempts = q.attempts + static_cast<std::uint32_t>(arbitrations - q.joined);
  out.user = q.user;
  out.bits = q.bits;
  if (&q == &retry_) {
    retry_full_ = false;
    retry_.candidate = false;
    update_special();
  } else if (driver_) {
    buffer_full_ = false;
    buffer_.candidate = false;
    buffer_.ticket = 0;
  } else {
    queue_->pop_front();
  }
  offer(best_frame(), true);  // the winner is gone: whatever comes next is a new candidate
}

bool CanController::ask_source(CanFrame& frame, TimePoint& queued, std::uint64_t& user) {
  in_fetch_list_ = false;
  if (buffer_full_ || !wants_fetch_) return false;
  if (source_.function(source_.context, selector_, frame, queued, user)) return true;
  wants_fetch_ = false;
  return false;
}

void CanController::load_buffer(const CanFrame& frame, TimePoint queued, std::uint64_t user, FrameBits bits) noexcept {
  buffer_ = QueuedFrame{frame, queued, arbitration_key(frame), ++buffer_.ticket, 0, 0, false, user, bits};
  buffer_full_ = true;
  refresh_candidate();
}

void CanController::confirmed() {
  ++sent_;
  if (driver_) request_fetch();
}

// ---- error handling -------------------------------------------------------------------------

QueuedFrame* CanController::special_frame() noexcept {
  if (hold_ != 0) return nullptr;
  if (driver_) return buffer_full_ ? &buffer_ : nullptr;
  // A destroyed frame competes with the queue as it would inside the controller: first in
  // FIFO order, else by priority (before a queued frame of the same key: it is older).
  if (queue_->empty() || queue_->config().order == QueueOrder::fifo) return &retry_;
  QueuedFrame& front = queue_->front();
  return front.key < retry_.key ? &front : &retry_;
}

bool CanController::retransmit(const Transmission& t) noexcept {
  if (single_shot_) {
    ++abandoned_;
    if (driver_) request_fetch();
    return false;
  }
  QueuedFrame& slot = driver_ ? buffer_ : retry_;
  const std::uint64_t ticket = slot.ticket + 1;
  slot = QueuedFrame{t.frame, t.queued, arbitration_key(t.frame), ticket, t.attempts, 0, false, t.user, t.bits};
  if (driver_)
    buffer_full_ = true;
  else
    retry_full_ = true;
  update_special();
  refresh_candidate();
  medium_->request_arbitration();
  return true;
}

void CanController::drop_candidate() noexcept {
  QueuedFrame* q = candidate_;
  if (q == nullptr) return;
  ++abandoned_;
  q->candidate = false;
  if (q == &retry_) {
    retry_full_ = false;
    update_special();
  } else if (driver_) {
    buffer_full_ = false;
    buffer_.ticket = 0;
  } else {
    queue_->pop_front();
  }
  replace_candidate(best_frame());  // also when nothing is left: the medium must hear of it
  if (driver_) request_fetch();
}

void CanController::hold(Hold reason) noexcept {
  hold_ = static_cast<std::uint8_t>(hold_ | reason);
  update_special();
  refresh_candidate();
}

void CanController::release(Hold reason) {
  hold_ = static_cast<std::uint8_t>(hold_ & ~reason);
  update_special();
  refresh_candidate();
  medium_->request_arbitration();
}

}  // namespace vecusim::bus
