/* Hostile scene files: mutated copies of the committed scenes and of scene_write output go
 * through what `pfcell check` does (scene_load of the file, scene_validate, scene_write, and
 * the command-line scene_override of single lines).  Each must end in either
 *   - a clean error: PF_ERR_INPUT (or PF_ERR_IO), one line of at most 2000 printable
 *     characters (tabs allowed; no control byte of the input echoed), or
 *   - a valid scene whose scene_write output loads back, validates and equals it.
 * Mutations (1 to 4 per file, from a fixed-seed xorshift generator, so every run sees the same
 * files): random byte edits and insertions (any byte, NUL included), deleted ranges,
 * truncations, duplicated, swapped and foreign lines, hostile values (1e309, nan, huge
 * integers, 300 digits, ...), over-long lines and broken headers.  Run under AddressSanitizer
 * and UBSan (make sanitize) it also checks memory safety.
 *
 *   fuzz_scene --source DIR [--iterations N] [--seed S] [--out DIR]
 * A failing input is kept as OUT/fuzz_failure_K.ini; the summary counts valid scenes and
 * errors. */
#include <ctype.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "pf_util.h"
#include "scene.h"
#include "vcommon.h"

#define MAXF 65536

typedef struct { char *b; size_t n; } buf;

static uint64_t rng_state;
static uint64_t rnd(void)
{
  rng_state ^= rng_state << 13;
  rng_state ^= rng_state >> 7;
  rng_state ^= rng_state << 17;
  return rng_state;
}
static size_t pick(size_t n) { return n ? (size_t)(rnd() % n) : 0; }

static const char *const HOSTILE[] = {
  "1e308", "1e309", "-1e309", "1e-320", "1e-400", "nan", "NaN", "inf", "-inf", "infinity", "0x1p3", "0x", "1e",
  ".", "-", "+", "", "   ", "0", "-0", "99999999999999999999", "2147483648", "-2147483649", "2147483647",
  "-1", "1.5", "1,5", "\"1\"", "eta_out", "auto", "stop", "warn", "off", "stokes", "cigar", "1;2", "1 # c",
  "\xEF\xBB\xBF" "1", "1\r", "1e+999999999999", "4.9e-324", "1.7976931348623157e308", "-0.0000000000000001"};
static const char *const LINES[] = {
  "[", "]", "[]", "[guards", "[model] x", "[unknown]", "[Model]", "=", "=1", "key", "key =", " = 3", "model.Pe = 3",
  "[numerics]\ndt = 1e-300", "[numerics]\nt_end = 1e300", "[cell]\ncount = 2", "[cell]\ncount = 3",
  "[domain]\nslant_deg = 44.999", "[init]\nmode = 2147483647", "; comment", "# comment", "\xEF\xBB\xBF[model]",
  "\r", "\t[model]\n\tPe = 2", "[guards]\ncourant = 0", "[guards]\ntopology_action = auto", "Pe : 3",
  "[model]\neps = 1e-300", "[numerics]\nh_int = 1e-300\nh_bulk=1e300"};

static void put(buf *d, size_t at, const char *s, size_t len)
{
  if (d->n + len >= MAXF) return;
  memmove(d->b + at + len, d->b + at, d->n - at);
  memcpy(d->b + at, s, len);
  d->n += len;
}
static void cut(buf *d, size_t at, size_t len)
{
  if (at + len > d->n) len = d->n - at;
  memmove(d->b + at, d->b + at + len, d->n - at - len);
  d->n -= len;
}
/* Start and length (newline included) of a random line. */
static void a_line(const buf *d, size_t *s, size_t *len)
{
  size_t p = pick(d->n + 1);
  while (p > 0 && d->b[p - 1] != '\n') p--;
  size_t e = p;
  while (e < d->n && d->b[e] != '\n') e++;
  *s = p;
  *len = e - p + (e < d->n);
}

