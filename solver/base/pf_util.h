/* pf_util: status codes, error messages, allocation and timing shared by all modules.
 *
 * Library code never prints or exits.  A routine that can fail returns a pf_status; on failure
 * it records one message (with the source file and line) that the caller reads with
 * pf_error_message() and shows.  Inside a routine the pattern is
 *
 *     int st = PF_OK;
 *     PF_TRY(mesh_create(...));                       // propagate a failed call
 *     PF_CHECK(n > 0, PF_ERR_ARG, "n = %d must be positive", n);
 *   done:
 *     free(tmp);                                      // single exit, cleanup tolerates NULL
 *     return st;
 */
#ifndef PF_UTIL_H
#define PF_UTIL_H

#include <stddef.h>

#define PF_PI 3.14159265358979323846

typedef enum {
  PF_OK = 0,
  PF_ERR_ARG,     /* invalid argument or inconsistent input */
  PF_ERR_MEM,     /* allocation failed */
  PF_ERR_SOLVER,  /* a linear solver failed (singular, not positive definite, ...) */
  PF_ERR_IO,      /* file could not be read or written */
  PF_ERR_INPUT,   /* bad scene file or command line */
  PF_ERR_NUMERIC  /* NaN or a diverging quantity */
} pf_status;

/* Record a message for status st at file:line; returns st so it can be returned directly. */
int pf_error(int st, const char *file, int line, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
/* Append a "called from" frame to the recorded message; returns st. */
int pf_error_trace(int st, const char *file, int line);
const char *pf_error_message(void);
const char *pf_status_name(int st);
void pf_error_clear(void);

#define PF_TRY(expr) \
  do { if ((st = (expr)) != PF_OK) { pf_error_trace(st, __FILE__, __LINE__); goto done; } } while (0)
#define PF_CHECK(cond, code, ...) \
  do { if (!(cond)) { st = pf_error((code), __FILE__, __LINE__, __VA_ARGS__); goto done; } } while (0)
#define PF_ALLOC(ptr, n) \
  PF_CHECK(((ptr) = pf_malloc((size_t)(n) * sizeof *(ptr))) != NULL || (n) == 0, PF_ERR_MEM, \
           "out of memory allocating %zu bytes", (size_t)(n) * sizeof *(ptr))
#define PF_CALLOC(ptr, n) \
  PF_CHECK(((ptr) = pf_calloc((size_t)(n), sizeof *(ptr))) != NULL || (n) == 0, PF_ERR_MEM, \
           "out of memory allocating %zu bytes", (size_t)(n) * sizeof *(ptr))

/* malloc that, in Debug builds (PF_DEBUG), fills the block with NaN bytes so unset values show. */
void *pf_malloc(size_t bytes);
void *pf_calloc(size_t n, size_t size);
/* realloc through the same failure hook (on failure p is left as it was). */
void *pf_realloc(void *p, size_t bytes);
/* Test hook: make the k-th allocation from now fail (k >= 1); k = 0 disables. */
void pf_alloc_fail_after(long k);

/* Wall-clock seconds (monotonic). */
double pf_time(void);

/* Small text files written atomically: pf_atomic_open(path, tmp, n) opens path.tmp for writing
 * (tmp receives that name, n its size; NULL if it does not fit or cannot be opened);
 * pf_atomic_commit(f, tmp, path) flushes and closes f (also when it fails) and renames tmp to
 * path (PF_ERR_IO with the reason on failure; tmp is removed), so a reader sees the old file or
 * the whole new one. */
#include <stdio.h>
FILE *pf_atomic_open(const char *path, char *tmp, size_t n);
int pf_atomic_commit(FILE *f, const char *tmp, const char *path);
/* Durability: pf_sync_stream flushes f and asks the kernel to write it to disk (fsync);
 * pf_sync_path does the same for a closed file (or a directory).  0 on success. */
int pf_sync_stream(FILE *f);
int pf_sync_path(const char *path);
/* Process-wide memory policy of the C library's allocator (pf_memory_retain).  retain = 1: large
 * blocks come from the heap instead of fresh mmap regions and freed memory is not given back to
 * the kernel, so the factorisations of every step (UMFPACK's numeric object of some 100 MB at
 * 131,000 unknowns, its work arrays, CHOLMOD's factors) reuse pages that are already mapped,
 * instead of page-faulting in fresh zeroed pages each time (notes/2026-12-24-performance-8.md:
 * that was a third of a step's time at 131,000 unknowns).  The arithmetic is untouched: results
 * are bitwise the same.  The price: the peak resident size can be higher (freed blocks are kept,
 * and reused only where they fit).  retain = 0 leaves the allocator as it is (glibc's defaults,
 * with its own dynamic thresholds; a policy set earlier in the process stays).  Returns 1 where
 * the retain policy was applied (glibc), 0 otherwise. */
int pf_memory_retain(int retain);
/* Peak resident set size of this process in MiB (Linux), or -1. */
double pf_peak_rss_mb(void);
/* In Debug builds: trap FE_DIVBYZERO, FE_INVALID and FE_OVERFLOW.  No-op otherwise. */
void pf_debug_init(void);

#endif
