#pragma once
// qsmf: the realtime quadratic sliding mode filter. One include for the whole core.
#include "qsmf/filter.hpp"
#include "qsmf/fixed_filter.hpp"
#include "qsmf/gsat.hpp"
#include "qsmf/isqrt.hpp"
#include "qsmf/params.hpp"
#include "qsmf/q.hpp"
#include "qsmf/status.hpp"
