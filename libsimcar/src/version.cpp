#include "simcar/version.hpp"

namespace simcar {

const char* version_string() { return SIMCAR_VERSION_STRING; }

}  // namespace simcar
