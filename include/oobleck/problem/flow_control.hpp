// What the flow imposes: the shear rate (rate control) or the shear stress (stress control).
// Not the values themselves (case [flow] keys: io/parameters.hpp).
#pragma once

namespace oobleck {

enum class FlowControl { rate, stress };

}  // namespace oobleck
