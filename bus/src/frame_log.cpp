#include "frame_log.hpp"

#include "vecusim/csv_text.hpp"

namespace vecusim::bus {

std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\n\r") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

void FrameLogFile::open(ResultFiles& results) {
  if (out_ != nullptr) return;
  out_ = &results.open("can_frames.csv");
  *out_ << header << '\n';
}

void FrameLogFile::flush() {
  if (out_ != nullptr) out_->write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
  buffer_.clear();
}

FrameLog::FrameLog(FrameLogFile& file, const CanBus& bus) : file_(&file), bus_(&bus), bus_name_(csv_field(bus.name())) {}

void FrameLog::on_frame(const Transmission& t) {
  // Devices may attach during the run; names are looked up once per new device.
  while (senders_.size() < bus_->device_count())
    senders_.push_back(csv_field(const_cast<CanBus*>(bus_)->device(NodeIndex{static_cast<std::uint32_t>(senders_.size())}).name()));
  static constexpr char hex[] = "0123456789ABCDEF";
  const CanFrame& f = t.frame;
  fmt::memory_buffer& buffer = file_->buffer();
  auto out = fmt::appender(buffer);
  buffer.append(bus_name_.data(), bus_name_.data() + bus_name_.size());
  buffer.push_back(',');
  const std::string& sender = senders_[t.sender.value];
  buffer.append(sender.data(), sender.data() + sender.size());
  fmt::format_to(out, FMT_COMPILE(",0x{:X},{},{},{},{},"), f.id.value, f.id.extended ? 1 : 0, f.fd ? 1 : 0,
                 f.brs ? 1 : 0, f.dlc);
  for (std::uint8_t b : f.payload()) {
    buffer.push_back(hex[b >> 4]);
    buffer.push_back(hex[b & 15]);
  }
  buffer.push_back(',');
  append_seconds(buffer, t.queued.time_since_epoch());
  buffer.push_back(',');
  append_seconds(buffer, t.arbitration_start.time_since_epoch());
  buffer.push_back(',');
  append_seconds(buffer, t.end.time_since_epoch());
  fmt::format_to(out, FMT_COMPILE(",{},{},{}\n"), t.bits.total, t.bits.all_stuff(), t.attempts);
  file_->flush_if_full();
}

}  // namespace vecusim::bus
