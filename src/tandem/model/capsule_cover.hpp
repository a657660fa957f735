#pragma once
/// Capsules that cover a tool's shapes (models/tools/*.yaml), so the safety layer can treat a
/// tool like the robot's own links (thesis sec. 6.3.1 models the robot as capsules; the tool it
/// carries moves with the last link and must be kept away from the person too).
///
/// Each shape gets one capsule that contains it: a capsule stays itself; a cylinder becomes the
/// capsule on the same axis and radius (adds the two end caps); a sphere a capsule of zero
/// length; a box the capsule along its longest axis, between the centres of its two end faces,
/// with the radius of the half-diagonal of its cross-section, sqrt(h1² + h2²) (every corner sits
/// on that capsule's surface). Conservative by construction; tested by sampling the shapes.

#include <vector>

#include "tandem/core/types.hpp"
#include "tandem/model/robot_description.hpp"
#include "tandem/model/tool_description.hpp"

namespace tandem::model {

/// The capsule that covers one shape, in the shape's (the tool's) frame.
Capsule covering_capsule(const ToolShape& shape) noexcept;

/// Covering capsules of every shape of `tool`, mapped by X_FT from the tool frame T into a
/// frame F (e.g. the last link's).
std::vector<Capsule> covering_capsules(const ToolDescription& tool,
                                       const Pose& X_FT = Pose::identity());

}  // namespace tandem::model
