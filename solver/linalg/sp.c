#include "sp.h"

#include <stdlib.h>
#include <string.h>

#include "pf_util.h"

int sp_create(int n, int nnz, sp_mat **out)
{
  int st = PF_OK;
  sp_mat *A = NULL;
  *out = NULL;
  PF_CHECK(n >= 0 && nnz >= 0, PF_ERR_ARG, "sp_create: n = %d, nnz = %d", n, nnz);
  PF_CALLOC(A, 1);
  A->n = n;
  A->nnz = nnz;
  PF_CALLOC(A->Ap, n + 1);
  PF_ALLOC(A->Ai, nnz);
  PF_CALLOC(A->Ax, nnz);
  *out = A;
  A = NULL;
done:
  sp_destroy(&A);
  return st;
}

void sp_destroy(sp_mat **A)
{
  if (!A || !*A) return;
  free((*A)->Ap);
  free((*A)->Ai);
  free((*A)->Ax);
  free(*A);
  *A = NULL;
}

void sp_matvec(const sp_mat *A, const double *x, double *y)
{
  memset(y, 0, sizeof(double) * (size_t)A->n);
  for (int j = 0; j < A->n; j++)
    for (int p = A->Ap[j]; p < A->Ap[j + 1]; p++) y[A->Ai[p]] += A->Ax[p] * x[j];
}

int sp_find(const sp_mat *A, int i, int j)
{
  int lo = A->Ap[j], hi = A->Ap[j + 1] - 1;
  while (lo <= hi) {
    int mid = (lo + hi) / 2;
    if (A->Ai[mid] == i) return mid;
    if (A->Ai[mid] < i) lo = mid + 1; else hi = mid - 1;
  }
  return -1;
}

void sp_to_dense(const sp_mat *A, double *D)
{
  memset(D, 0, sizeof(double) * (size_t)A->n * (size_t)A->n);
  for (int j = 0; j < A->n; j++)
    for (int p = A->Ap[j]; p < A->Ap[j + 1]; p++) D[(size_t)A->Ai[p] * A->n + j] += A->Ax[p];
}
