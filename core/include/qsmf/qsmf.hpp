#pragma once
// qsmf: the realtime quadratic sliding mode filter. One include for the product: the float and
// fixed-point filters, the velocity stage (qsmf then a CV Kalman filter), the channel bank, their
// parameters and setup status. The filters it is compared against
// (Butterworth, median, 1-euro, ESDS) are in qsmf/comparators.hpp.
#include "qsmf/bank.hpp"
#include "qsmf/filter.hpp"
#include "qsmf/fixed_filter.hpp"
#include "qsmf/gsat.hpp"
#include "qsmf/isqrt.hpp"
#include "qsmf/params.hpp"
#include "qsmf/q.hpp"
#include "qsmf/status.hpp"
#include "qsmf/velocity_stage.hpp"
