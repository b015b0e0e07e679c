#pragma once
// The filters qsmf is measured against, with qsmf's interface (check, step, value, derivative,
// reset, rejected, saturated) and its bad-sample policy. Not part of the product: firmware that
// only filters includes qsmf/qsmf.hpp.
#include "qsmf/comparators/butterworth.hpp"
#include "qsmf/comparators/butterworth_fixed.hpp"
#include "qsmf/comparators/esds_euler.hpp"
#include "qsmf/comparators/esds_rk4.hpp"
#include "qsmf/comparators/kalman_cv.hpp"
#include "qsmf/comparators/median.hpp"
#include "qsmf/comparators/one_euro.hpp"
