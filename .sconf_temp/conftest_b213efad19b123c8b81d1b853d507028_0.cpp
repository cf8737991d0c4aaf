
#include "glm/glm.hpp"

