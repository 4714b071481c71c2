#include "granmd/config/config.hpp"

#include <cmath>

namespace granmd {

double Config::box_length() const {
  if (system.box_length) return *system.box_length;
  // sigma = N / L^d; a hand-built Config may leave both unset, which means the default density.
  const double density = system.number_density.value_or(kDefaultNumberDensity);
  const double per_volume = static_cast<double>(system.n_particles) / density;
  return system.dimension == 3 ? std::cbrt(per_volume) : std::sqrt(per_volume);
}

double Config::law_number(std::string_view dotted_key) const {
  return law_parameters.number(dotted_key);
}

const std::string& Config::law_word(std::string_view dotted_key) const {
  return law_parameters.word(dotted_key);
}

}  // namespace granmd
