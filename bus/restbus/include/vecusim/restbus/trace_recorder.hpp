// Trace files written by a run: every frame that ends on a bus, written as it ends, into the
// run's result folder (through ResultFiles: temporary name, renamed when the run's files are
// committed).
//
//   [[bus]]
//   name = "chassis"
//   traces = ["candump", "asc", "blf"]      # formats this bus is written in
//   trace_channel = 0                      # default: the bus's position among the [[bus]] entries
//   trace_start = 2026-01-01T00:00:00Z     # TOML date-time of simulated t = 0 (default this one)
//
// One file per format for the whole run: can.log (candump), can.asc, can.blf. Every bus
// that asks for a format is in that format's file, as its own channel: trace_channel is the
// channel as trace records count it (from 0): candump interface "can<N>", ASC and BLF
// channel N + 1 (they count from 1), python-can's `channel` N for all three. Two buses in one
// file need different channels, and all buses of a run the same trace_start (one date per file).
//
// A record per frame: time = the frame's end (t_end of can_frames.csv: end of intermission),
// as an absolute date trace_start + t_end (candump and ASC keep microseconds, BLF
// nanoseconds); direction Rx (the view of a passive bus monitor); ASC and BLF also get
// the frame's duration on the wire (t_end - t_arb_start) and its bit count (intermission
// included). No wall clock is read anywhere: the same scenario writes the same bytes.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "vecusim/bus/bus_error.hpp"
#include "vecusim/bus/can_bus_component.hpp"
#include "vecusim/component.hpp"
#include "vecusim/trace/writer.hpp"

namespace vecusim::restbus {

/// The result file of a format: "can.log", "can.asc", "can.blf".
std::string_view trace_file_name(trace::TraceFormat format) noexcept;

/// The start date when a scenario gives none: 2026-01-01T00:00:00Z.
trace::WallTime default_trace_start() noexcept;

struct TraceOutput {
  std::vector<trace::TraceFormat> formats;  ///< each once
  std::uint16_t channel = 0;
  trace::WallTime start = default_trace_start();
};

/// The writers of one run, shared by the recorders of all its buses: a format's file is
/// opened by the first recorder that asks for it.
class TraceFileSet {
 public:
  TraceFileSet() = default;
  TraceFileSet(const TraceFileSet&) = delete;
  TraceFileSet& operator=(const TraceFileSet&) = delete;

  trace::TraceWriter& writer(trace::TraceFormat format, ResultFiles& results, const trace::TraceInfo& info);
  /// Completes every file (BLF writes its header now). Errors leave the stream failed, so
  /// that ResultFiles::commit() reports them; returns the first error's text, if any.
  std::string close() noexcept;

 private:
  struct Open {
    trace::TraceFormat format;
    std::ofstream* stream;
    std::unique_ptr<trace::TraceWriter> writer;
  };
  std::vector<Open> open_;
  bool closed_ = false;
};

/// Component "<bus>_traces": writes the frames of one bus.
class TraceRecorder final : public Component {
 public:
  static std::string name_for(std::string_view bus) { return std::string(bus) + "_traces"; }

  /// `files` is shared with the other recorders of the same system.
  TraceRecorder(TraceOutput output, bus::CanBusComponent& bus, std::shared_ptr<TraceFileSet> files);

  std::string kind() const override { return "trace writer"; }
  void configure(ComponentContext&) override {}
  void initialize(ComponentContext& ctx) override;
  void finish(ComponentContext& ctx) noexcept override;
  void report(nlohmann::json& summary) const override;

  const TraceOutput& output() const noexcept { return output_; }
  const std::string& bus_name() const noexcept { return bus_->name(); }
  const std::shared_ptr<TraceFileSet>& files() const noexcept { return files_; }
  std::uint64_t records() const noexcept { return records_; }

 private:
  void on_frame(const bus::Transmission& t);
  void on_error(const bus::BusError& e);

  TraceOutput output_;
  bus::CanBusComponent* bus_;
  std::shared_ptr<TraceFileSet> files_;
  std::vector<trace::TraceWriter*> writers_;  // this bus's formats, once the files are open
  std::uint64_t records_ = 0;
  std::string close_error_;
};

}  // namespace vecusim::restbus
