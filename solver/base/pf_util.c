#define _GNU_SOURCE
#include "pf_util.h"

#include <errno.h>
#include <fenv.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <fcntl.h>
#include <unistd.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

static char pf_msg[4096];
static long pf_fail_countdown;

static const char *basename_of(const char *path)
{
  const char *s = strrchr(path, '/');
  return s ? s + 1 : path;
}

int pf_error(int st, const char *file, int line, const char *fmt, ...)
{
  va_list ap;
  int n = snprintf(pf_msg, sizeof pf_msg, "%s:%d: ", basename_of(file), line);
  if (n < 0) n = 0;
  va_start(ap, fmt);
  if ((size_t)n < sizeof pf_msg) vsnprintf(pf_msg + n, sizeof pf_msg - (size_t)n, fmt, ap);
  va_end(ap);
  return st;
}

int pf_error_trace(int st, const char *file, int line)
{
  size_t n = strlen(pf_msg);
  if (n + 64 < sizeof pf_msg)
    snprintf(pf_msg + n, sizeof pf_msg - n, "\n  called from %s:%d", basename_of(file), line);
  return st;
}

const char *pf_error_message(void) { return pf_msg; }
void pf_error_clear(void) { pf_msg[0] = '\0'; }

const char *pf_status_name(int st)
{
  static const char *names[] = {"ok", "invalid argument", "out of memory", "linear solver failure",
                                "input/output error", "bad input", "numerical failure"};
  return (st >= 0 && st <= PF_ERR_NUMERIC) ? names[st] : "unknown error";
}

void pf_alloc_fail_after(long k) { pf_fail_countdown = k; }

static int pf_alloc_should_fail(void)
{
  if (pf_fail_countdown <= 0) return 0;
  return --pf_fail_countdown == 0;
}

void *pf_malloc(size_t bytes)
{
  if (pf_alloc_should_fail()) return NULL;
  void *p = malloc(bytes ? bytes : 1);
#ifdef PF_DEBUG
  if (p) memset(p, 0xff, bytes); /* all-ones bytes are a quiet NaN as a double */
#endif
  return p;
}

void *pf_calloc(size_t n, size_t size)
{
  if (pf_alloc_should_fail()) return NULL;
  return calloc(n ? n : 1, size ? size : 1);
}

void *pf_realloc(void *p, size_t bytes)
{
  if (pf_alloc_should_fail()) return NULL;
  return realloc(p, bytes ? bytes : 1);
}

FILE *pf_atomic_open(const char *path, char *tmp, size_t n)
{
  size_t len = strlen(path);
  if (len + 5 > n) return NULL;
  memcpy(tmp, path, len);
  memcpy(tmp + len, ".tmp", 5);
  return fopen(tmp, "w");
}

int pf_atomic_commit(FILE *f, const char *tmp, const char *path)
{
  int st = PF_OK;
  int bad = pf_sync_stream(f) != 0; /* on disk before the rename makes it the file */
  bad |= ferror(f) != 0;
  bad |= fclose(f) != 0;
  PF_CHECK(!bad && rename(tmp, path) == 0, PF_ERR_IO, "cannot write %s: %s", path, strerror(errno));
done:
  if (st != PF_OK) remove(tmp); /* path keeps its previous contents */
  return st;
}

int pf_sync_stream(FILE *f)
{
  if (fflush(f) != 0) return -1;
  return fsync(fileno(f));
}

int pf_sync_path(const char *path)
{
  int fd = open(path, O_RDONLY);
  if (fd < 0) return -1;
  int r = fsync(fd);
  close(fd);
  return r;
}

double pf_time(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

double pf_peak_rss_mb(void)
{
  FILE *f = fopen("/proc/self/status", "r");
  char line[256];
  double kb = -1;
  if (!f) return -1;
  while (fgets(line, sizeof line, f))
    if (strncmp(line, "VmHWM:", 6) == 0) { kb = atof(line + 6); break; }
  fclose(f);
  return kb < 0 ? -1 : kb / 1024.0;
}

void pf_debug_init(void)
{
#ifdef PF_DEBUG
  feenableexcept(FE_DIVBYZERO | FE_INVALID | FE_OVERFLOW);
#endif
}

int pf_memory_retain(int retain)
{
  if (!retain) return 0; /* the C library as it is (glibc adjusts its thresholds by itself) */
#ifdef __GLIBC__
  /* M_MMAP_MAX 0: no block is served by mmap (glibc caps M_MMAP_THRESHOLD at 32 MiB, so raising the
   * threshold cannot keep the 100 MB blocks in the heap); M_TRIM_THRESHOLD: the free top of the heap
   * is never given back (-1: no trimming); M_ARENA_MAX 1: a second thread (the two-thread step) allocates
   * from the same heap, not from an arena of its own whose 64 MiB heaps are mapped and trimmed anew
   * (the step allocates few, large blocks; the shared lock's cost was not measured apart). */
  int ok = mallopt(M_MMAP_MAX, 0);
  ok = mallopt(M_ARENA_MAX, 1) && ok;
  ok = mallopt(M_TRIM_THRESHOLD, -1) && ok;
  return ok ? 1 : 0;
#else
  return 0;
#endif
}
