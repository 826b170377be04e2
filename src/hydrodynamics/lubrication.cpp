#include "oobleck/hydrodynamics/lubrication.hpp"

#include <stdexcept>
#include <string>

namespace oobleck {

LubricationModel parse_lubrication_model(std::string_view name) {
  if (name == "tangential") return LubricationModel::tangential;
  if (name == "normal") return LubricationModel::normal;
  if (name == "none") return LubricationModel::none;
  throw std::invalid_argument("unknown lubrication model '" + std::string(name) +
                              "' (accepted: tangential, normal, none)");
}

std::string_view to_string(LubricationModel m) {
  switch (m) {
    case LubricationModel::tangential: return "tangential";
    case LubricationModel::normal: return "normal";
    case LubricationModel::none: return "none";
  }
  return "?";
}

}  // namespace oobleck
