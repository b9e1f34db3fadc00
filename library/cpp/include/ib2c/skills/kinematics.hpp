// Kinematics skills of ib2c.library.kinematics (book ch. 2), header-only C++17:
// rotations and transforms, pose integration, drive kinematics, actuation modules.
#pragma once

#include "ib2c/skills/kinematics_drives.hpp"
#include "ib2c/skills/kinematics_frames.hpp"
#include "ib2c/skills/kinematics_modules.hpp"
#include "ib2c/skills/kinematics_pose.hpp"
