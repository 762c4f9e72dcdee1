// can_frames.csv: one line per frame that ended on a bus, written without allocating, and
// lines for every error frame.
//   bus,sender,id,extended,fd,brs,dlc,data,t_queued,t_arb_start,t_end,bits,stuff_bits,attempts,
//   kind,error,node,bit,tec,rec
// kind is "frame" or "error". An error frame has one line per node that took part, the first
// detector first: the destroyed frame's columns (t_end the end of the error frame, bits up to
// the error flag), then what that node detected, at which bit from SOF, and its counters
// after the error frame; a frame line leaves those columns empty.
// id is hexadecimal ("0x123"), data the payload as hex digits, times exact decimal seconds
// (as vecusim::format_seconds), stuff_bits the dynamic and (CAN FD) fixed stuff bits.
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "vecusim/bus/bus_error.hpp"
#include "vecusim/bus/can_bus.hpp"
#include "vecusim/results.hpp"

namespace vecusim::bus {

/// The one can_frames.csv of a run, shared by all buses of a scenario: lines of all buses
/// in the order their frames end.
class FrameLogFile {
 public:
  static constexpr const char* header =
      "bus,sender,id,extended,fd,brs,dlc,data,t_queued,t_arb_start,t_end,bits,stuff_bits,attempts,kind,error,node,"
      "bit,tec,rec";

  /// Opens the file the first time (and writes the header); later calls do nothing.
  void open(ResultFiles& results);
  bool is_open() const noexcept { return out_ != nullptr; }
  fmt::memory_buffer& buffer() noexcept { return buffer_; }
  void flush_if_full() {
    if (buffer_.size() > 60'000) flush();
  }
  void flush();

 private:
  std::ofstream* out_ = nullptr;
  fmt::memory_buffer buffer_;
};

/// One bus's lines.
class FrameLog {
 public:
  FrameLog(FrameLogFile& file, const CanBus& bus);
  void on_frame(const Transmission& t);
  void on_error(const BusError& e);

 private:
  void update_names();
  // The frame's columns up to `attempts`, with `end` and `bits` as given; returns the end.
  char* write_frame(char* p, const Transmission& t, TimePoint end, std::uint64_t bits);
  FrameLogFile* file_;
  const CanBus* bus_;
  std::vector<std::string> senders_;  // CSV-ready device names, by node index
  std::string bus_name_;
};

}  // namespace vecusim::bus
