#include "vecusim/restbus/trace_recorder.hpp"

#include <chrono>
#include <fstream>

#include <nlohmann/json.hpp>

#include "trace_start.hpp"
#include "vecusim/results.hpp"

namespace vecusim::restbus {

std::string_view trace_file_name(trace::TraceFormat format) noexcept {
  switch (format) {
    case trace::TraceFormat::candump: return "can.log";
    case trace::TraceFormat::asc: return "can.asc";
    case trace::TraceFormat::blf: break;
  }
  return "can.blf";
}

trace::WallTime default_trace_start() noexcept {
  using namespace std::chrono;
  return trace::WallTime(sys_days(year(2026) / January / 1));
}

trace::TraceWriter& TraceFileSet::writer(trace::TraceFormat format, ResultFiles& results,
                                         const trace::TraceInfo& info) {
  for (Open& o : open_)
    if (o.format == format) return *o.writer;
  // ResultFiles opens every file in binary mode (BLF needs it; the text formats write '\n').
  std::ofstream& stream = results.open(trace_file_name(format));
  open_.push_back({format, &stream, trace::make_writer(format, stream, info)});
  return *open_.back().writer;
}

std::string TraceFileSet::close() noexcept {
  if (closed_) return {};
  closed_ = true;
  std::string first;
  for (Open& o : open_) {
    try {
      o.writer->close();
    } catch (const std::exception& e) {
      o.stream->setstate(std::ios::failbit);
      if (first.empty()) first = e.what();
    }
  }
  return first;
}

TraceRecorder::TraceRecorder(TraceOutput output, bus::CanBusComponent& bus, std::shared_ptr<TraceFileSet> files)
    : Component(name_for(bus.name())), output_(std::move(output)), bus_(&bus), files_(std::move(files)) {}

void TraceRecorder::initialize(ComponentContext& ctx) {
  if (ctx.results() == nullptr) return;  // a run without result files (vecusim check, tests)
  for (trace::TraceFormat f : output_.formats) writers_.push_back(&files_->writer(f, *ctx.results(), {output_.start}));
  bus_->bus().add_observer(bus::FrameHandler::member<&TraceRecorder::on_frame>(this));
  bus_->bus().medium().add_error_observer(bus::ErrorHandler::member<&TraceRecorder::on_error>(this));
}

// An error frame as the formats write one (an error frame record, no identifier or data), at
// the end of the error frame, as frames are written at their end (so that the records of a
// trace stay in time order across buses).
void TraceRecorder::on_error(const bus::BusError& e) {
  trace::TraceRecord r;
  r.time = e.frame.end;
  r.channel = output_.channel;
  r.direction = trace::Direction::rx;
  r.error_frame = true;
  r.frame_duration = e.frame.end - e.flag_start;
  r.bit_count = static_cast<std::uint32_t>(e.bits.total());
  for (trace::TraceWriter* w : writers_) w->write(r);
  ++records_;
}

void TraceRecorder::on_frame(const bus::Transmission& t) {
  trace::TraceRecord r;
  r.time = t.end;
  r.channel = output_.channel;
  r.frame = t.frame;
  r.direction = trace::Direction::rx;
  r.frame_duration = t.end - t.arbitration_start;
  r.bit_count = t.bits.total;
  for (trace::TraceWriter* w : writers_) w->write(r);
  ++records_;
}

void TraceRecorder::finish(ComponentContext&) noexcept {
  // The first recorder to finish completes every file of the run; frames have all ended.
  close_error_ = files_->close();
}

void TraceRecorder::report(nlohmann::json& summary) const {
  nlohmann::json j;
  j["files"] = nlohmann::json::array();
  for (trace::TraceFormat f : output_.formats) j["files"].push_back(trace_file_name(f));
  j["channel"] = output_.channel;
  j["start"] = format_utc(output_.start);
  j["records"] = records_;
  if (!close_error_.empty()) j["error"] = close_error_;
  summary["traces"][bus_->name()] = std::move(j);
}

}  // namespace vecusim::restbus
