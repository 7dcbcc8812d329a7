/* taylor: truncated bivariate Taylor polynomials of total degree 3 about a point (z0, rho0),
 *   t(z0 + dz, rho0 + dr) = sum_{a + b <= 3} c[a, b] dz^a dr^b,
 * used to derive the forcing of manufactured solutions from their strong form: write the
 * exact solution once in this arithmetic and apply the differential operator with
 * taylor_dz / taylor_dr.  Each derivative lowers the degree that is exact by one, so an
 * expression with at most three derivatives in any chain is exact at the point (c[0, 0]).
 * Used by the verification layer only. */
#ifndef PF_TAYLOR_H
#define PF_TAYLOR_H

typedef struct { double c[10]; } taylor;

taylor taylor_const(double v);
taylor taylor_var_z(double z0);
taylor taylor_var_r(double r0);
taylor taylor_add(taylor a, taylor b);
taylor taylor_sub(taylor a, taylor b);
taylor taylor_mul(taylor a, taylor b);
taylor taylor_scale(taylor a, double s);
taylor taylor_div(taylor a, taylor b);
taylor taylor_sin(taylor a);
taylor taylor_cos(taylor a);
taylor taylor_exp(taylor a);
taylor taylor_tanh(taylor a);
taylor taylor_sqrt(taylor a);
taylor taylor_dz(taylor a);
taylor taylor_dr(taylor a);
static inline double taylor_val(taylor a) { return a.c[0]; }

#endif
