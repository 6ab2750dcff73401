// The CommonRoad obstacle-type vocabulary, shared by the scenario reader and the harm model.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace uap::core {

enum class ObstacleType {
  unknown, car, truck, bus, bicycle, pedestrian, priority_vehicle, parked_vehicle,
  construction_zone, train, road_boundary, motorcycle, taxi, building, pillar, median_strip
};

/// The CommonRoad spelling (`priorityVehicle`, `median_strip`, ...).
[[nodiscard]] std::string_view to_string(ObstacleType t);
/// Parses a CommonRoad spelling; std::nullopt when outside the vocabulary (`unknown` is valid).
[[nodiscard]] std::optional<ObstacleType> parse_obstacle_type(std::string_view s);
/// Pedestrians and cyclists (the unprotected road users of the harm model).
[[nodiscard]] bool is_vulnerable(ObstacleType t);

}  // namespace uap::core