static void mutate(buf *d, const buf *seeds, int nseeds)
{
  size_t s, len, s2, len2;
  char tmp[512];
  switch (pick(11)) {
  case 0: if (d->n) d->b[pick(d->n)] = (char)pick(256); break;
  case 1: tmp[0] = (char)pick(256); put(d, pick(d->n + 1), tmp, 1); break;
  case 2: if (d->n) cut(d, pick(d->n), 1 + pick(40)); break;
  case 3: d->n = pick(d->n + 1); break;
  case 4: a_line(d, &s, &len); if (len < sizeof tmp) { memcpy(tmp, d->b + s, len); put(d, s, tmp, len); } break;
  case 5: /* move a line elsewhere */
    a_line(d, &s, &len);
    if (len < sizeof tmp) { memcpy(tmp, d->b + s, len); cut(d, s, len); put(d, pick(d->n + 1), tmp, len); }
    break;
  case 6: { /* a hostile value after an '=' */
    size_t from = pick(d->n);
    char *eq = d->n ? memchr(d->b + from, '=', d->n - from) : NULL;
    if (!eq) break;
    size_t at = (size_t)(eq - d->b) + 1, e = at;
    while (e < d->n && d->b[e] != '\n') e++;
    cut(d, at, e - at);
    const char *h = HOSTILE[pick(sizeof HOSTILE / sizeof *HOSTILE)];
    put(d, at, h, strlen(h));
    break;
  }
  case 7: { /* an over-long line or value */
    size_t n = 150 + pick(300);
    if (n > sizeof tmp - 2) n = sizeof tmp - 2;
    for (size_t i = 0; i < n; i++) tmp[i] = pick(3) ? (char)('0' + pick(10)) : ' ';
    tmp[n] = '\n';
    put(d, pick(d->n + 1), tmp, n + 1);
    break;
  }
  case 8: { /* a broken or surprising line */
    const char *l = LINES[pick(sizeof LINES / sizeof *LINES)];
    snprintf(tmp, sizeof tmp, "\n%s\n", l);
    a_line(d, &s, &len);
    put(d, s, tmp, strlen(tmp));
    break;
  }
  case 9: { /* a line of another scene */
    const buf *o = &seeds[pick((size_t)nseeds)];
    a_line(o, &s2, &len2);
    a_line(d, &s, &len);
    if (len2 < sizeof tmp) { memcpy(tmp, o->b + s2, len2); put(d, s, tmp, len2); }
    break;
  }
  default: /* a NUL byte or a bare carriage return inside a line */
    tmp[0] = pick(2) ? '\0' : '\r';
    put(d, pick(d->n + 1), tmp, 1);
    break;
  }
}

static int write_file(const char *path, const char *b, size_t n)
{
  FILE *f = fopen(path, "wb");
  if (!f) return 1;
  int bad = fwrite(b, 1, n, f) != n;
  bad |= fclose(f) != 0;
  return bad;
}

static int read_file(const char *path, buf *d)
{
  FILE *f = fopen(path, "rb");
  if (!f) return 1;
  d->b = malloc(MAXF);
  d->n = d->b ? fread(d->b, 1, MAXF - 1, f) : 0;
  fclose(f);
  return d->b == NULL;
}

/* A clean error: an input or I/O status and one printable line. */
static const char *bad_error(int st)
{
  const char *m = pf_error_message();
  size_t n = strlen(m);
  if (st != PF_ERR_INPUT && st != PF_ERR_IO) return "status other than input or I/O";
  if (n == 0) return "empty message";
  if (n > 2000) return "message longer than 2000 characters";
  for (size_t i = 0; i < n; i++)
    if (!isprint((unsigned char)m[i]) && m[i] != '\t' && (unsigned char)m[i] < 0x80)
      return "control character in the message";
  if (strstr(m, "(null)")) return "(null) in the message";
  return NULL;
}

/* What `pfcell check FILE` does, then the round trip of a valid scene.  NULL when fine. */
static const char *check_file(const char *path, const char *path2, int *valid)
{
  scene s, r;
  int st = scene_load(path, &s);
  if (st == PF_OK) st = scene_validate(&s);
  if (st != PF_OK) return bad_error(st);
  *valid = 1;
  FILE *f = fopen(path2, "w");
  if (!f) return "cannot write the round-trip file";
  st = scene_write(&s, f);
  if (fclose(f) != 0 || st != PF_OK) return "scene_write failed";
  if (scene_load(path2, &r) != PF_OK || scene_validate(&r) != PF_OK) return "scene_write output does not load";
  if (scene_first_difference(&s, &r, NULL, NULL, 0) >= 0) return "scene_write output loads to another scene";
  return NULL;
}

