#include "common/config/scenario.h"

#include <cmath>

#include "common/config/text_config.h"

namespace qs {

const std::vector<std::string>& ScenarioPresetNames() {
  static const std::vector<std::string> names = {"single-room", "multi-room", "varying-doorway"};
  return names;
}

ScenarioConfig ScenarioPreset(const std::string& name) {
  ScenarioConfig cfg;
  cfg.set_preset(name);
  return ResolveScenario(cfg);
}

ScenarioConfig ResolveScenario(const ScenarioConfig& in) {
  ScenarioConfig cfg = in;
  if (cfg.has_preset()) {
    int rooms = 0, boxes = 0;
    bool varying = false;
    if (cfg.preset() == "single-room") {
      rooms = 1, boxes = 8;
    } else if (cfg.preset() == "multi-room") {
      rooms = 4, boxes = 4;
    } else if (cfg.preset() == "varying-doorway") {
      rooms = 4, boxes = 4, varying = true;
    } else {
      throw ConfigError("scenario.preset = \"" + cfg.preset() +
                        "\" is unknown: allowed single-room, multi-room, varying-doorway");
    }
    if (!cfg.has_n_rooms()) cfg.set_n_rooms(rooms);
    if (!cfg.has_n_boxes()) cfg.set_n_boxes(boxes);
    if (!cfg.has_varying_doorways()) cfg.set_varying_doorways(varying);
  }
  ValidateScenario(cfg);
  return cfg;
}

void ValidateScenario(const ScenarioConfig& c) {
  RequireRange("scenario.n_rooms", c.n_rooms(), 1, 64);
  RequireRange("scenario.n_boxes", c.n_boxes(), 0, 256);
  RequireRange("scenario.floor_x", c.floor_x(), 1.0f, 100.0f);
  RequireRange("scenario.floor_y", c.floor_y(), 1.0f, 100.0f);
  RequireRange("scenario.height", c.height(), 0.5f, 20.0f);
  RequireRange("scenario.size_ratio", c.size_ratio(), 1.0f, 100.0f);
  RequireRange("scenario.door_width", c.door_width(), 0.3f, 10.0f);
  RequireRange("scenario.door_end_margin", c.door_end_margin(), 0.0f, 5.0f);
  RequireRange("scenario.wall_thickness", c.wall_thickness(), 0.01f, 1.0f);
  RequireRange("scenario.wall_tolerance", c.wall_tolerance(), 1e-6f, 0.1f);
  RequireRange("scenario.blocker_fraction", c.blocker_fraction(), 0.05f, 0.95f);
  RequireRange("scenario.box_size_min", c.box_size_min(), 0.05f, 10.0f);
  RequireRange("scenario.box_size_max", c.box_size_max(), 0.05f, 10.0f);
  Require(c.box_size_max() >= c.box_size_min(), "scenario.box_size_max", c.box_size_max(),
          "must be >= scenario.box_size_min");
  RequireRange("scenario.box_height_min", c.box_height_min(), 0.05f, c.height());
  RequireRange("scenario.box_height_max", c.box_height_max(), 0.05f, c.height());
  Require(c.box_height_max() >= c.box_height_min(), "scenario.box_height_max", c.box_height_max(),
          "must be >= scenario.box_height_min");
  RequireRange("scenario.box_wall_margin", c.box_wall_margin(), 0.0f, 5.0f);
  RequireRange("scenario.start_margin", c.start_margin(), 0.0f, 5.0f);
  RequireRange("scenario.n_targets", c.n_targets(), 0, 10000);
  RequireRange("scenario.max_iterations", c.max_iterations(), 1, 100000);
  // A box must fit in the smallest possible room with its wall margin. Rooms have at least
  // 1/(1 + (n-1)*ratio) of the floor area; the treemap keeps them near-square, so the box's
  // bounding circle must fit in a square of that area (a necessary, not sufficient, condition:
  // generation still reports a clear error when placement fails).
  if (c.n_boxes() > 0) {
    const float area = c.floor_x() * c.floor_y();
    const float min_room = area / (1.0f + (c.n_rooms() - 1) * c.size_ratio());
    const float diameter = std::sqrt(2.0f) * c.box_size_min() + 2.0f * c.box_wall_margin();
    Require(diameter * diameter <= min_room, "scenario.box_size_min", c.box_size_min(),
            "boxes this large (with scenario.box_wall_margin) cannot fit in the smallest room");
  }
  Require(c.door_width() + 2 * c.door_end_margin() <= std::min(c.floor_x(), c.floor_y()), "scenario.door_width",
          c.door_width(), "the doorway (with scenario.door_end_margin) is wider than the floor");
  Require(2 * c.start_margin() < std::min(c.floor_x(), c.height()), "scenario.start_margin", c.start_margin(),
          "leaves no room for the drone's start position");
}

}  // namespace qs
