// The bus's [[check]] kinds: reading their keys, and the checks at run time.
#include "vecusim/bus/bus_checks.hpp"

#include <algorithm>
#include <map>

#include <fmt/format.h>

#include "vecusim/bus/bus_error.hpp"
#include "vecusim/bus/can_bus_component.hpp"
#include "vecusim/system.hpp"
#include "scenario_lookup.hpp"

namespace vecusim::bus {
namespace {

using detail::find_bus;
using detail::find_node;
using detail::id_text;

// A check that sees every frame of its bus as it ends, and each macro step.
class FrameCheck : public SampledCheck {
 public:
  FrameCheck(TimeWindow window, CheckRecord& record, CanBusComponent& bus)
      : SampledCheck(window, record, false), bus_(bus) {
    bus.bus().add_observer(FrameHandler::member<&FrameCheck::on_frame>(this));
  }

 protected:
  virtual void frame(const Transmission& t) = 0;
  /// Which frames frame() gets: by default those that end in the window.
  virtual bool accepts(const Transmission& t) const { return window().contains(t.end); }
  CanBusComponent& bus() noexcept { return bus_; }

 private:
  void on_frame(const Transmission& t) {
    if (accepts(t)) frame(t);
  }
  CanBusComponent& bus_;
};

// can-response and can-deadline: each frame's response time against a bound per identifier.
class ResponseBound final : public FrameCheck {
 public:
  ResponseBound(TimeWindow window, CheckRecord& record, CanBusComponent& bus, std::map<std::uint64_t, Duration> bounds,
                std::string bound_name)
      : FrameCheck(window, record, bus),
        bounds_(std::move(bounds)),
        flat_(bounds_.begin(), bounds_.end()),
        bound_name_(std::move(bound_name)) {}

 private:
  static std::uint64_t key(CanId id) noexcept { return (std::uint64_t{id.extended} << 32) | id.value; }
  void frame(const Transmission& t) override {
    // A search of a few identifiers (mostly one), every frame: a flat list beats the map.
    const std::uint64_t k = key(t.frame.id);
    const auto bound = std::find_if(flat_.begin(), flat_.end(), [k](const auto& b) { return b.first == k; });
    if (bound == flat_.end()) return;
    ++frames_;
    const Duration response = t.response_time();
    if (response > worst_) {
      worst_ = response;
      worst_at_ = t.end;
      worst_id_ = t.frame.id;
    }
    if (response > bound->second)
      record().violated(t.end,
                        fmt::format("frame {} took {} from queued ({} s) to its end, {} {}", id_text(t.frame.id),
                                    format(response), format_seconds(t.queued), bound_name_, format(bound->second)));
  }
  void settle(std::optional<TimePoint> /*last*/) override {
    if (frames_ == 0) {
      std::vector<std::string> ids;
      for (const auto& [k, bound] : bounds_)
        ids.push_back(id_text(CanId{static_cast<std::uint32_t>(k), (k >> 32) != 0}));
      record().violated(window().from, fmt::format("no frame of {} ended in the window", fmt::join(ids, ", ")));
      return;
    }
    record().set_measured(fmt::format("{} frame{}, max response {} ({} at {} s)", frames_, frames_ == 1 ? "" : "s",
                                      format(worst_), id_text(worst_id_), format_seconds(worst_at_)));
  }

  std::map<std::uint64_t, Duration> bounds_;
  std::vector<std::pair<std::uint64_t, Duration>> flat_;  // bounds_, to search at each frame
  std::string bound_name_;
  std::uint64_t frames_ = 0;
  Duration worst_{0};
  TimePoint worst_at_{};
  CanId worst_id_{};
};

// can-drops: the drops the medium keeps with their times, read at the end of the run.
class NoDrops final : public SampledCheck {
 public:
  NoDrops(TimeWindow window, CheckRecord& record, CanBusComponent& bus, std::optional<CanId> id)
      : SampledCheck(window, record, false), bus_(bus), id_(id) {}

 private:
  void settle(std::optional<TimePoint> /*last*/) override {
    const Medium& medium = bus_.bus().medium();
    for (const Medium::Drop& d : medium.drops())
      if (window().contains(d.at) && (!id_ || d.id == *id_))
        record().violated(d.at, fmt::format("a frame {} was dropped by a full transmit queue", id_text(d.id)));
    if (medium.drops().size() == Medium::max_recorded_drops)
      record().set_measured(fmt::format("{} frames dropped on the bus in all; the times of the first {} are kept",
                                        bus_.bus().dropped(), Medium::max_recorded_drops));
    else if (record().violations() == 0)
      record().set_measured("no frame dropped");
  }

