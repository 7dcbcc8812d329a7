/* bench_stokes_schur: the Stokes system of a real time step, solved by today's LU and by
 * block-preconditioned Krylov methods, for issue 34 (which solver pays).
 *
 * Usage: bench_stokes_schur SCENE [key=value ...] [--steps N] [--tol T ...] [--gamma G ...]
 *        [--sweight W] [--reuse K] [--ldl D ...]
 * Steps the scene N times (default 20), takes the Stokes matrix and right-hand side of the last
 * step (Dirichlet rows eliminated) and reports, on one thread:
 *   lu      UMFPACK numeric factorisation + solve (symbolic analysis reused, as in a run)
 *   schur   FGMRES, right block-triangular preconditioner [A B'; 0 -S]^-1: A (the velocity block)
 *           by a CHOLMOD factorisation, S by the pressure mass matrix weighted with 1 / eta_eff,
 *           eta_eff = eta(phi) + W nu |grad phi| (W = 0: the viscosity alone, the solver's choice;
 *           W > 0 counts the surface viscosity as a bulk one in its band), lumped
 *   al      augmented Lagrangian: A_g = A + g B' W^-1 B (W the lumped rho-weighted pressure mass),
 *           the right-hand side f + g B' W^-1 h, preconditioner [A_g B'; 0 -S_g]^-1 with
 *           S_g^-1 = -(M_eta^-1 + g W^-1)
 *   ldl     the quasi-definite K - D [0 0; 0 M_eta] by CHOLMOD's LDL' without pivoting, then
 *           iterative refinement on K (odd --ldl passes try the supernodal factorisation, which
 *           is LL' only and so fails on it: the record that only the simplicial LDL' applies)
 * Each Krylov solve is to ||b - K x|| <= tol ||b|| (true residual), from x = 0, and its velocity
 * is compared with the LU's (du_rel: max difference over max |u|).  Further --tol values repeat
 * the block solve at those tolerances; --reuse K takes K more steps on the same mesh and solves
 * each with the first step's velocity factor, from the previous solution (the stokes_solver =
 * block policy without its refactorisation).  Output: one line per method. */
#include <cholmod.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fe.h"
#include "krylov.h"
#include "lin.h"
#include "params.h"
#include "pf_util.h"
#include "saddle.h"
#include "scene.h"
#include "sim.h"
#include "sp.h"
#include "step.h"
#include "stokes.h"

/* Lumped rho-weighted P1 mass with weight wfun (1 or 1/eta_eff) at the quadrature points. */
static double sweight = 0; /* the solver's choice (stokes.c: 1/eta alone) */
static void pressure_mass(const sim *S, const stokes_params *P, int weighted, double *d)
{
  const mesh *m = S->F->m;
  const fe_quad *q = fe_quad_degree(4);
  fe_elem E;
  const double *phi = S->F->f[FIELD_PHI];
  memset(d, 0, sizeof(double) * (size_t)m->nv);
  for (int t = 0; t < m->nt; t++) {
    fe_elem_eval(m, t, q, &E);
    int d2[6], d1[3];
    double pl[6];
    fe_dofs(m, FE_P2, t, d2);
    fe_dofs(m, FE_P1, t, d1);
    for (int i = 0; i < 6; i++) pl[i] = phi[d2[i]];
    for (int k = 0; k < E.nq; k++) {
      double wt = E.w[k];
      if (weighted) {
        double ph = fe_eval(&E, FE_P2, pl, k), g[2];
        fe_eval_grad(&E, FE_P2, pl, k, g);
        double eta = stokes_viscosity(P, m, E.x[k], ph) + sweight * P->nu * hypot(g[0], g[1]);
        wt /= eta;
      }
      for (int i = 0; i < 3; i++) d[d1[i]] += wt * E.p1[k][i];
    }
  }
}

