// can-utils candump log ("candump -l", *.log), one frame per line:
//
//   (1767225600.010000) can0 18DAF110#021003 T      29-bit id (8 hex digits), Tx
//   (1767225600.020000) can0 7DF#R8 R               remote frame, DLC 8
//   (1767225600.040000) can1 456##1000102 R         CAN FD: "##", flags digit (1 BRS, 2 ESI), data
//   (1767225600.045000) can0 123#1122334455667788_C  classical frame with DLC 12 (8 bytes)
//   (1767225600.050000) can0 20000080#               error frame (CAN_ERR_FLAG in the id)
//
// The timestamp is absolute (seconds since the Unix epoch, microseconds). The direction
// field " R" / " T" is python-can's and can-utils' log2asc reads it; candump itself does not
// write it, so a line without it is a received frame. Error frames are written as python-can
// writes them (no data, no direction). Channel: "can<N>" is channel N; an interface name
// without a number gets one in order of appearance, from 0.
//
// The "_<DLC>" suffix is can-utils' form for a classical frame with DLC 9..F (8 data bytes);
// it is written only for those frames. python-can 4.1 (Debian 12) cannot read it: give such
// a trace to python-can as ASC or BLF, which hold the DLC in a field of its own.
#pragma once

#include <iosfwd>
#include <map>
#include <string>

#include "vecusim/trace/reader.hpp"
#include "vecusim/trace/writer.hpp"

namespace vecusim::trace {

class CandumpWriter final : public TraceWriter {
 public:
  CandumpWriter(std::ostream& out, const TraceInfo& info);
  void write(const TraceRecord& record) override;
  void close() override;
  std::uint64_t records() const noexcept override { return records_; }

 private:
  std::ostream* out_;
  TraceInfo info_;
  std::uint64_t records_ = 0;
  bool closed_ = false;
};

class CandumpReader final : public TraceReader {
 public:
  CandumpReader(std::istream& in, std::string source_name);
  bool next(TraceRecord& record) override;
  const TraceInfo& info() const noexcept override { return info_; }

 private:
  [[noreturn]] void fail(std::string_view message) const;
  std::uint16_t channel_of(std::string_view interface);

  std::istream* in_;
  std::string source_;
  std::uint64_t line_ = 0;
  TraceInfo info_;
  bool have_start_ = false;
  std::map<std::string, std::uint16_t, std::less<>> named_channels_;
};

}  // namespace vecusim::trace
