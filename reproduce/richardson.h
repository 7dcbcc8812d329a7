/* The three-rung extrapolation of a quantity that converges as Q(e) = Q0 + C e^p, shared by
 * pe_threshold.c (Pe_c against eps) and eps_fit.c (Fig. 7's speed against eps). */
#ifndef PF_RICHARDSON_H
#define PF_RICHARDSON_H

#include <math.h>

/* Q0 and *p through (e[i], Q[i]), e descending: the ratio of the two differences fixes p (by
 * bisection on p in (0.1, 8)); NAN (both) where e is not strictly descending and positive, the
 * differences do not have one sign, or no p in that range fits. */
static inline double richardson3(const double *e, const double *Q, double *p_out)
{
  double d1 = Q[0] - Q[1], d2 = Q[1] - Q[2];
  *p_out = NAN;
  if (!(e[0] > e[1] && e[1] > e[2] && e[2] > 0) || !(d1 * d2 > 0)) return NAN;
  double want = d1 / d2, lo = 0.1, hi = 8;
#define PF_RATIO(p) ((pow(e[0], p) - pow(e[1], p)) / (pow(e[1], p) - pow(e[2], p)))
  if ((PF_RATIO(lo) - want) * (PF_RATIO(hi) - want) > 0) return NAN;
  for (int it = 0; it < 200; it++) {
    double mid = 0.5 * (lo + hi);
    if ((PF_RATIO(lo) - want) * (PF_RATIO(mid) - want) <= 0) hi = mid;
    else lo = mid;
  }
  double p = 0.5 * (lo + hi), C = d2 / (pow(e[1], p) - pow(e[2], p));
#undef PF_RATIO
  *p_out = p;
  return Q[2] - C * pow(e[2], p);
}

#endif
