#include "frame_log.hpp"

#include <algorithm>
#include <cstring>

#include "vecusim/csv_text.hpp"

namespace vecusim::bus {

void FrameLogFile::open(ResultFiles& results) {
  if (out_ != nullptr) return;
  out_ = &results.open("can_frames.csv");
  *out_ << header << '\n';
}

void FrameLogFile::flush() {
  if (out_ != nullptr) out_->write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
  buffer_.clear();
}

FrameLog::FrameLog(FrameLogFile& file, const CanBus& bus)
    : file_(&file), bus_(&bus), bus_name_(csv_field(bus.name())) {}

void FrameLog::update_names() {
  // Devices may attach during the run; names are looked up once per new device.
  while (senders_.size() < bus_->device_count())
    senders_.push_back(
        csv_field(const_cast<CanBus*>(bus_)->device(NodeIndex{static_cast<std::uint32_t>(senders_.size())}).name()));
}

char* FrameLog::write_frame(char* p, const Transmission& t, TimePoint end, std::uint64_t bits) {
  static constexpr char hex[] = "0123456789ABCDEF";
  const CanFrame& f = t.frame;
  const std::string& sender = senders_[t.sender.value];
  p = std::copy(bus_name_.begin(), bus_name_.end(), p);
  *p++ = ',';
  p = std::copy(sender.begin(), sender.end(), p);
  std::memcpy(p, ",0x", 3);
  p = write_hex(p + 3, f.id.value);
  const char flags[6] = {',', f.id.extended ? '1' : '0', ',', f.fd ? '1' : '0', ',', f.brs ? '1' : '0'};
  std::memcpy(p, flags, sizeof flags);
  p += sizeof flags;
  *p++ = ',';
  p = write_number(p, std::uint64_t{f.dlc});
  *p++ = ',';
  for (std::uint8_t b : f.payload()) {
    *p++ = hex[b >> 4];
    *p++ = hex[b & 15];
  }
  *p++ = ',';
  p = write_seconds(p, t.queued.time_since_epoch());
  *p++ = ',';
  p = write_seconds(p, t.arbitration_start.time_since_epoch());
  *p++ = ',';
  p = write_seconds(p, end.time_since_epoch());
  *p++ = ',';
  p = write_number(p, bits);
  *p++ = ',';
  p = write_number(p, std::uint64_t{t.bits.all_stuff()});
  *p++ = ',';
  return write_number(p, std::uint64_t{t.attempts});
}

// The row is written into room for its longest form: the names, 128 hex digits of data,
// and the numbers and commas, none longer than max_number_text.
void FrameLog::on_frame(const Transmission& t) {
  update_names();
  const std::string& sender = senders_[t.sender.value];
  fmt::memory_buffer& buffer = file_->buffer();
  const std::size_t start = buffer.size();
  buffer.resize(start + bus_name_.size() + sender.size() + 2 * 64 + 24 * (max_number_text + 1));
  char* p = write_frame(buffer.data() + start, t, t.end, t.bits.total);
  static constexpr char tail[] = ",frame,,,,,\n";
  std::memcpy(p, tail, sizeof tail - 1);
  p += sizeof tail - 1;
  buffer.resize(static_cast<std::size_t>(p - buffer.data()));
  file_->flush_if_full();
}

void FrameLog::on_error(const BusError& e) {
  update_names();
  // The first detector first, then the others in node order.
  auto row = [&](const NodeErrorView& v) {
    const std::string& node = senders_[v.node.value];
    fmt::memory_buffer& buffer = file_->buffer();
    const std::size_t start = buffer.size();
    buffer.resize(start + bus_name_.size() + 2 * node.size() + 2 * 64 + 32 * (max_number_text + 1));
    char* p = write_frame(buffer.data() + start, e.frame, e.frame.end, static_cast<std::uint64_t>(e.bit + 1));
    std::memcpy(p, ",error,", 7);
    p += 7;
    const char* kind = to_string(v.kind);
    p = std::copy(kind, kind + std::strlen(kind), p);
    *p++ = ',';
    p = std::copy(node.begin(), node.end(), p);
    *p++ = ',';
    p = write_number(p, static_cast<std::uint64_t>(v.bit));
    *p++ = ',';
    p = write_number(p, std::uint64_t{v.transmit_errors});
    *p++ = ',';
    p = write_number(p, std::uint64_t{v.receive_errors});
    *p++ = '\n';
    buffer.resize(static_cast<std::size_t>(p - buffer.data()));
  };
  row(e.nodes[e.first_detector.value]);
  for (const NodeErrorView& v : e.nodes)
    if (v.took_part && v.node != e.first_detector) row(v);
  file_->flush_if_full();
}

}  // namespace vecusim::bus
