// Signals: the typed values that components exchange through their ports.
//
// Every port (input or output) is a slot in one SignalStore, named "component.port" and
// resolved to an index when the scenario is built, so reading or writing a port at run
// time is a load or a store, never a lookup. A connection copies an output into an input:
//
//  - Jacobi coupling: at every macro-step boundary (Phase::commit) every connection copies
//    its output into its input at once. A value written during step k is seen from step
//    k+1 on, by everyone: two components in a chain see one macro step of delay, as in
//    parallel co-simulation.
//  - Gauss-Seidel coupling: a write reaches the connected inputs immediately, and stepped
//    components step in a declared order, so there is no delay along that order.
//
// Types are double ("real"), int64 ("integer") and bool ("boolean"); a connection joins two
// ports of the same type.
//
// A connection may carry filters that change what its input receives (a signal fault,
// vecusim/signal_faults.hpp). They are kept apart from the plain connections, so that a
// store without filters copies as it always did, and one with filters pays for them only
// under Gauss-Seidel, one test per connection of each write.
#pragma once

#include <bit>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace vecusim {

enum class SignalType : std::uint8_t { real, integer, boolean };
std::string_view to_string(SignalType type) noexcept;

template <class T>
concept SignalValue = std::same_as<T, double> || std::same_as<T, std::int64_t> || std::same_as<T, bool>;

template <SignalValue T>
constexpr SignalType signal_type_of() noexcept {
  if constexpr (std::same_as<T, double>)
    return SignalType::real;
  else if constexpr (std::same_as<T, std::int64_t>)
    return SignalType::integer;
  else
    return SignalType::boolean;
}

/// The 64 bits a slot holds for a value of type T, and back.
template <SignalValue T>
constexpr std::uint64_t to_bits(T v) noexcept {
  if constexpr (std::same_as<T, double>)
    return std::bit_cast<std::uint64_t>(v);
  else if constexpr (std::same_as<T, std::int64_t>)
    return static_cast<std::uint64_t>(v);
  else
    return v ? 1u : 0u;
}
template <SignalValue T>
constexpr T from_bits(std::uint64_t bits) noexcept {
  if constexpr (std::same_as<T, double>)
    return std::bit_cast<double>(bits);
  else if constexpr (std::same_as<T, std::int64_t>)
    return static_cast<std::int64_t>(bits);
  else
    return bits != 0;
}

/// A value computed as a double for an integer signal (a fault's, a stimulus's): rounded to
/// the nearest integer, halves away from zero, and held to the int64 range. NaN gives 0.
inline std::int64_t round_to_integer(double v) noexcept {
  constexpr double two_to_63 = 9223372036854775808.0;
  if (v >= two_to_63) return INT64_MAX;
  if (v < -two_to_63) return INT64_MIN;
  return v == v ? std::llround(v) : 0;
}

/// The index of a port's slot in its SignalStore.
struct SignalId {
  std::uint32_t index = UINT32_MAX;
  constexpr bool valid() const noexcept { return index != UINT32_MAX; }
  friend constexpr bool operator==(SignalId, SignalId) noexcept = default;
};

enum class PortDirection : std::uint8_t { input, output };

struct PortInfo {
  std::string name;  ///< "component.port"
  SignalType type;
  PortDirection direction;
  std::string unit;
  std::uint64_t initial;  ///< value bits before anything is written
};

enum class Coupling : std::uint8_t { jacobi, gauss_seidel };

/// Changes what one connection delivers to its input.
class ConnectionFilter {
 public:
  virtual ~ConnectionFilter() = default;
  /// The bits the input gets when its source holds `bits`. Called at every delivery: at
  /// each commit, and under Gauss-Seidel also at each write of the source.
  virtual std::uint64_t deliver(std::uint64_t bits) noexcept = 0;
};

class SignalStore {
 public:
  explicit SignalStore(Coupling coupling = Coupling::jacobi) : coupling_(coupling) {}
  SignalStore(const SignalStore&) = delete;
  SignalStore& operator=(const SignalStore&) = delete;

  Coupling coupling() const noexcept { return coupling_; }

  /// Declares a port. Names are unique; throws vecusim::Error (bad_scenario) on a duplicate.
  SignalId add(std::string name, SignalType type, PortDirection direction, std::uint64_t initial,
               std::string unit = {});

  std::optional<SignalId> find(std::string_view name) const;
  const PortInfo& info(SignalId id) const { return ports_.at(id.index); }
  std::size_t size() const noexcept { return ports_.size(); }

  /// A name that a component knows but that is no signal (an FMU's String variable, which
  /// no signal type holds): connecting or recording it is refused with `reason`. Ports and
  /// these names share one space; a duplicate throws as add() does.
  void add_unconnectable(std::string name, std::string reason);
  /// Name and reason of each, in declaration order.
  const std::vector<std::pair<std::string, std::string>>& unconnectable() const noexcept { return unconnectable_; }
  /// Why `name` is not a signal, for a message: "no signal 'x'; did you mean 'y'?" or
  /// "'x' cannot be connected: <reason>".
  std::string why_not_a_signal(std::string_view name) const;

