#include "taylor.h"

#include <math.h>
#include <string.h>

/* coefficient index of dz^a dr^b, a + b <= 3 */
static const int IDX[4][4] = {{0, 2, 5, 9}, {1, 4, 8, -1}, {3, 7, -1, -1}, {6, -1, -1, -1}};
static const int PA[10] = {0, 1, 0, 2, 1, 0, 3, 2, 1, 0};
static const int PB[10] = {0, 0, 1, 0, 1, 2, 0, 1, 2, 3};

taylor taylor_const(double v)
{
  taylor t;
  memset(&t, 0, sizeof t);
  t.c[0] = v;
  return t;
}

taylor taylor_var_z(double z0)
{
  taylor t = taylor_const(z0);
  t.c[1] = 1;
  return t;
}

taylor taylor_var_r(double r0)
{
  taylor t = taylor_const(r0);
  t.c[2] = 1;
  return t;
}

taylor taylor_add(taylor a, taylor b)
{
  for (int i = 0; i < 10; i++) a.c[i] += b.c[i];
  return a;
}

taylor taylor_sub(taylor a, taylor b)
{
  for (int i = 0; i < 10; i++) a.c[i] -= b.c[i];
  return a;
}

taylor taylor_scale(taylor a, double s)
{
  for (int i = 0; i < 10; i++) a.c[i] *= s;
  return a;
}

taylor taylor_mul(taylor a, taylor b)
{
  taylor r = taylor_const(0);
  for (int i = 0; i < 10; i++)
    for (int j = 0; j < 10; j++) {
      int p = PA[i] + PA[j], q = PB[i] + PB[j];
      if (p + q <= 3) r.c[IDX[p][q]] += a.c[i] * b.c[j];
    }
  return r;
}

/* f(a) from f and its first three derivatives at a.c[0]: sum f^(k) h^k / k!, h = a - a.c[0]. */
static taylor compose(taylor a, double f0, double f1, double f2, double f3)
{
  taylor h = a, h2, h3, r;
  h.c[0] = 0;
  h2 = taylor_mul(h, h);
  h3 = taylor_mul(h2, h);
  r = taylor_add(taylor_scale(h, f1), taylor_add(taylor_scale(h2, f2 / 2), taylor_scale(h3, f3 / 6)));
  r.c[0] = f0;
  return r;
}

taylor taylor_div(taylor a, taylor b)
{
  double x = b.c[0];
  return taylor_mul(a, compose(b, 1 / x, -1 / (x * x), 2 / (x * x * x), -6 / (x * x * x * x)));
}

taylor taylor_sin(taylor a)
{
  double s = sin(a.c[0]), c = cos(a.c[0]);
  return compose(a, s, c, -s, -c);
}

taylor taylor_cos(taylor a)
{
  double s = sin(a.c[0]), c = cos(a.c[0]);
  return compose(a, c, -s, -c, s);
}

taylor taylor_exp(taylor a)
{
  double e = exp(a.c[0]);
  return compose(a, e, e, e, e);
}

taylor taylor_tanh(taylor a)
{
  double t = tanh(a.c[0]), s = 1 - t * t; /* tanh' = 1 - t^2, tanh'' = -2 t s, tanh''' = s (6 t^2 - 2) */
  return compose(a, t, s, -2 * t * s, s * (6 * t * t - 2));
}

taylor taylor_sqrt(taylor a)
{
  double x = a.c[0], r = sqrt(x);
  return compose(a, r, 0.5 / r, -0.25 / (r * x), 0.375 / (r * x * x));
}

taylor taylor_dz(taylor a)
{
  taylor r = taylor_const(0);
  for (int i = 0; i < 10; i++)
    if (PA[i] > 0) r.c[IDX[PA[i] - 1][PB[i]]] += PA[i] * a.c[i];
  return r;
}

taylor taylor_dr(taylor a)
{
  taylor r = taylor_const(0);
  for (int i = 0; i < 10; i++)
    if (PB[i] > 0) r.c[IDX[PA[i]][PB[i] - 1]] += PB[i] * a.c[i];
  return r;
}
