#pragma once
// The bundled Barrett hand for the planner's tests, loaded once.

#include <string>

#include "hand/hand_model.h"

namespace planning {

inline const hand::HandModel& Barrett() {
  static const hand::HandModel* hand = new hand::HandModel(
      hand::HandModel::Load(std::string(PRIMGRASP_DATA_DIR) + "/hands/barrett"));
  return *hand;
}

}  // namespace planning
