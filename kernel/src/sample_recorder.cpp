#include "sample_recorder.hpp"

#include <algorithm>
#include <iterator>

#include "vecusim/csv_text.hpp"

namespace vecusim {

SampleRecorder::SampleRecorder(const SignalStore& store, std::vector<SignalId> columns, std::ostream& out)
    : store_(store), columns_(std::move(columns)), out_(out) {
  fmt::format_to(std::back_inserter(buffer_), "time_s");
  for (SignalId id : columns_) {
    fmt::format_to(std::back_inserter(buffer_), ",{}", store_.info(id).name);
    types_.push_back(store_.info(id).type);
  }
  last_.resize(columns_.size());
  buffer_.push_back('\n');
}

void SampleRecorder::sample(TimePoint t) {
  append_seconds(buffer_, t.time_since_epoch());
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    const std::uint64_t bits = store_.bits(columns_[i]);
    buffer_.push_back(',');
    LastText& last = last_[i];
    if (last.size != 0 && last.bits == bits) {
      buffer_.append(last.text, last.text + last.size);
      continue;
    }
    const std::size_t start = buffer_.size();
    switch (types_[i]) {
      case SignalType::real: append_number(buffer_, from_bits<double>(bits)); break;
      case SignalType::integer: append_number(buffer_, from_bits<std::int64_t>(bits)); break;
      case SignalType::boolean: buffer_.push_back(bits != 0 ? '1' : '0'); break;
    }
    // At most 24 characters ("-2.2250738585072014e-308"; an int64 takes 20).
    const std::size_t size = buffer_.size() - start;
    last.bits = bits;
    last.size = size <= sizeof last.text ? static_cast<std::uint8_t>(size) : 0;
    std::copy_n(buffer_.data() + start, last.size, last.text);
  }
  buffer_.push_back('\n');
  if (buffer_.size() > (1u << 16)) flush();
}

void SampleRecorder::flush() {
  out_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
  buffer_.clear();
}

}  // namespace vecusim