  CanBusComponent& bus_;
  std::optional<CanId> id_;
};

// can-error-state: the nodes' histories, read at the end of the run.
class ErrorStates final : public SampledCheck {
 public:
  ErrorStates(TimeWindow window, CheckRecord& record, CanBusComponent& bus, std::optional<NodeIndex> node,
              bool allow_passive)
      : SampledCheck(window, record, false), bus_(bus), node_(node), allow_passive_(allow_passive) {}

 private:
  void settle(std::optional<TimePoint> /*last*/) override {
    struct Event {
      TimePoint at;
      std::string what;
    };
    std::vector<Event> events;
    const auto& nodes = bus_.bus().medium().error_counts().nodes;
    bool unrecorded = false;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      if (node_ && node_->value != i) continue;
      const NodeErrorHistory& h = nodes[i];
      const std::string name = bus_.bus().device(NodeIndex{static_cast<std::uint32_t>(i)}).name();
      for (const NodeErrorHistory::Change& c : h.changes) {
        if (!window().contains(c.at)) continue;
        if (c.state == ErrorState::bus_off)
          events.push_back({c.at, fmt::format("node '{}' went bus-off", name)});
        else if (c.state == ErrorState::passive && !allow_passive_)
          events.push_back({c.at, fmt::format("node '{}' became error-passive", name)});
      }
      unrecorded = unrecorded || h.changes.size() == NodeErrorHistory::max_recorded_changes;
    }
    std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) { return a.at < b.at; });
    for (const Event& e : events) record().violated(e.at, e.what);
    if (unrecorded)
      record().set_measured(
          fmt::format("changes after the first {} of a node are not kept", NodeErrorHistory::max_recorded_changes));
    else if (events.empty())
      record().set_measured(allow_passive_ ? "no node went bus-off" : "every node stayed error-active");
  }

  CanBusComponent& bus_;
  std::optional<NodeIndex> node_;
  bool allow_passive_;
};

// bus-load: the good frames' time on the wire, split exactly over the windows it falls in.
class LoadBound final : public FrameCheck {
 public:
  LoadBound(TimeWindow window, CheckRecord& record, CanBusComponent& bus, double max, std::optional<Duration> span)
      : FrameCheck(window, record, bus), max_(max), span_(span) {
    if (span_) bucket_end_ = window.from + *span_;
  }

 private:
  // Every frame on the wire during the window, with its part in it (cut at `from` and `until`).
  bool accepts(const Transmission& t) const override {
    return t.end > window().from && t.arbitration_start < window().until;
  }
  void frame(const Transmission& t) override {
    TimePoint begin = std::max(t.arbitration_start, window().from);
    const TimePoint end = std::min(t.end, window().until);
    if (!span_) {
      busy_ += end - begin;
      return;
    }
    while (begin < end) {
      while (begin >= bucket_end_) close_bucket();
      const TimePoint part_end = std::min(end, bucket_end_);
      busy_ += part_end - begin;
      begin = part_end;
    }
  }
  // The current window is complete: judge it and move on to the next.
  void close_bucket() {
    judge(bucket_end_ - *span_, *span_);
    busy_ = Duration::zero();
    ++bucket_;
    bucket_end_ += *span_;
  }
  void close_until(std::int64_t k) {
    while (bucket_ < k) close_bucket();
  }
  void judge(TimePoint from, Duration span) {
    const double load = to_seconds(busy_) / to_seconds(span);
    if (load > worst_) {
      worst_ = load;
      worst_at_ = from;
    }
    if (load > max_)
      record().violated(from, fmt::format("load {:.2f} % from {} s for {}, above {:.2f} %", 100 * load,
                                          format_seconds(from), format(span), 100 * max_));
  }
  void settle(std::optional<TimePoint> last) override {
    if (!last || *last <= window().from) {
      record().error("the run ended before the check's window began");
      return;
    }
    const TimePoint end = std::min(*last, window().until);
    if (!span_) {
      judge(window().from, end - window().from);
    } else {
      // Only whole windows: a last partial one would weigh a few frames as a full load.
      close_until((end - window().from) / *span_);
      if (bucket_ == 0) {
        record().error(fmt::format("no whole window of {} fits between {} s and {} s", format(*span_),
                                   format_seconds(window().from), format_seconds(end)));
        return;
      }
    }
    record().set_measured(span_ ? fmt::format("max load {:.2f} % (the {} from {} s)", 100 * worst_, format(*span_),
                                              format_seconds(worst_at_))
                                : fmt::format("load {:.2f} %", 100 * worst_));
  }

  double max_;
  std::optional<Duration> span_;
  Duration busy_{0};
  std::int64_t bucket_ = 0;
  TimePoint bucket_end_{};  // the end of window bucket_
  double worst_ = 0.0;
  TimePoint worst_at_{};
};