/* One line of the file as a command-line override "section.key=value" on a valid scene. */
static const char *check_override(const buf *d)
{
  size_t s, len;
  char a[600];
  a_line(d, &s, &len);
  if (len >= 300) return NULL;
  const char *sec[] = {"model", "numerics", "cell", "guards", "init", "x", ""};
  char line[320];
  memcpy(line, d->b + s, len);
  line[len] = '\0';
  line[strcspn(line, "\n")] = '\0';
  snprintf(a, sizeof a, "%s.%s", sec[pick(7)], line);
  scene sc;
  scene_defaults(&sc);
  int st = scene_override(&sc, a);
  if (st == PF_OK) st = scene_validate(&sc);
  return st == PF_OK ? NULL : bad_error(st);
}

int main(int argc, char **argv)
{
  const char *src = NULL, *out = "build/verify-fast";
  long iterations = 10000;
  unsigned long long seed = 20261216;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--source") && i + 1 < argc) src = argv[++i];
    else if (!strcmp(argv[i], "--out") && i + 1 < argc) out = argv[++i];
    else if (!strcmp(argv[i], "--iterations") && i + 1 < argc) iterations = atol(argv[++i]);
    else if (!strcmp(argv[i], "--seed") && i + 1 < argc) seed = strtoull(argv[++i], NULL, 10);
    else {
      fprintf(stderr, "usage: fuzz_scene --source DIR [--iterations N] [--seed S] [--out DIR]\n");
      return 2;
    }
  }
  if (!src || vc_mkdir_p(out)) {
    fprintf(stderr, "fuzz_scene: need --source (the repository) and a writable --out\n");
    return 2;
  }
  static const char *const names[] = {"default", "droplet", "smoke", "fig2", "fig2-coarse", "fig2-paper"};
  enum { NS = 6 };
  buf seeds[2 * NS];
  char path[1200], path2[1200], fail[1200];
  snprintf(path, sizeof path, "%s/fuzz_scene_%ld.ini", out, (long)getpid());
  snprintf(path2, sizeof path2, "%s/fuzz_scene_%ld_rt.ini", out, (long)getpid());
  for (int k = 0; k < NS; k++) { /* the scene file, and its fully resolved form */
    char p[1200];
    scene s;
    snprintf(p, sizeof p, "%s/data/scenes/%s.ini", src, names[k]);
    vc_die_on(read_file(p, &seeds[k]) ? PF_ERR_IO : PF_OK, p);
    vc_die_on(scene_load(p, &s), p);
    FILE *f = fopen(path2, "w");
    vc_die_on(f && scene_write(&s, f) == PF_OK && fclose(f) == 0 ? PF_OK : PF_ERR_IO, "scene_write");
    vc_die_on(read_file(path2, &seeds[NS + k]) ? PF_ERR_IO : PF_OK, path2);
  }
  rng_state = seed ? seed : 1;
  long valid = 0, errors = 0, bad = 0;
  buf d = {malloc(MAXF), 0};
  for (long it = 0; it < iterations && d.b; it++) {
    const buf *s0 = &seeds[pick(2 * NS)];
    memcpy(d.b, s0->b, s0->n);
    d.n = s0->n;
    int nm = 1 + (int)pick(4), ok = 0;
    for (int m = 0; m < nm; m++) mutate(&d, seeds, 2 * NS);
    if (write_file(path, d.b, d.n)) vc_die_on(PF_ERR_IO, path);
    const char *why = check_file(path, path2, &ok);
    if (!why) why = check_override(&d);
    valid += ok;
    errors += !ok;
    if (why) {
      snprintf(fail, sizeof fail, "%s/fuzz_failure_%ld.ini", out, bad);
      write_file(fail, d.b, d.n);
      vc_expect(0, "iteration %ld: %s (input kept as %s; message: %.300s)", it, why, fail, pf_error_message());
      if (++bad >= 10) break;
    }
  }
  remove(path);
  remove(path2);
  free(d.b);
  for (int k = 0; k < 2 * NS; k++) free(seeds[k].b);
  printf("fuzz_scene: %ld mutated scene files (seed %llu): %ld valid scenes, %ld clean errors, %ld bad\n",
         valid + errors, seed, valid, errors, bad);
  vc_expect(valid > 0 && errors > 0, "both outcomes occur (%ld valid, %ld errors)", valid, errors);
  return vc_finish("fuzz_scene");
}
