#include "operators/status.hpp"

#include <sstream>

namespace lamina {

const char* to_string(Status s) {
  switch (s) {
    case Status::Applied: return "applied";
    case Status::InvalidInput: return "invalid-input";
    case Status::Corner: return "corner";
    case Status::Frozen: return "frozen";
    case Status::ConstrainedFace: return "constrained-face";
    case Status::Topology: return "topology";
    case Status::SurfaceQuality: return "surface-quality";
    case Status::SteinerFailed: return "steiner-failed";
    case Status::CavityTooLarge: return "cavity-too-large";
    case Status::Outside: return "outside";
    case Status::Disconnected: return "disconnected";
    case Status::Inverted: return "inverted";
    case Status::NoGain: return "no-gain";
    case Status::kCount: break;
  }
  return "unknown";
}

std::int64_t StatusCounts::total() const {
  std::int64_t n = 0;
  for (auto c : counts) n += c;
  return n;
}

std::string StatusCounts::summary() const {
  std::ostringstream os;
  bool first = true;
  for (int i = 0; i < kNumStatus; ++i) {
    if (!counts[i]) continue;
    os << (first ? "" : ", ") << to_string(static_cast<Status>(i)) << " " << counts[i];
    first = false;
  }
  return first ? "none" : os.str();
}

}  // namespace lamina
