#include "surface_force.h"

#include <math.h>

double sforce_sigma(double c) { return 2 * c * c / (c * c + 1); }
double sforce_dsigma(double c) { return 4 * c / ((c * c + 1) * (c * c + 1)); }
double sforce_capillary(double Pe, double sigma) { return Pe * 3 * sqrt(2.0) * sigma; }

sforce_ctx sforce_context(const mesh *m, const double *phi, const double *mu, const double *c, double Pe,
                          double grad_cut, int active, int capillary)
{
  return (sforce_ctx){.m = m, .phi = phi, .mu = mu, .c = c, .Pe = Pe, .grad_cut = grad_cut, .active = active,
                      .capillary = capillary, .t = -1};
}

/* Local values of element E, once per element. */
static void load_element(sforce_ctx *ctx, int t)
{
  int d[6];
  fe_dofs(ctx->m, FE_P2, t, d);
  for (int i = 0; i < 6; i++) {
    ctx->pl[i] = ctx->phi[d[i]];
    ctx->ml[i] = ctx->mu[d[i]];
    ctx->cl[i] = ctx->c ? ctx->c[d[i]] : 1.0;
  }
  ctx->t = t;
}

/* f = Pe 3 sqrt 2 sigma(c) mu grad phi + Pe |grad phi|* sigma'(c) (grad c - (n . grad c) n). */
void sforce_eval(const fe_elem *E, int q, double *f, void *vctx)
{
  sforce_ctx *ctx = vctx;
  if (ctx->t != E->t) load_element(ctx, E->t);
  double g[2], mu = fe_eval(E, FE_P2, ctx->ml, q);
  fe_eval_grad(E, FE_P2, ctx->pl, q, g);
  int active = ctx->active;
  double cq = active ? fe_eval(E, FE_P2, ctx->cl, q) : 1.0, sigma = active ? sforce_sigma(cq) : 1.0;
  double a = ctx->capillary ? sforce_capillary(ctx->Pe, sigma) * mu : 0.0;
  f[0] = a * g[0];
  f[1] = a * g[1];
  double ng = sqrt(g[0] * g[0] + g[1] * g[1]);
  if (active && ng > ctx->grad_cut) {
    double gc[2], n[2] = {g[0] / ng, g[1] / ng};
    fe_eval_grad(E, FE_P2, ctx->cl, q, gc);
    double nc = n[0] * gc[0] + n[1] * gc[1], b = ctx->Pe * ng * sforce_dsigma(cq);
    f[0] += b * (gc[0] - nc * n[0]);
    f[1] += b * (gc[1] - nc * n[1]);
  }
}
