// The trace hash: a 64-bit fingerprint of everything a run lets a user observe. Two runs
// with the same hash produced the same observable behaviour; the CLI prints it and
// summary.json records it, and tests compare it between runs and between kernels.
//
// What goes in, in dispatch order (each item tagged, so that items cannot alias):
//  - every signal sample: the commit time and the value bits of every output port (in
//    the order of their names, so that the order of declarations does not matter; inputs
//    only repeat outputs), at every macro-step boundary, whether or not the signal is
//    written to signals.csv;
//  - every CAN frame that ends on a bus: bus, sender, identifier and flags, DLC, payload,
//    queued / arbitration-start / end times;
//  - every event a component reports as observable (task overruns, drops, log messages
//    of plug-ins), through record().
// Wall-clock times and file paths never go in. The function is XXH3-64 (libxxhash) of the
// items one after another, each as its tag, (time,) size and bytes. Items are copied into a
// buffer of a few kilobytes and hashed a buffer at a time: a frame or a sample row costs a
// copy, not a call into the hash with its fixed cost. On x86 the library's dispatching
// update picks the widest vector unit at run time; the digest does not depend on it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "vecusim/time.hpp"

namespace vecusim {

class TraceHash {
 public:
  /// What kind of item is added; the tag is hashed before the item.
  enum class Tag : std::uint8_t { samples = 1, can_frame = 2, event = 3, can_error = 4 };

  TraceHash();
  ~TraceHash();
  TraceHash(const TraceHash&) = delete;
  TraceHash& operator=(const TraceHash&) = delete;

  void add(Tag tag, std::span<const std::byte> bytes) noexcept;
  /// The same item as add(tag, bytes) for `size` bytes that `write(out)` puts in place:
  /// it may write up to Capacity bytes at `out`, of which the first `size` count. An item
  /// made of fields, such as a CAN frame, then goes straight into the buffer: built
  /// elsewhere and copied, its small stores were read back by wide loads that cannot be
  /// forwarded from them, and a copy of varying size is a string instruction.
  template <std::size_t Capacity, class Write>
  void add_written(Tag tag, std::size_t size, Write&& write) noexcept {
    static_assert(head_size + Capacity <= buffer_size);
    std::byte* out = reserve(head_size + Capacity);
    const std::uint64_t head[2] = {static_cast<std::uint64_t>(tag), size};
    std::memcpy(out, head, head_size);
    write(out + head_size);
    buffered_ += head_size + size;
    ++items_;
  }
  /// An item that belongs to an instant: the time, then the bytes.
  void add(Tag tag, TimePoint time, std::span<const std::byte> bytes) noexcept;
  /// The same item as add(tag, time, bytes) with bytes = values[order[0]], values[order[1]],
  /// ...: gathered straight into the buffer, without a copy of its own.
  void add_gathered(Tag tag, TimePoint time, std::span<const std::uint64_t> values,
                    std::span<const std::uint32_t> order) noexcept;
  /// An observable event of a component: time, its name and a description.
  void record(TimePoint time, std::string_view source, std::string_view what) noexcept;

  std::uint64_t value() const noexcept;
  /// value() as 16 lower-case hex digits.
  std::string hex() const;
  std::uint64_t items() const noexcept { return items_; }

 private:
  void append(const void* bytes, std::size_t size) noexcept;
  void flush() const noexcept;
  /// Where `capacity` (<= buffer_size) more bytes can be written, after a flush if needed.
  std::byte* reserve(std::size_t capacity) noexcept {
    if (buffered_ + capacity > buffer_size) flush();
    return buffer_.get() + buffered_;
  }

  static constexpr std::size_t buffer_size = 4096;
  static constexpr std::size_t head_size = 2 * sizeof(std::uint64_t);  // tag, size
  void* state_;                                                        // XXH3_state_t, kept out of this header
  std::unique_ptr<std::byte[]> buffer_;
  // What is in buffer_ but not yet in state_; flushed by value() too, which is const
  // because it changes nothing observable.
  mutable std::size_t buffered_ = 0;
  std::uint64_t items_ = 0;
};

}  // namespace vecusim
