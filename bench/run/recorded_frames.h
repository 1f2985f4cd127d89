#pragma once

// Taking the frames a world recorded (scenarios::World::set_record_frames) for a motion
// sequence.

#include <vector>

#include "scenarios/world.h"

namespace ecaif::bench {

// Returns the frames `world` recorded since its last Reset, oldest first, and makes it forget
// them: World::TakeRecordedFrames, or for scenarios::MujocoWorld, which hands its frames out
// through MujocoWorld::TakeFrames until it overrides World::TakeRecordedFrames, those frames.
std::vector<scenarios::WorldFrame> TakeWorldFrames(scenarios::World& world);

}  // namespace ecaif::bench
