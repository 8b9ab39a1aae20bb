#include "needlesteer/engine/version.hpp"

namespace needlesteer::engine {

std::string_view version() { return NEEDLESTEER_VERSION; }

}  // namespace needlesteer::engine
