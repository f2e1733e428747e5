// Outflow through the outlet and clogging (paper Sec. 5, Fig. 8), on plain
// time series.
//
// Inputs are samples t_k (s, increasing) of
//   n_below(t): particles whose centre of mass is below the crater floor
//               (y < y_floor: they have left the box), see count_below_floor;
//   n_above(t): particles above the outlet (centre at y >= y_floor in the
//               column over the outlet's middle, see outlet_column_inset
//               and count_above_outlet): the material an arch would hold up.
// The draining protocol records both at each look (scenes/draining.h).
//
// Flow rate: the least-squares line n_below = a + Q t over the steady part of
// the discharge; Q in particles/s. The steady part is by default found from
// the drained count: with n_0 = n_below(t_0) and n_max = max n_below, it runs
// from the first sample with n_below >= n_0 + lo (n_max - n_0) to the first
// sample with n_below >= n_0 + hi (n_max - n_0), lo = 0.2, hi = 0.8, which
// leaves out the start-up after the stopper is removed and the tail while the
// crater's slopes form. fit_rate takes an explicit window instead.
//
// Flow stop and clog: flow is a new largest count below the floor, as the
// protocol counts it (a grain rocking across y_floor in the outlet moves
// n_below up and down and is no flow). With N(t) the largest n_below up to t,
// the flow has stopped at t_k when N stays at most `tolerance` above N(t_k)
// for at least hold_time from t_k on (the samples t_k .. t_j, t_j - t_k >=
// hold_time). t_k is searched from the first sample at which N has risen
// more than `tolerance` above n_below(t_0) (so that the delay before the
// first grain crosses y_floor after the stopper is removed is no stop); if it
// never does, from t_0 (an outlet that never flows). The first such t_k is
// the stop time; it is a clog if throughout that window n_above >= min_above
// (material remains above the outlet: paper Fig. 8 left), else the crater
// has drained. `resumed` reports that N later rises beyond the band (an arch
// that broke).
#pragma once

#include "analysis/inputs.h"
#include "analysis/profile.h"

namespace polygran::analysis {

// Centres of mass with y < y_floor.
int count_below_floor(Span<Vec2> centres, const CraterGeometry& geometry);
// Centres of mass with y >= y_floor and x_outlet_left + inset < x <
// x_outlet_right - inset (inset in m; the protocol takes outlet_column_inset).
int count_above_outlet(Span<Vec2> centres, const CraterGeometry& geometry, double inset);

// The inset of the column the protocol counts as "above the outlet": its
// middle half, and at least one diameter in from each edge. The foot of a
// heap resting beside the outlet, or a cohesive cluster stuck to an edge of
// an open outlet, reaches over the edge by a grain or two and must not make
// the outlet look clogged; an arch that blocks the outlet holds material
// over its middle.
double outlet_column_inset(const CraterGeometry& geometry, double diameter);

struct RateFit {
  bool valid = false;     // at least 2 samples of distinct times in the window
  double rate = kNaN;     // Q, particles/s
  double intercept = kNaN;
  double r_squared = kNaN;
  double t_begin = kNaN;  // s, the window fitted
  double t_end = kNaN;
  int samples = 0;
};

// The fit over the samples with t_begin <= t <= t_end.
RateFit fit_rate(Span<double> t, Span<double> n, double t_begin, double t_end);
// The fit over the steady part (see above).
RateFit steady_outflow_rate(Span<double> t, Span<double> n, double lo_fraction = 0.2,
                            double hi_fraction = 0.8);

struct ClogCriteria {
  double hold_time = 0.1;   // s without flow
  double tolerance = 0.0;   // particles: a rise of the largest count up to this is no flow
  double min_above = 1.0;   // particles above the outlet for a clog
};

struct FlowStop {
  bool stopped = false;
  bool clogged = false;
  bool resumed = false;
  double t_stop = kNaN;       // s, start of the first window without flow
  double count_at_stop = kNaN;  // the largest n_below up to t_stop
  double above_at_stop = kNaN;  // min n_above over the window
};

// n_above may be empty: then no stop is a clog.
FlowStop detect_flow_stop(Span<double> t, Span<double> n_below, Span<double> n_above,
                          const ClogCriteria& criteria = ClogCriteria());

}  // namespace polygran::analysis
