// Where the hand bundled with primgrasp lives (model::FindBundledDir).

#include <string>

#include "hand/hand_model.h"
#include "model/data_dir.h"

namespace hand {

std::string BundledHandDir() {
  return model::FindBundledDir("hands/barrett", "hand.urdf",
                               "the bundled hand (give one with --hand DIR)");
}

}  // namespace hand