int main(int argc, char **argv)
{
  int st = PF_OK, steps = 20, ngam = 0, ntol = 0, reuse = 0, nldl = 0;
  double tol = 1e-8, gam[8], tols[8], ldl[8];
  scene sc;
  sim *S = NULL;
  const char *path = NULL;
  scene_defaults(&sc);
  for (int a = 1; a < argc; a++) {
    if (!strcmp(argv[a], "--steps") && a + 1 < argc) steps = atoi(argv[++a]);
    else if (!strcmp(argv[a], "--sweight") && a + 1 < argc) sweight = atof(argv[++a]);
    else if (!strcmp(argv[a], "--tol") && a + 1 < argc && ntol < 8) tols[ntol++] = atof(argv[++a]);
    else if (!strcmp(argv[a], "--reuse") && a + 1 < argc) reuse = atoi(argv[++a]);
    else if (!strcmp(argv[a], "--gamma") && a + 1 < argc && ngam < 8) gam[ngam++] = atof(argv[++a]);
    else if (!strcmp(argv[a], "--ldl") && a + 1 < argc && nldl < 8) ldl[nldl++] = atof(argv[++a]);
    else if (!path) { path = argv[a]; PF_TRY(scene_load(path, &sc)); }
    else PF_TRY(scene_override(&sc, argv[a]));
  }
  PF_CHECK(path, PF_ERR_ARG, "usage: bench_stokes_schur SCENE [key=value ...] [--steps N] [--tol T] [--gamma G]");
  if (ntol > 0) tol = tols[0];
  PF_TRY(scene_validate(&sc));
  PF_TRY(sim_create(&sc, &S));
  for (int k = 0; k < steps; k++) PF_TRY(step_advance(S));
  S->dt_sub = S->sc.numerics.dt; /* one more split step without the remesh after it: the Stokes
                                    matrix and right-hand side then belong to the current mesh */
  PF_TRY(step_split(S));
  const asm_system *sys = stokes_system(S->st);
  const sp_mat *K = sys->A;
  const double *b = stokes_rhs(S->st);
  int n = K->n, nu = sys->offset[2], np = n - nu;
  stokes_params SP;
  params_stokes(&S->sc, &SP);
  printf("# t %.4f, unknowns %d (velocity %d, pressure %d), nnz %d, tol %.1e\n", S->t, n, nu, np, K->nnz, tol);
  printf("# method factor_s solve_s total_s its applies relres du_rel nnzL\n");

  /* LU */
  lin_lu *lu = NULL;
  double *xlu = malloc(sizeof(double) * n), *x = malloc(sizeof(double) * n), *bb = malloc(sizeof(double) * n);
  PF_TRY(lin_lu_create(params_ordering(&S->sc), &lu));
  lin_lu_prefer_symmetric(lu);
  PF_TRY(lin_lu_factor(lu, K)); /* symbolic + numeric */
  double t0 = pf_time();
  PF_TRY(lin_lu_factor(lu, K)); /* numeric only, as in a run */
  double tf = pf_time() - t0;
  t0 = pf_time();
  PF_TRY(lin_lu_solve(lu, K, b, xlu));
  double ts = pf_time() - t0;
  printf("lu %.4f %.4f %.4f 0 0 %.2e 0 0\n", tf, ts, tf + ts, lin_lu_stats(lu)->backward_error);
  double unorm = 0;
  for (int i = 0; i < nu; i++) unorm = fmax(unorm, fabs(xlu[i]));

  /* B' by velocity column (for the augmented matrix) and the pinned pressure rows (identity rows
   * of K: no velocity entry in their column) */
  int *bp = calloc(nu + 1, sizeof(int));
  for (int j = 0; j < nu; j++)
    for (int k = K->Ap[j]; k < K->Ap[j + 1]; k++)
      if (K->Ai[k] >= nu) bp[j + 1]++;
  for (int j = 0; j < nu; j++) bp[j + 1] += bp[j];
  int *bi = malloc(sizeof(int) * (bp[nu] + 1));
  double *bx = malloc(sizeof(double) * (bp[nu] + 1));
  for (int j = 0, c = 0; j < nu; j++)
    for (int k = K->Ap[j]; k < K->Ap[j + 1]; k++)
      if (K->Ai[k] >= nu) bi[c] = K->Ai[k] - nu, bx[c++] = K->Ax[k];
  char *pinned = calloc(np, 1);
  for (int j = nu; j < n; j++) {
    int off = 0;
    for (int k = K->Ap[j]; k < K->Ap[j + 1]; k++)
      if (K->Ai[k] < nu && K->Ax[k] != 0) off = 1;
    if (!off) pinned[j - nu] = 1;
  }
  double *D = malloc(sizeof(double) * np), *wlump = malloc(sizeof(double) * np), *meta = malloc(sizeof(double) * np);
  pressure_mass(S, &SP, 0, wlump);
  pressure_mass(S, &SP, 1, meta);
  saddle *sd = NULL; /* the block solver of numerics.stokes_solver = block (saddle.h) */

  /* --ldl delta: the quasi-definite K_d = K - delta [0 0; 0 M_eta] (M_eta the lumped pressure
   * mass weighted with 1/eta), factorised by CHOLMOD's LDL' without pivoting (a quasi-definite
   * matrix has one for every symmetric ordering), then iterative refinement on K itself:
   * x += K_d^-1 (b - K x) until ||b - K x|| <= tol ||b|| */
  for (int pass = 0; pass < nldl; pass++) {
    cholmod_common cm;
    cholmod_start(&cm);
    cm.supernodal = pass % 2 ? CHOLMOD_SUPERNODAL : CHOLMOD_SIMPLICIAL;
    cm.final_ll = 0;
    cholmod_sparse Kw = {0};
    Kw.nrow = Kw.ncol = n, Kw.nzmax = K->nnz, Kw.p = K->Ap, Kw.i = K->Ai, Kw.x = K->Ax, Kw.stype = 0;
    Kw.itype = CHOLMOD_INT, Kw.xtype = CHOLMOD_REAL, Kw.dtype = CHOLMOD_DOUBLE, Kw.sorted = 1, Kw.packed = 1;
    cholmod_sparse *Ku = cholmod_copy(&Kw, 1, 1, &cm);
    cholmod_sparse *Dg = cholmod_speye(n, n, CHOLMOD_REAL, &cm);
    double *dx = Dg->x;
    for (int j = 0; j < n; j++) dx[j] = j >= nu && !pinned[j - nu] ? -ldl[pass] * meta[j - nu] : 0.0;
    Dg->stype = 1;
    double one[2] = {1, 0};
    cholmod_sparse *Kd = cholmod_add(Ku, Dg, one, one, 1, 1, &cm);
    t0 = pf_time();
    cholmod_factor *L = cholmod_analyze(Kd, &cm);
    double ta = pf_time() - t0;
    cholmod_factorize(Kd, L, &cm);
    t0 = pf_time();
    cholmod_factorize(Kd, L, &cm); /* numeric only, as in a run */
    tf = pf_time() - t0;
    int ok = cm.status == CHOLMOD_OK;
    cholmod_dense *R = cholmod_zeros(n, 1, CHOLMOD_REAL, &cm);
    double *r = R->x, bn = 0, rn = 0;
    for (int i = 0; i < n; i++) bn += b[i] * b[i];
    bn = sqrt(bn);
    memset(x, 0, sizeof(double) * n);
    memcpy(r, b, sizeof(double) * n);
    int its = 0;
    t0 = pf_time();
    while (ok && its < 20) {
      cholmod_dense *d = cholmod_solve(CHOLMOD_A, L, R, &cm);
      double *dd = d->x;
      for (int i = 0; i < n; i++) x[i] += dd[i];
      cholmod_free_dense(&d, &cm);
      its++;
      sp_matvec(K, x, r);
      rn = 0;
      for (int i = 0; i < n; i++) r[i] = b[i] - r[i], rn += r[i] * r[i];
      rn = sqrt(rn);
      if (rn <= tol * bn) break;
    }
    ts = pf_time() - t0;
    double du = 0;
    for (int i = 0; i < nu; i++) du = fmax(du, fabs(x[i] - xlu[i]));
    printf("ldl_%s_d%g %.4f %.4f %.4f %d %d %.2e %.2e %.0f (analyse %.3f s, %s)\n", pass % 2 ? "super" : "simpl",
           ldl[pass], tf, ts, tf + ts, its, its, rn / bn, du / unorm, (double)cm.lnz, ta,
           ok ? "ok" : "factorisation failed");
    fflush(stdout);
    cholmod_free_dense(&R, &cm);
    cholmod_free_factor(&L, &cm);
    cholmod_free_sparse(&Kd, &cm);
    cholmod_free_sparse(&Dg, &cm);
    cholmod_free_sparse(&Ku, &cm);
    cholmod_finish(&cm);
  }

  for (int pass = -1; pass < ngam; pass++) {
    double g = pass < 0 ? 0 : gam[pass];
    const sp_mat *Kuse = K;
    sp_mat *Ka = NULL;
    memcpy(bb, b, sizeof(double) * n);
    t0 = pf_time();
    if (g > 0) { /* K_g = K + g [B' W^-1 B, 0; 0, 0] and b_u += g B' W^-1 b_p: same solution */
      cholmod_common cm;
      cholmod_start(&cm);
      /* Bc = W^-1/2 B as np x n (pressure columns empty); B' W^-1 B = Bc' Bc = aat(Bc') */
      cholmod_sparse *Bc = cholmod_allocate_sparse(np, n, bp[nu], 1, 1, 0, CHOLMOD_REAL, &cm);
      int *bcp = Bc->p;
      memcpy(bcp, bp, sizeof(int) * (nu + 1));
      for (int j = nu + 1; j <= n; j++) bcp[j] = bcp[nu];
      memcpy(Bc->i, bi, sizeof(int) * bp[nu]);
      double *bcx = Bc->x;
      for (int j = 0; j < nu; j++)
        for (int k = bp[j]; k < bp[j + 1]; k++) bcx[k] = bx[k] / sqrt(wlump[bi[k]]);
      cholmod_sparse *Bct = cholmod_transpose(Bc, 1, &cm);
      cholmod_sparse *G = cholmod_aat(Bct, NULL, 0, 1, &cm); /* n x n, velocity block only */
      cholmod_free_sparse(&Bct, &cm);
      cholmod_free_sparse(&Bc, &cm);
      cholmod_sparse Kw = {0};
      Kw.nrow = Kw.ncol = n, Kw.nzmax = K->nnz, Kw.p = K->Ap, Kw.i = K->Ai, Kw.x = K->Ax, Kw.stype = 0;
      Kw.itype = CHOLMOD_INT, Kw.xtype = CHOLMOD_REAL, Kw.dtype = CHOLMOD_DOUBLE, Kw.sorted = 1, Kw.packed = 1;
      double one[2] = {1, 0}, gg[2] = {g, 0};
      cholmod_sparse *Kg = cholmod_add(&Kw, G, one, gg, 1, 1, &cm);
      PF_TRY(sp_create(n, (int)cholmod_nnz(Kg, &cm), &Ka));
      memcpy(Ka->Ap, Kg->p, sizeof(int) * (n + 1));
      memcpy(Ka->Ai, Kg->i, sizeof(int) * Ka->nnz);
      memcpy(Ka->Ax, Kg->x, sizeof(double) * Ka->nnz);
      /* rhs: b_u += g B' W^-1 b_p (pinned rows: B row is zero) */
      for (int j = 0; j < nu; j++)
        for (int k = bp[j]; k < bp[j + 1]; k++) bb[j] += g * bx[k] * b[nu + bi[k]] / wlump[bi[k]];
      cholmod_free_sparse(&G, &cm);
      cholmod_free_sparse(&Kg, &cm);
      cholmod_finish(&cm);
      Kuse = Ka;
    }
    for (int i = 0; i < np; i++) D[i] = 1.0 / meta[i] + g / wlump[i];
    double tb = pf_time() - t0;
    saddle_destroy(&sd);
    PF_TRY(saddle_create(Kuse, nu, 60, &sd));
    PF_TRY(saddle_factor(sd, Kuse)); /* analysis + numeric */
    t0 = pf_time();
    PF_TRY(saddle_factor(sd, Kuse)); /* numeric only */
    tf = pf_time() - t0 + (g > 0 ? tb : 0);
    saddle_set_schur(sd, D, pinned);
    memset(x, 0, sizeof(double) * n);
    krylov_report rep;
    t0 = pf_time();
    int ks = saddle_solve(sd, Kuse, bb, x, tol, 500, &rep);
    ts = pf_time() - t0;
    double du = 0;
    for (int i = 0; i < nu; i++) du = fmax(du, fabs(x[i] - xlu[i]));
    printf("%s%g %.4f %.4f %.4f %d %d %.2e %.2e %s\n", g > 0 ? "al_g" : "schur", g > 0 ? g : 0.0, tf, ts, tf + ts,
           rep.its, rep.its, rep.relres, du / unorm, ks == PF_OK ? "" : "(not converged)");
    if (ks != PF_OK) pf_error_clear();
    sp_destroy(&Ka);
    fflush(stdout);
  }
  /* the tolerance scan and the factor reuse, with the velocity factor of gamma 0 */
  if (ngam == 0) {
    for (int it = 1; it < ntol; it++) {
      memset(x, 0, sizeof(double) * n);
      krylov_report rep;
      t0 = pf_time();
      int ks = saddle_solve(sd, K, b, x, tols[it], 500, &rep);
      ts = pf_time() - t0;
      double du = 0;
      for (int i = 0; i < nu; i++) du = fmax(du, fabs(x[i] - xlu[i]));
      printf("schur_tol%.0e 0 %.4f %.4f %d %d %.2e %.2e %s\n", tols[it], ts, ts, rep.its, rep.its, rep.relres,
             du / unorm, ks == PF_OK ? "" : "(not converged)");
      if (ks != PF_OK) pf_error_clear();
    }
    /* later steps on the same mesh (no remesh in between), preconditioned by this step's factor;
     * each against its own LU solution, from the previous step's solution as the first guess */
    memcpy(x, xlu, sizeof(double) * n);
    for (int r = 1; r <= reuse; r++) {
      S->step++;
      S->t = S->sc.numerics.dt * (double)S->step;
      PF_TRY(step_split(S));
      K = stokes_system(S->st)->A;
      b = stokes_rhs(S->st);
      PF_TRY(lin_lu_factor(lu, K));
      PF_TRY(lin_lu_solve(lu, K, b, xlu));
      krylov_report rep;
      t0 = pf_time();
      int ks = saddle_solve(sd, K, b, x, tol, 500, &rep);
      ts = pf_time() - t0;
      double du = 0;
      for (int i = 0; i < nu; i++) du = fmax(du, fabs(x[i] - xlu[i]));
      printf("reuse%d 0 %.4f %.4f %d %d %.2e %.2e %s\n", r, ts, ts, rep.its, rep.its, rep.relres, du / unorm,
             ks == PF_OK ? "" : "(not converged)");
      if (ks != PF_OK) pf_error_clear();
      fflush(stdout);
    }
  }
done:
  if (st != PF_OK) fprintf(stderr, "bench_stokes_schur: %s\n", pf_error_message());
  return st == PF_OK ? 0 : 1;
}
