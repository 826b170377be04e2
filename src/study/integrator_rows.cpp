#include "oobleck/study/integrator_rows.hpp"

#include <string>

#include "oobleck/integrators/registry.hpp"

namespace oobleck {

nlohmann::json integrator_rows_json() {
  nlohmann::json rows = nlohmann::json::array();
  for (const IntegratorRow& row : integrator_table())
    rows.push_back({{"name", std::string(row.name)},
                    {"kind", std::string(row.kind())},
                    {"adaptive", row.adaptive()},
                    {"step_keys", std::string(row.step_keys())},
                    {"exact_events", row.exact_events},
                    {"dae_form", row.dae_form},
                    {"order", row.order},
                    {"description", std::string(row.description)}});
  return rows;
}

}  // namespace oobleck
