#include "tandem/sim/mjcf_string_loader.hpp"

#include <cstring>
#include <memory>
#include <stdexcept>

namespace tandem::sim {

mjModel* load_mjcf_string(const std::string& xml, const std::string& what) {
  auto vfs = std::make_unique<mjVFS>();  // large struct: keep it off the stack
  mj_defaultVFS(vfs.get());
  const char* name = "tandem_model.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
    throw std::runtime_error("MuJoCo: cannot create the in-memory model file");
  const int i = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[i], xml.data(), xml.size());
  char err[1024] = {0};
  mjModel* m = mj_loadXML(name, vfs.get(), err, sizeof err);
  mj_deleteVFS(vfs.get());
  if (m == nullptr) throw std::runtime_error("MuJoCo rejected the " + what + ": " + err);
  return m;
}

}  // namespace tandem::sim
