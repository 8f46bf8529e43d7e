// The geometry backends use the shared Vec3 arithmetic.
#pragma once

#include "mesh/vec3.hpp"
