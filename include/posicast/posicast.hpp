#pragma once
// Everything of posicast, in data-flow order: command -> shaper -> actuator -> plant -> analysis.
#include "posicast/error.hpp"
#include "posicast/mode.hpp"
#include "posicast/piecewise_linear.hpp"
#include "posicast/shaper.hpp"
#include "posicast/shaper_stream.hpp"
#include "posicast/static_map.hpp"
#include "posicast/actuator.hpp"
#include "posicast/plant.hpp"
#include "posicast/r_value.hpp"
#include "posicast/closed_form.hpp"
#include "posicast/csv.hpp"
#include "posicast/predict.hpp"
