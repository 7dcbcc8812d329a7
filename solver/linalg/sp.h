/* sp: square sparse matrices in compressed-column form (CSC, 0-based, rows sorted in each
 * column), the format UMFPACK and CHOLMOD read directly. */
#ifndef PF_SP_H
#define PF_SP_H

typedef struct {
  int n;    /* rows = columns */
  int nnz;  /* Ap[n] */
  int *Ap;  /* [n + 1] column pointers */
  int *Ai;  /* [nnz] row indices */
  double *Ax; /* [nnz] values */
} sp_mat;

int sp_create(int n, int nnz, sp_mat **out);
void sp_destroy(sp_mat **A);
/* y = A x */
void sp_matvec(const sp_mat *A, const double *x, double *y);
/* Index of entry (i, j) in Ax, or -1 if outside the pattern. */
int sp_find(const sp_mat *A, int i, int j);
/* Dense row-major copy D[i * n + j] (tests and tiny problems only). */
void sp_to_dense(const sp_mat *A, double *D);

#endif