  /// Joins an output to an input. Returns the reason when it cannot: not an output, not an
  /// input, types that differ, or an input that already has a source.
  std::optional<std::string> connect(SignalId from, SignalId to);
  std::optional<SignalId> source_of(SignalId input) const;
  struct Connection {
    SignalId from;
    SignalId to;
  };
  const std::vector<Connection>& connections() const noexcept { return connections_; }

  /// Puts `filter` on the connection into `input`, after the filters there already (each
  /// gets what the one before it delivers). Throws vecusim::Error (bad_scenario) for an
  /// input without a source.
  void add_filter(SignalId input, std::unique_ptr<ConnectionFilter> filter);

  /// Macro-step boundary: under Jacobi, copies every output into its inputs. A filtered
  /// connection delivers again here under either coupling, so that a filter that changes
  /// with time takes effect at the boundary even when its source does not write then.
  void commit() noexcept {
    if (coupling_ == Coupling::jacobi)
      for (const Connection& c : connections_) values_[c.to.index] = values_[c.from.index];
    if (!filtered_.empty()) [[unlikely]]
      deliver_filtered();
  }

  std::uint64_t bits(SignalId id) const noexcept { return values_[id.index]; }
  void write_bits(SignalId id, std::uint64_t bits) noexcept {
    values_[id.index] = bits;
    if (coupling_ == Coupling::gauss_seidel) {
      if (fanout_state_ != FanoutState::plain) [[unlikely]]
        propagate_filtered(id.index);
      else
        propagate(id.index);
    }
  }
  template <SignalValue T>
  T read(SignalId id) const noexcept {
    return from_bits<T>(values_[id.index]);
  }
  template <SignalValue T>
  void write(SignalId id, T value) noexcept {
    write_bits(id, to_bits(value));
  }

  /// Every slot's bits, in declaration order (what the trace hash takes at each commit).
  std::span<const std::uint64_t> all_bits() const noexcept { return values_; }

 private:
  // A fan-out entry with this bit set is an index into filtered_, not a slot.
  static constexpr std::uint32_t filtered_bit = 1u << 31;
  struct Filtered {
    std::uint32_t from;
    std::uint32_t to;
    std::vector<std::unique_ptr<ConnectionFilter>> chain;
  };

  // What the fan-out needs before a write can use it: nothing (plain), a rebuild (stale),
  // or a test of each entry, because some are filtered. One test per write, as before
  // filters, for a store without them.
  enum class FanoutState : std::uint8_t { plain, stale, filtered };

  void propagate(std::uint32_t from) noexcept {
    for (std::uint32_t i = fanout_begin_[from]; i < fanout_begin_[from + 1]; ++i) values_[fanout_[i]] = values_[from];
  }
  void propagate_filtered(std::uint32_t from) noexcept;  // rebuilds a stale fan-out first
  void deliver(const Filtered& f) noexcept;
  void deliver_filtered() noexcept;
  void rebuild_fanout();

  Coupling coupling_;
  std::vector<PortInfo> ports_;
  std::vector<std::uint64_t> values_;
  std::vector<std::uint32_t> source_;  // per slot: the output feeding it, or UINT32_MAX
  std::vector<Connection> connections_;
  // Gauss-Seidel fan-out, compressed: inputs fed by slot s are fanout_[fanout_begin_[s] .. fanout_begin_[s+1]).
  // Rebuilt at the first write after ports or connections changed, so that declaring n
  // ports and connections costs O(n), not O(n^2).
  std::vector<std::uint32_t> fanout_begin_;
  std::vector<std::uint32_t> fanout_;
  FanoutState fanout_state_ = FanoutState::stale;
  std::vector<Filtered> filtered_;  // one per filtered connection, in the order of their first filter
  std::map<std::string, std::uint32_t, std::less<>> index_;  // name -> port; unconnectable names -> UINT32_MAX
  std::vector<std::pair<std::string, std::string>> unconnectable_;
};

/// A typed handle to an output port: write() publishes a value.
template <SignalValue T>
class Output {
 public:
  Output() = default;
  Output(SignalStore& store, SignalId id) noexcept : store_(&store), id_(id) {}
  void write(T value) noexcept { store_->write(id_, value); }
  T value() const noexcept { return store_->read<T>(id_); }
  SignalId id() const noexcept { return id_; }

 private:
  SignalStore* store_ = nullptr;
  SignalId id_;
};

/// A typed handle to an input port: read() gives the value the coupling delivered.
template <SignalValue T>
class Input {
 public:
  Input() = default;
  Input(const SignalStore& store, SignalId id) noexcept : store_(&store), id_(id) {}
  T read() const noexcept { return store_->read<T>(id_); }
  SignalId id() const noexcept { return id_; }

 private:
  const SignalStore* store_ = nullptr;
  SignalId id_;
};

}  // namespace vecusim
