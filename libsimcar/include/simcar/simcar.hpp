#pragma once
/// \file simcar.hpp
/// Everything of the public API in one include.

#include "simcar/error.hpp"
#include "simcar/params/vehicle.hpp"
#include "simcar/params/wheelrail.hpp"
#include "simcar/suspension/elements.hpp"
#include "simcar/track/geometry.hpp"
#include "simcar/track/inputs.hpp"
#include "simcar/track/jointed.hpp"
#include "simcar/units.hpp"
#include "simcar/version.hpp"
#include "simcar/wheelrail/approximate.hpp"
#include "simcar/wheelrail/characteristics.hpp"
