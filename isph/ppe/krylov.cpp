#include "isph/ppe/krylov.hpp"

#include "isph/ppe/bicgstab.hpp"
#include "isph/ppe/gmres.hpp"

namespace isph {

std::unique_ptr<KrylovMethod> make_krylov_method(const std::string &name) {
  if (name == "bicgstab") return std::make_unique<Bicgstab>();
  if (name == "gmres") return std::make_unique<Gmres>();
  return nullptr;
}

}  // namespace isph
