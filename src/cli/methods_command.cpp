#include "oobleck/cli/methods_command.hpp"

#include <iostream>

#include "oobleck/integrators/registry.hpp"
#include "oobleck/study/integrator_rows.hpp"

namespace oobleck {

int command_methods(bool json) {
  if (json)
    std::cout << integrator_rows_json().dump(2) << std::endl;
  else
    std::cout << "integrator.method: name, kind, step keys, events, form, description\n" << integrator_table_text();
  return 0;
}

}  // namespace oobleck
