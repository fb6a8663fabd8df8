// Strong ids, so that a robot index can never be passed where a station index is expected.
#pragma once

#include <compare>
#include <cstdint>

namespace endure {

template <class Tag>
struct Id {
  std::int32_t value = -1;

  constexpr Id() = default;
  constexpr explicit Id(std::int32_t v) : value(v) {}
  constexpr explicit Id(std::size_t v) : value(static_cast<std::int32_t>(v)) {}
  constexpr bool valid() const { return value >= 0; }
  /// The column index in the world's per-robot (or per-site) arrays.
  constexpr std::size_t index() const { return static_cast<std::size_t>(value); }
  friend constexpr auto operator<=>(Id, Id) = default;
};

using RobotId = Id<struct RobotTag>;
using TreasureId = Id<struct TreasureTag>;
using BinId = Id<struct BinTag>;
using StationId = Id<struct StationTag>;

}  // namespace endure
