#pragma once
// qsmf: the realtime quadratic sliding mode filter. One include for the whole core.
#include "qsmf/butterworth.hpp"
#include "qsmf/butterworth_fixed.hpp"
#include "qsmf/esds_euler.hpp"
#include "qsmf/filter.hpp"
#include "qsmf/fixed_filter.hpp"
#include "qsmf/gsat.hpp"
#include "qsmf/isqrt.hpp"
#include "qsmf/median.hpp"
#include "qsmf/one_euro.hpp"
#include "qsmf/params.hpp"
#include "qsmf/q.hpp"
#include "qsmf/status.hpp"