template <class Check, class... Args>
void install(BuildContext& ctx, Args&&... args) {
  ctx.system.add_observer(std::make_unique<Check>(std::forward<Args>(args)...));
}

}  // namespace

void register_bus_check_kinds(CheckSection& section) {
  section.add_kind("can-response", "every frame of `id` on `bus` takes at most `max` from queued to its end",
                   [](const CheckEntry& e, BuildContext& ctx) {
                     const ConfigTable& t = e.table;
                     CanBusComponent& bus = find_bus(t, ctx);
                     const auto id = detail::read_id(t);
                     if (!id) t.fail("needs 'id', the identifier whose frames it times");
                     const Duration max = t.get<Duration>("max");
                     t.require(max > Duration::zero(), "max", "must be positive");
                     e.record.set_reads({fmt::format("{} {}", bus.name(), id_text(*id))});
                     std::map<std::uint64_t, Duration> bounds{{(std::uint64_t{id->extended} << 32) | id->value, max}};
                     install<ResponseBound>(ctx, e.window, e.record, bus, std::move(bounds), "longer than");
                   });
  section.add_kind("can-deadline", "every frame of a declared periodic message ends within its deadline",
                   [&section](const CheckEntry& e, BuildContext& ctx) {
                     const ConfigTable& t = e.table;
                     CanBusComponent& bus = find_bus(t, ctx);
                     const auto id = detail::read_id(t);
                     // The messages are declared by every section: known once they are all connected.
                     section.when_connected([t, &bus, id, &record = e.record, window = e.window](BuildContext& c) {
                       std::map<std::uint64_t, Duration> bounds;
                       for (const DeclaredMessage& m : bus.periodic_messages())
                         if (!id || m.message.id == *id)
                           bounds.emplace((std::uint64_t{m.message.id.extended} << 32) | m.message.id.value,
                                          m.message.effective_deadline());
                       if (bounds.empty())
                         t.fail(id ? "id" : "bus",
                                fmt::format("no node of bus '{}' declares {} periodic message with a deadline; for a "
                                            "vECU's frames, use kind = \"can-response\" with `max`",
                                            bus.name(), id ? "this identifier as a" : "a"));
                       record.set_reads({id ? fmt::format("{} {}", bus.name(), id_text(*id)) : bus.name()});
                       install<ResponseBound>(c, window, record, bus, std::move(bounds), "beyond its deadline of");
                     });
                   });
  section.add_kind("can-drops", "no frame (of `id`) on `bus` dropped by a full transmit queue",
                   [](const CheckEntry& e, BuildContext& ctx) {
                     CanBusComponent& bus = find_bus(e.table, ctx);
                     const auto id = detail::read_id(e.table);
                     e.record.set_reads({id ? fmt::format("{} {}", bus.name(), id_text(*id)) : bus.name()});
                     install<NoDrops>(ctx, e.window, e.record, bus, id);
                   });
  section.add_kind(
      "can-error-state", "no node (or `node`) of `bus` error-passive or bus-off",
      [&section](const CheckEntry& e, BuildContext& ctx) {
        const ConfigTable& t = e.table;
        CanBusComponent& bus = find_bus(t, ctx);
        const bool allow_passive = t.choice("allow", {"error-active", "error-passive"}, 0) == 1;
        const auto node = t.get_optional<std::string>("node");
        // vECUs attach their controllers once every section is connected.
        section.when_connected([t, &bus, node, allow_passive, &record = e.record, window = e.window](BuildContext& c) {
          if (node && !c.left_out.empty()) return;  // the node may be a vECU not loaded
          std::optional<NodeIndex> index;
          if (node) index = find_node(t, "node", bus);
          record.set_reads({node ? fmt::format("{} {}", bus.name(), *node) : bus.name()});
          install<ErrorStates>(c, window, record, bus, index, allow_passive);
        });
      });
  section.add_kind("bus-load", "the load of `bus` at most `max` (0 to 1), over the window or every `window` of it",
                   [](const CheckEntry& e, BuildContext& ctx) {
                     const ConfigTable& t = e.table;
                     CanBusComponent& bus = find_bus(t, ctx);
                     const double max = t.get<double>("max");
                     t.require(max >= 0.0 && max <= 1.0, "max", "must be a load from 0 to 1 (0.4 is 40 %)");
                     const auto span = t.get_optional<Duration>("window");
                     if (span) t.require(*span > Duration::zero(), "window", "must be positive");
                     e.record.set_reads({bus.name()});
                     install<LoadBound>(ctx, e.window, e.record, bus, max, span);
                   });
}

}  // namespace vecusim::bus
