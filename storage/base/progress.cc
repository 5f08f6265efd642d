#include "voxstore/progress.h"

namespace voxstore {

Progress* NoProgress() {
  static NullProgress instance;
  return &instance;
}

}  // namespace voxstore
