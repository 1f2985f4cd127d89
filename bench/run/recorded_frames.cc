#include "bench/run/recorded_frames.h"

#include <utility>

#include "scenarios/mujoco_world.h"

namespace ecaif::bench {

std::vector<scenarios::WorldFrame> TakeWorldFrames(scenarios::World& world) {
  auto* mujoco = dynamic_cast<scenarios::MujocoWorld*>(&world);
  if (mujoco == nullptr) return world.TakeRecordedFrames();
  std::vector<scenarios::WorldFrame> frames;
  for (scenarios::Frame& frame : mujoco->TakeFrames()) {
    frames.push_back({frame.image.width, frame.image.height, std::move(frame.image.rgb),
                      std::move(frame.label)});
  }
  return frames;
}

}  // namespace ecaif::bench
