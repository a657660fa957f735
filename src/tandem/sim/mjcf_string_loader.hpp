#pragma once
/// Loads an MJCF document held in memory into a MuJoCo model (MuJoCo 2.2 has no
/// mj_addBufferVFS, so the text goes through an in-memory VFS file).

#include <string>

#include <mujoco/mujoco.h>

namespace tandem::sim {

/// The model of `xml`; the caller owns it (mj_deleteModel). `what` names the model in the
/// error. Throws std::runtime_error with MuJoCo's message when MuJoCo rejects the text.
mjModel* load_mjcf_string(const std::string& xml, const std::string& what);

}  // namespace tandem::sim
