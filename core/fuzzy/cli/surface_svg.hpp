#pragma once
// The control surface of a compiled engine as a self-contained SVG: a heat map with colour bar
// over the first two inputs (others held at mid-range), or a curve for a one-input engine.
#include <cstddef>
#include <string>

#include "core/fuzzy/compiled_engine.hpp"

namespace fuzzynav::core::fuzzy::cli {

std::string surface_svg(const CompiledEngine& engine, std::size_t output, int resolution);

// "range_m" -> "range [m]"; names without a known unit suffix are returned unchanged.
std::string axis_label(std::string_view variable_name);

}  // namespace fuzzynav::core::fuzzy::cli
