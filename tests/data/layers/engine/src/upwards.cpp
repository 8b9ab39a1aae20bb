// Violations 1 and 2: the engine includes io and Qt. Allowed: the engine itself, Eigen, the C++ library.
#include "needlesteer/engine/scene.hpp"
#include "needlesteer/io/files/scene_file.hpp"
#include <QString>
#include <Eigen/Dense>
#include <vector>
