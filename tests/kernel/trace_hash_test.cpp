// The trace hash is XXH3-64 of its items' byte stream, as trace_hash.hpp documents: each
// item as its tag, (time,) size and bytes, as 64-bit little-endian words and raw bytes.
// The expected values here are XXH3 of a stream built by hand, in one call.
#include <array>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <xxhash.h>

#include "vecusim/trace_hash.hpp"

namespace vecusim {
namespace {

class Stream {
 public:
  void word(std::uint64_t w) { bytes(&w, sizeof w); }
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    data_.insert(data_.end(), b, b + n);
  }
  std::uint64_t hash() const { return XXH3_64bits(data_.data(), data_.size()); }

 private:
  std::vector<unsigned char> data_;
};

TimePoint at_ns(std::int64_t ns) { return TimePoint{Duration{ns}}; }

TEST(TraceHash, IsXxh3OfTheItemsAsDocumented) {
  TraceHash h;
  Stream s;
  const std::string frame = "\x01\x02\x03";
  h.add(TraceHash::Tag::can_frame, std::as_bytes(std::span(frame)));
  s.word(2);
  s.word(3);
  s.bytes(frame.data(), 3);

  const std::uint64_t sample[2] = {0x1122334455667788u, 42};
  h.add(TraceHash::Tag::samples, at_ns(1'000'000), std::as_bytes(std::span(sample)));
  s.word(1);
  s.word(1'000'000);
  s.word(16);
  s.bytes(sample, 16);

  h.record(at_ns(7), "ecu", "overrun");
  s.word(3);
  s.word(7);
  s.word(3);
  s.word(7);
  s.bytes("ecu", 3);
  s.bytes("overrun", 7);

  EXPECT_EQ(h.items(), 3u);
  EXPECT_EQ(h.value(), s.hash());
  EXPECT_EQ(h.value(), s.hash()) << "value() changes nothing";
}

TEST(TraceHash, ItemsAcrossAndLargerThanTheBufferHashAsOneStream) {
  TraceHash h;
  Stream s;
  std::vector<std::uint64_t> big(1500);  // 12 000 bytes: more than the 4 KiB buffer
  std::iota(big.begin(), big.end(), 1);
  for (int round = 0; round < 40; ++round) {
    const std::uint64_t small[3] = {static_cast<std::uint64_t>(round), 5, 6};
    h.add(TraceHash::Tag::samples, at_ns(round), std::as_bytes(std::span(small)));
    s.word(1);
    s.word(static_cast<std::uint64_t>(round));
    s.word(24);
    s.bytes(small, 24);
    if (round % 10 == 3) {
      h.add(TraceHash::Tag::event, std::as_bytes(std::span(big)));
      s.word(3);
      s.word(big.size() * 8);
      s.bytes(big.data(), big.size() * 8);
    }
  }
  EXPECT_EQ(h.value(), s.hash());
}

TEST(TraceHash, AnItemWrittenInPlaceIsTheItemOfItsFirstSizeBytes) {
  // 200 items of 0..110 bytes, each written as a whole 110-byte block (the bytes past the
  // size vary, and must not count), interleaved with ordinary items, across several
  // buffer flushes.
  TraceHash h;
  Stream s;
  std::array<std::byte, 110> block{};
  for (int round = 0; round < 200; ++round) {
    for (std::size_t i = 0; i < block.size(); ++i) block[i] = static_cast<std::byte>(round * 31 + i * 7);
    const std::size_t size = static_cast<std::size_t>(round * 13) % (block.size() + 1);
    h.add_written<110>(TraceHash::Tag::can_frame, size,
                       [&](std::byte* out) { std::memcpy(out, block.data(), block.size()); });
    s.word(2);
    s.word(size);
    s.bytes(block.data(), size);
    const std::uint64_t word = static_cast<std::uint64_t>(round);
    h.add(TraceHash::Tag::event, std::as_bytes(std::span(&word, 1)));
    s.word(3);
    s.word(8);
    s.word(word);
  }
  EXPECT_EQ(h.items(), 400u);
  EXPECT_EQ(h.value(), s.hash());
}

TEST(TraceHash, GatheredValuesAreTheSameItemAsTheirBytes) {
  std::vector<std::uint64_t> values(700);  // 5 600 bytes gathered: crosses a buffer flush
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = 0x9E3779B97F4A7C15u * (i + 1);
  std::vector<std::uint32_t> order(values.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::uint32_t>((i * 389) % order.size());

  TraceHash gathered;
  TraceHash copied;
  Stream s;
  for (int round = 0; round < 5; ++round) {
    const std::span<const std::uint32_t> part = std::span(order).first(round == 2 ? 3 : order.size());
    gathered.add_gathered(TraceHash::Tag::samples, at_ns(round), values, part);
    std::vector<std::uint64_t> bytes;
    for (std::uint32_t k : part) bytes.push_back(values[k]);
    copied.add(TraceHash::Tag::samples, at_ns(round), std::as_bytes(std::span(bytes)));
    s.word(1);
    s.word(static_cast<std::uint64_t>(round));
    s.word(bytes.size() * 8);
    s.bytes(bytes.data(), bytes.size() * 8);
  }
  gathered.add_gathered(TraceHash::Tag::samples, at_ns(9), values, {});
  copied.add(TraceHash::Tag::samples, at_ns(9), {});
  s.word(1);
  s.word(9);
  s.word(0);

  EXPECT_EQ(gathered.items(), 6u);
  EXPECT_EQ(gathered.value(), s.hash());
  EXPECT_EQ(copied.value(), s.hash());
}

}  // namespace
}  // namespace vecusim
