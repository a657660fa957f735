#include "tandem/app/joint_columns.hpp"

#include <fmt/format.h>

namespace tandem::app {

void append_joint_columns(std::vector<std::string>& columns, int dof) {
  for (int j = 0; j < dof; ++j) columns.push_back(fmt::format("q_{}", j + 1));
}

}  // namespace tandem::app
