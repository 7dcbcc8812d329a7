/* scene: one table (scene_keys) describes every section.key: its type, place in the struct, range,
 * default and meaning.  Defaults, parsing, range checks, scene_write and docs/scenes.md all
 * follow it.
 *
 * Files are read with inih through a line reader (read_line) that counts lines (this inih has
 * no line number in the handler), strips leading blanks (so indented lines are never taken as
 * multi-line continuations), rejects over-long lines, syntax errors and unknown sections, and
 * stops the parse at the first error, so there is exactly one message.
 */
#include "scene.h"

#include <ctype.h>
#include <errno.h>
#include <fenv.h>
#include <limits.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include <ini.h>

#include "pf_util.h"

#include "scene_keys.h"

/* ---- small helpers ---- */

/* Propagate a failure without a "called from" frame: input messages stay one line. */
#define PASS(expr) do { if ((st = (expr)) != PF_OK) goto done; } while (0)

static double *real_at(scene *s, const key_info *k) { return (double *)((char *)s + k->off); }
static int *int_at(scene *s, const key_info *k) { return (int *)((char *)s + k->off); }
static double real_of(const scene *s, int k) { return *(const double *)((const char *)s + scene_keys[k].off); }
static int int_of(const scene *s, int k) { return *(const int *)((const char *)s + scene_keys[k].off); }
static int flag_of(const scene *s, int k) { return *(const int *)((const char *)s + scene_keys[k].flag_off); }

static int key_index(const char *section, const char *name)
{
  for (int k = 0; k < SCENE_NKEYS; k++)
    if (!strcasecmp(scene_keys[k].section, section) && !strcasecmp(scene_keys[k].name, name)) return k;
  return -1;
}

static int section_index(const char *section)
{
  for (int i = 0; scene_sections[i]; i++)
    if (!strcasecmp(scene_sections[i], section)) return i;
  return -1;
}

/* Levenshtein distance of a and b, ignoring case (99 for very long strings). */
static int edit_distance(const char *a, const char *b)
{
  size_t na = strlen(a), nb = strlen(b);
  int row[64];
  if (na >= 63 || nb >= 63) return 99;
  for (size_t j = 0; j <= nb; j++) row[j] = (int)j;
  for (size_t i = 1; i <= na; i++) {
    int diag = row[0];
    row[0] = (int)i;
    for (size_t j = 1; j <= nb; j++) {
      int up = row[j], cost = tolower((unsigned char)a[i - 1]) != tolower((unsigned char)b[j - 1]);
      int best = diag + cost;
      if (up + 1 < best) best = up + 1;
      if (row[j - 1] + 1 < best) best = row[j - 1] + 1;
      row[j] = best;
      diag = up;
    }
  }
  return row[nb];
}

/* The key closest to name (distance <= 2 and shorter than the key; own section preferred). */
static int closest_key(const char *section, const char *name)
{
  int best = -1, best_score = 1000;
  for (int k = 0; k < SCENE_NKEYS; k++) {
    int d = edit_distance(name, scene_keys[k].name);
    if (d > 2 || d >= (int)strlen(scene_keys[k].name)) continue;
    int score = 2 * d + (strcasecmp(scene_keys[k].section, section) != 0);
    if (score < best_score) best = k, best_score = score;
  }
  return best;
}

static int closest_section(const char *section)
{
  int best = -1, best_d = 3;
  for (int i = 0; scene_sections[i]; i++) {
    int d = edit_distance(section, scene_sections[i]);
    if (d < best_d && d < (int)strlen(scene_sections[i])) best = i, best_d = d;
  }
  return best;
}

/* "a, b, c" */
static void join_words(const char *const *w, char *buf, size_t n)
{
  buf[0] = '\0';
  for (int i = 0; w[i]; i++) {
    size_t len = strlen(buf);
    snprintf(buf + len, n - len, "%s%s", i ? ", " : "", w[i]);
  }
}

/* What key k accepts: "dt > 0", "-45 < slant_deg < 45", "one of: stokes, off", ... */
static void allowed_text(const key_info *K, char *buf, size_t n)
{
  char lo[40] = "", hi[40] = "", words[200];
  if (K->type == T_CHOICE) {
    join_words(K->choices, words, sizeof words);
    snprintf(buf, n, "one of: %s", words);
    return;
  }
  const char *what = K->type == T_INT ? "integer " : "";
  int has_lo = isfinite(K->lo), has_hi = isfinite(K->hi) && !(K->type == T_INT && K->hi == INT_MAX);
  if (has_lo) snprintf(lo, sizeof lo, "%g %s ", K->lo, K->lo_open ? "<" : "<=");
  if (has_hi) snprintf(hi, sizeof hi, " %s %g", K->hi_open ? "<" : "<=", K->hi);
  if (has_lo && !has_hi) snprintf(buf, n, "%s%s %s %g", what, K->name, K->lo_open ? ">" : ">=", K->lo);
  else if (has_lo || has_hi) snprintf(buf, n, "%s%s%s%s", what, lo, K->name, hi);
  else snprintf(buf, n, "any finite %s", K->type == T_INT ? "integer" : "number");
  if (K->type == T_ETA) {
    size_t len = strlen(buf);
    snprintf(buf + len, n - len, ", or the word eta_out");
  }
}

static int in_range(const key_info *K, double x)
{
  return (K->lo_open ? x > K->lo : x >= K->lo) && (K->hi_open ? x < K->hi : x <= K->hi);
}

/* Why a value failed to parse (index into WHY). */
enum { P_OK, P_SYNTAX, P_NONFINITE, P_NOT_INT, P_INT_RANGE, P_UNDERFLOW };
static const char *const WHY[] = {"", "not a number", "not a finite number", "not an integer",
                                  "integer out of range", "underflows (too small for a double)"};

/* x = text as a finite real (strtod syntax, the whole text). */
static int parse_real(const char *text, double *x)
{
  fenv_t env;
  char *end;
  feholdexcept(&env); /* strtod raises FE_OVERFLOW for 1e999: no trap in Debug builds */
  errno = 0;
  *x = strtod(text, &end);
  int range = errno == ERANGE;
  fesetenv(&env);
  if (end == text || *end != '\0') return P_SYNTAX;
  if (!isfinite(*x) || (range && fabs(*x) > 1.0)) return P_NONFINITE;
  return range ? P_UNDERFLOW : P_OK;
}

/* v = text as a decimal int (a number such as 1.5 or 1e3 is P_NOT_INT). */
static int parse_int(const char *text, int *v)
{
  double x;
  char *end;
  int r = parse_real(text, &x);
  if (r != P_OK) return r;
  errno = 0;
  long l = strtol(text, &end, 10);
  if (end == text || *end != '\0') return P_NOT_INT;
  if (errno == ERANGE || l < INT_MIN || l > INT_MAX) return P_INT_RANGE;
  *v = (int)l;
  return P_OK;
}

/* The word of choice v, or "?" when v is not a valid choice. */
static const char *choice_word(const key_info *K, int v)
{
  int n = 0;
  while (K->choices[n]) n++;
  return v >= 0 && v < n ? K->choices[v] : "?";
}

static int choice_index(const key_info *K, const char *text)
{
  for (int i = 0; K->choices[i]; i++)
    if (!strcasecmp(K->choices[i], text)) return i;
  return -1;
}

/* Sides of eta_0 that were not set explicitly follow eta_out. */
static void resolve_eta(scene *s)
{
  if (!s->model.eta_out_left_set) s->model.eta_out_left = s->model.eta_out;
  if (!s->model.eta_out_right_set) s->model.eta_out_right = s->model.eta_out;
}

/* ---- setting one key ---- */

#define SHOW(text) (*(text) ? (text) : "\"\"")

/* Key k = text; where ("FILE:LINE" or "command line") starts every message. */
static int set_value(scene *s, int k, const char *text, const char *where)
{
  const key_info *K = &scene_keys[k];
  char need[256];
  int st = PF_OK, r, v;
  double x;
  allowed_text(K, need, sizeof need);
  if (K->type == T_CHOICE) {
    int c = choice_index(K, text);
    PF_CHECK(c >= 0, PF_ERR_INPUT, "%s: %s.%s = %s: not a valid choice, need %s", where, K->section,
             K->name, SHOW(text), need);
    *int_at(s, K) = c;
  } else if (K->type == T_INT) {
    r = parse_int(text, &v);
    PF_CHECK(r == P_OK, PF_ERR_INPUT, "%s: %s.%s = %s: %s, need %s", where, K->section, K->name, SHOW(text),
             WHY[r], need);
    PF_CHECK(in_range(K, v), PF_ERR_INPUT, "%s: %s.%s = %s: out of range, need %s", where, K->section,
             K->name, text, need);
    *int_at(s, K) = v;
  } else if (K->type == T_ETA && !strcasecmp(text, "eta_out")) {
    *(int *)((char *)s + K->flag_off) = 0;
  } else {
    r = parse_real(text, &x);
    PF_CHECK(r == P_OK, PF_ERR_INPUT, "%s: %s.%s = %s: %s, need %s", where, K->section, K->name, SHOW(text),
             WHY[r], need);
    PF_CHECK(in_range(K, x), PF_ERR_INPUT, "%s: %s.%s = %s: out of range, need %s", where, K->section,
             K->name, text, need);
    *real_at(s, K) = x;
    if (K->type == T_ETA) *(int *)((char *)s + K->flag_off) = 1;
  }
  resolve_eta(s);
done:
  return st;
}

/* section.name = value from `where`; line > 0 for a file line, -1 for the command line. */
static int assign(scene *s, const char *section, const char *name, const char *value,
                  const char *where, int line)
{
  int st = PF_OK, k, i;
  char sections[200];
  join_words(scene_sections, sections, sizeof sections);
  if (!*section) {
    k = closest_key("", name);
    PF_CHECK(0, PF_ERR_INPUT, "%s: %s = %s: key outside any section%s%s%s%s%s", where, name, SHOW(value),
             k >= 0 ? " (did you mean " : "", k >= 0 ? scene_keys[k].section : "", k >= 0 ? "." : "",
             k >= 0 ? scene_keys[k].name : "", k >= 0 ? "?)" : "");
  }
  if (section_index(section) < 0) {
    i = closest_section(section);
    PF_CHECK(0, PF_ERR_INPUT, "%s: %s.%s = %s: unknown section [%s]%s%s%s; sections: %s", where, section,
             name, SHOW(value), section, i >= 0 ? " (did you mean [" : "", i >= 0 ? scene_sections[i] : "",
             i >= 0 ? "]?)" : "", sections);
  }
  PF_CHECK(*name, PF_ERR_INPUT, "%s: [%s] = %s: missing key name before '='", where, section, SHOW(value));
  k = key_index(section, name);
  if (k < 0) {
    k = closest_key(section, name);
    PF_CHECK(0, PF_ERR_INPUT, "%s: %s.%s = %s: unknown key in [%s]%s%s%s%s%s", where, section, SHOW(name),
             SHOW(value), section, k >= 0 ? " (did you mean " : "", k >= 0 ? scene_keys[k].section : "",
             k >= 0 ? "." : "", k >= 0 ? scene_keys[k].name : "", k >= 0 ? "?)" : "");
  }
  PF_CHECK(line < 0 || s->line[k] <= 0, PF_ERR_INPUT, "%s: %s.%s = %s: duplicate key, already set on line %d",
           where, scene_keys[k].section, scene_keys[k].name, SHOW(value), s->line[k]);
  PASS(set_value(s, k, value, where));
  s->line[k] = line;
done:
  return st;
}

/* ---- reading a file ---- */

typedef struct {
  scene *s;
  FILE *f;
  const char *path;
  int line; /* lines read = the line inih is parsing */
  int st;   /* first error */
} load_ctx;

static void trim_copy(char *dst, size_t n, const char *src, size_t len)
{
  while (len && isspace((unsigned char)*src)) src++, len--;
  while (len && isspace((unsigned char)src[len - 1])) len--;
  if (len >= n) len = n - 1;
  memcpy(dst, src, len);
  dst[len] = '\0';
}

/* Syntax and section checks of one line (leading blanks removed) before inih sees it. */
static int check_line(const load_ctx *c, const char *p)
{
  int st = PF_OK;
  char text[96], name[64], sections[200];
  trim_copy(text, sizeof text, p, strlen(p));
  if (!*p || strchr(";#\r\n", *p)) goto done;
  if (*p == '[') {
    const char *end = strchr(p, ']'), *rest = end ? end + 1 : NULL;
    PF_CHECK(end, PF_ERR_INPUT, "%s:%d: syntax error: %s: missing ']'", c->path, c->line, text);
    while (*rest && isspace((unsigned char)*rest)) rest++;
    PF_CHECK(!*rest || *rest == ';' || *rest == '#', PF_ERR_INPUT,
             "%s:%d: syntax error: %s: text after the section name", c->path, c->line, text);
    trim_copy(name, sizeof name, p + 1, (size_t)(end - p - 1));
    int i = section_index(name), j = closest_section(name);
    join_words(scene_sections, sections, sizeof sections);
    PF_CHECK(i >= 0, PF_ERR_INPUT, "%s:%d: [%s]: unknown section%s%s%s; sections: %s", c->path, c->line,
             name, j >= 0 ? " (did you mean [" : "", j >= 0 ? scene_sections[j] : "", j >= 0 ? "]?)" : "", sections);
  } else {
    PF_CHECK(strpbrk(p, "=:"), PF_ERR_INPUT, "%s:%d: syntax error: \"%s\" is neither [section] nor key = value",
             c->path, c->line, text);
  }
done:
  return st;
}

/* Byte i of the line str (n bytes) is a control character that a scene file may not hold: any
 * below 0x20 or 0x7f but tab, the newline and a carriage return before it (a NUL would cut the
 * line short unseen; a carriage return inside it, an escape, ... would garble the messages). */
static int bad_control(const char *str, size_t n, size_t i)
{
  unsigned char u = (unsigned char)str[i];
  if (u == '\t' || u == '\n' || (u == '\r' && (i + 1 == n || str[i + 1] == '\n'))) return 0;
  return u < 0x20 || u == 0x7f;
}

/* fgets-style reader for ini_parse_stream: counts lines, rejects control characters and
 * over-long lines, and stops at the first error. */
static char *read_line(char *str, int num, void *stream)
{
  load_ctx *c = stream;
  size_t n = 0;
  int ch = 0;
  if (c->st != PF_OK) return NULL;
  while (n + 1 < (size_t)num && (ch = getc(c->f)) != EOF) {
    str[n++] = (char)ch;
    if (ch == '\n') break;
  }
  if (n == 0) return NULL;
  str[n] = '\0';
  c->line++;
  if (str[n - 1] != '\n' && n + 1 == (size_t)num && (ch = getc(c->f)) != EOF) {
    c->st = pf_error(PF_ERR_INPUT, __FILE__, __LINE__, "%s:%d: line longer than %d characters", c->path, c->line,
                     num - 2);
    return NULL;
  }
  for (size_t i = 0; i < n; i++)
    if (bad_control(str, n, i)) {
      c->st = pf_error(PF_ERR_INPUT, __FILE__, __LINE__, "%s:%d: control character 0x%02x at column %zu: a scene "
                       "file is plain text", c->path, c->line, (unsigned char)str[i], i + 1);
      return NULL;
    }
  char *p = str;
  if (c->line == 1 && !strncmp(p, "\xEF\xBB\xBF", 3)) p += 3;
  while (*p == ' ' || *p == '\t') p++;
  memmove(str, p, strlen(p) + 1);
  c->st = check_line(c, str);
  return c->st == PF_OK ? str : NULL;
}

static int on_key(void *user, const char *section, const char *name, const char *value)
{
  load_ctx *c = user;
  char where[SCENE_SOURCE_MAX + 32], sec[64];
  if (c->st != PF_OK) return 0;
  snprintf(where, sizeof where, "%s:%d", c->path, c->line);
  trim_copy(sec, sizeof sec, section, strlen(section));
  c->st = assign(c->s, sec, name, value ? value : "", where, c->line);
  return c->st == PF_OK;
}

/* ---- public API ---- */

int scene_defaults(scene *s)
{
  int st = PF_OK;
  PF_CHECK(s, PF_ERR_ARG, "scene_defaults: s is NULL");
  memset(s, 0, sizeof *s);
  for (int k = 0; k < SCENE_NKEYS; k++) {
    const key_info *K = &scene_keys[k];
    if (K->type == T_INT || K->type == T_CHOICE) *int_at(s, K) = (int)K->def;
    else *real_at(s, K) = K->def;
  }
  resolve_eta(s);
done:
  return st;
}

int scene_load(const char *path, scene *s)
{
  int st = PF_OK, r;
  FILE *f = NULL;
  PF_CHECK(path && s, PF_ERR_ARG, "scene_load: NULL argument");
  PASS(scene_defaults(s));
  snprintf(s->source, sizeof s->source, "%s", path);
  f = fopen(path, "r");
  PF_CHECK(f, PF_ERR_IO, "cannot open scene file %s: %s", path, strerror(errno));
  load_ctx c = {s, f, path, 0, PF_OK};
  r = ini_parse_stream(read_line, &c, on_key, &c);
  if (c.st != PF_OK) {
    st = c.st;
    goto done;
  }
  PF_CHECK(!ferror(f), PF_ERR_IO, "%s:%d: read error", path, c.line);
  PF_CHECK(r != -2, PF_ERR_MEM, "%s: out of memory while parsing", path);
  PF_CHECK(r == 0, PF_ERR_INPUT, "%s:%d: syntax error", path, r);
done:
  if (f) fclose(f);
  return st;
}

int scene_override(scene *s, const char *assignment)
{
  int st = PF_OK;
  char sec[64], name[64], value[256];
  PF_CHECK(s && assignment, PF_ERR_ARG, "scene_override: NULL argument");
  for (size_t i = 0, n = strlen(assignment); i < n; i++)
    PF_CHECK(!bad_control(assignment, n, i) && assignment[i] != '\n' && assignment[i] != '\r', PF_ERR_INPUT,
             "command line: control character 0x%02x at position %zu of an override", (unsigned char)assignment[i],
             i + 1);
  const char *eq = strchr(assignment, '='), *dot = strchr(assignment, '.');
  PF_CHECK(eq && dot && dot < eq, PF_ERR_INPUT, "command line: \"%s\": expected section.key=value", assignment);
  trim_copy(sec, sizeof sec, assignment, (size_t)(dot - assignment));
  trim_copy(name, sizeof name, dot + 1, (size_t)(eq - dot - 1));
  trim_copy(value, sizeof value, eq + 1, strlen(eq + 1));
  PF_CHECK(*sec && *name, PF_ERR_INPUT, "command line: \"%s\": expected section.key=value", assignment);
  PASS(assign(s, sec, name, value, "command line", -1));
done:
  return st;
}

/* ---- validation ---- */

static int is_default(const scene *s, int k)
{
  const key_info *K = &scene_keys[k];
  if (K->type == T_INT || K->type == T_CHOICE) return int_of(s, k) == (int)K->def;
  if (K->type == T_ETA) return !flag_of(s, k);
  return real_of(s, k) == K->def;
}

/* Where key k was set: "FILE:LINE", "command line", "FILE (default)", ... */
static const char *origin(const scene *s, int k, char *buf, size_t n)
{
  if (s->line[k] > 0) snprintf(buf, n, "%s:%d", s->source, s->line[k]);
  else if (s->line[k] < 0) snprintf(buf, n, "command line");
  else if (!is_default(s, k)) snprintf(buf, n, "set by the program");
  else if (*s->source) snprintf(buf, n, "%s (default)", s->source);
  else snprintf(buf, n, "default");
  return buf;
}

static const char *value_text(const scene *s, int k, char *buf, size_t n)
{
  const key_info *K = &scene_keys[k];
  if (K->type == T_CHOICE) snprintf(buf, n, "%s", choice_word(K, int_of(s, k)));
  else if (K->type == T_INT) snprintf(buf, n, "%d", int_of(s, k));
  else snprintf(buf, n, "%g", real_of(s, k));
  return buf;
}

/* "section.key = value (where)" for the other keys named in a message. */
static const char *also(const scene *s, int k, char *buf, size_t n)
{
  char v[64], o[SCENE_SOURCE_MAX + 32];
  if (s->line[k] == 0 && is_default(s, k)) snprintf(o, sizeof o, "default");
  else origin(s, k, o, sizeof o);
  snprintf(buf, n, "%s.%s = %s (%s)", scene_keys[k].section, scene_keys[k].name, value_text(s, k, v, sizeof v), o);
  return buf;
}

/* Each key alone: type, range, choice. */
static int validate_key(const scene *s, int k)
{
  const key_info *K = &scene_keys[k];
  char o[SCENE_SOURCE_MAX + 32], v[64], need[256];
  int st = PF_OK, ok;
  allowed_text(K, need, sizeof need);
  value_text(s, k, v, sizeof v);
  if (K->type == T_CHOICE) {
    ok = strcmp(choice_word(K, int_of(s, k)), "?") != 0;
  } else if (K->type == T_INT) {
    ok = in_range(K, int_of(s, k));
  } else {
    ok = isfinite(real_of(s, k)) && in_range(K, real_of(s, k));
  }
  PF_CHECK(ok, PF_ERR_INPUT, "%s: %s.%s = %s: out of range, need %s", origin(s, k, o, sizeof o), K->section,
           K->name, v, need);
  if (K->type == T_ETA && !flag_of(s, k))
    PF_CHECK(real_of(s, k) == s->model.eta_out, PF_ERR_INPUT,
             "%s: %s.%s = %s is not set, so it must equal model.eta_out = %g (change eta_out with "
             "scene_override)",
             origin(s, k, o, sizeof o), K->section, K->name, v, s->model.eta_out);
done:
  return st;
}

/* Primary key k failed a consistency check: "ORIGIN: section.key = VALUE" + the rest (which
 * starts with ": " or " is ..."). */
#define FAIL_AT(k, ...)                                                                              \
  do {                                                                                               \
    char o_[SCENE_SOURCE_MAX + 32], v_[64], m_[1024];                                               \
    snprintf(m_, sizeof m_, __VA_ARGS__);                                                            \
    st = pf_error(PF_ERR_INPUT, __FILE__, __LINE__, "%s: %s.%s = %s%s", origin(s, k, o_, sizeof o_),  \
                  scene_keys[k].section, scene_keys[k].name, value_text(s, k, v_, sizeof v_), m_);               \
    goto done;                                                                                       \
  } while (0)

static double wall_radius(const scene *s, double z)
{
  return s->domain.radius + tan(s->domain.slant_deg * PF_PI / 180.0) * z;
}

#define KEY(sec, name) key_index(sec, name)

static int validate_channel(const scene *s)
{
  int st = PF_OK;
  char a[600], b[600];
  double half = 0.5 * s->domain.length, rmin = fmin(wall_radius(s, -half), wall_radius(s, half));
  if (!(rmin > 0))
    FAIL_AT(KEY("domain", "slant_deg"), ": the wall radius radius + tan(slant_deg) z falls to %g at an "
            "end of the channel; it must stay positive (%s; %s)", rmin,
            also(s, KEY("domain", "radius"), a, sizeof a), also(s, KEY("domain", "length"), b, sizeof b));
  if (s->cell.shape == SCENE_CIGAR && !(s->cell.length >= s->cell.height))
    FAIL_AT(KEY("cell", "length"), ": a cigar needs length >= height (%s)",
            also(s, KEY("cell", "height"), a, sizeof a));
done:
  return st;
}

static int validate_mesh(const scene *s)
{
  int st = PF_OK;
  char a[600];
  double eps = s->model.eps;
  if (!(s->numerics.h_bulk >= s->numerics.h_int))
    FAIL_AT(KEY("numerics", "h_bulk"), ": need h_bulk >= h_int (%s)",
            also(s, KEY("numerics", "h_int"), a, sizeof a));
  if (!(s->numerics.h_int <= eps))
    FAIL_AT(KEY("numerics", "h_int"), " is too coarse for eps = %g: need h_int <= eps (%s)", eps,
            also(s, KEY("model", "eps"), a, sizeof a));
  if (s->numerics.substep_courant > 0 && s->numerics.max_substeps < 2)
    FAIL_AT(KEY("numerics", "max_substeps"), " leaves substep_courant = %g nothing to do: need max_substeps >= 2",
            s->numerics.substep_courant);
  if (s->numerics.time_scheme == SCENE_TIME_BDF2 && s->model.coupling == SCENE_COUPLING_MONOLITHIC)
    FAIL_AT(KEY("numerics", "time_scheme"), " = bdf2 needs the split step (%s)",
            also(s, KEY("model", "coupling"), a, sizeof a));
done:
  return st;
}

/* A cell is the set of points within a (cap radius) of the axis segment [zc - l, zc + l]
 * (cigar: a = height/2, l = length/2 - a; sphere: a = radius, l = 0).  It clears the straight
 * wall iff a < R(z) cos(slant) at the end of the segment where R is smaller.  With count = 2
 * the centres are center -/+ spacing/2.  Diffuse interfaces need 2 eps of room to the channel
 * ends and between two cells. */
static int validate_cells(const scene *s)
{
  int st = PF_OK, cigar = s->cell.shape == SCENE_CIGAR, n = s->cell.count;
  double a = cigar ? 0.5 * s->cell.height : s->cell.radius, l = cigar ? 0.5 * s->cell.length - a : 0;
  double half = 0.5 * s->domain.length, room = 2 * s->model.eps;
  double cosa = cos(s->domain.slant_deg * PF_PI / 180.0), zc[2] = {s->cell.center, s->cell.center};
  char b1[600], b2[600], b3[600], b4[600] = "";
  if (n == 0) return PF_OK; /* no cell: nothing to fit */
  if (n == 2) zc[0] -= 0.5 * s->cell.spacing, zc[1] += 0.5 * s->cell.spacing;
  if (n == 2 && !(s->cell.spacing - 2 * (l + a) >= room))
    FAIL_AT(KEY("cell", "spacing"), ": the two cells (each %g long) overlap or come closer than 2 eps: "
            "need spacing >= %g (%s)", 2 * (l + a), 2 * (l + a) + room,
            also(s, KEY("model", "eps"), b1, sizeof b1));
  for (int i = 0; i < n; i++) {
    double z = wall_radius(s, zc[i] - l) < wall_radius(s, zc[i] + l) ? zc[i] - l : zc[i] + l;
    double d = wall_radius(s, z) * cosa;
    if (!(a < d))
      FAIL_AT(KEY("cell", cigar ? "height" : "radius"), ": the cell does not fit in the channel: need "
              "%s = %g < distance to the wall %g at z = %g (%s; %s)", cigar ? "height/2" : "radius", a, d, z,
              also(s, KEY("domain", "radius"), b1, sizeof b1),
              also(s, KEY("domain", "slant_deg"), b2, sizeof b2));
  }
  double z0 = zc[0] - l - a, z1 = zc[n - 1] + l + a;
  if (n == 2) snprintf(b4, sizeof b4, "; %.590s", also(s, KEY("cell", "spacing"), b3, sizeof b3));
  if (!(z0 >= -half + room && z1 <= half - room))
    FAIL_AT(KEY("cell", "center"), ": the %s z in [%g, %g], which must lie within [%g, %g] (the channel "
            "less 2 eps at each end) (%s; %s; %s%s)", n == 2 ? "cells span" : "cell spans", z0, z1,
            -half + room, half - room, also(s, KEY("domain", "length"), b1, sizeof b1),
            also(s, KEY("cell", cigar ? "length" : "radius"), b2, sizeof b2),
            also(s, KEY("model", "eps"), b3, sizeof b3), b4);
done:
  return st;
}

/* The initial concentration stays >= 0 (|P_mode| <= 1). */
static int validate_init(const scene *s)
{
  int st = PF_OK;
  char a[600];
  double c0 = s->init.c0;
  if (s->init.concentration == SCENE_INIT_NOISE && !(s->init.width <= 2 * c0))
    FAIL_AT(KEY("init", "width"), ": the noise would make c negative: need width <= 2 c0 = %g (%s)", 2 * c0,
            also(s, KEY("init", "c0"), a, sizeof a));
  if (s->init.concentration == SCENE_INIT_MODE && !(fabs(s->init.amplitude) <= c0))
    FAIL_AT(KEY("init", "amplitude"), ": the mode would make c negative: need |amplitude| <= c0 = %g (%s)",
            c0, also(s, KEY("init", "c0"), a, sizeof a));
done:
  return st;
}

int scene_validate(const scene *s)
{
  int st = PF_OK;
  PF_CHECK(s, PF_ERR_ARG, "scene_validate: s is NULL");
  for (int k = 0; k < SCENE_NKEYS; k++) PASS(validate_key(s, k));
  PASS(validate_channel(s));
  PASS(validate_mesh(s));
  PASS(validate_cells(s));
  PASS(validate_init(s));
done:
  return st;
}

/* ---- writing ---- */

/* Shortest %g text that reads back as exactly x, without an exponent for 1e-4 <= |x| < 1e17
 * (20, not 2e+01). */
static void format_real(double x, char *buf, size_t n)
{
  int e10 = x != 0 && isfinite(x) ? (int)floor(log10(fabs(x))) : 0, p0 = e10 >= -4 && e10 < 17 ? e10 + 1 : 1;
  for (int p = p0 < 1 ? 1 : p0; p <= 17; p++) {
    snprintf(buf, n, "%.*g", p, x);
    if (strtod(buf, NULL) == x) return;
  }
}

const char *scene_ends_name(scene_ends e)
{
  return e >= SCENE_ENDS_OPEN && e <= SCENE_ENDS_CLOSED ? scene_ends_words[e] : "?";
}

/* The value of key k as scene_write writes it (exact; value_text above is for messages). */
static void written_value(const scene *s, int k, char *v, size_t n)
{
  const key_info *K = &scene_keys[k];
  if (K->type == T_CHOICE) snprintf(v, n, "%s", choice_word(K, int_of(s, k)));
  else if (K->type == T_INT) snprintf(v, n, "%d", int_of(s, k));
  else if (K->type == T_ETA && !flag_of(s, k)) snprintf(v, n, "eta_out");
  else format_real(real_of(s, k), v, n);
}

int scene_first_difference(const scene *a, const scene *b, const char *const *skip, char *buf, size_t n)
{
  for (int k = 0; k < SCENE_NKEYS; k++) {
    const key_info *K = &scene_keys[k];
    char name[128], va[64], vb[64];
    snprintf(name, sizeof name, "%s.%s", K->section, K->name);
    int skipped = 0;
    for (int i = 0; skip && skip[i] && !skipped; i++) skipped = strcmp(skip[i], name) == 0;
    if (skipped) continue;
    /* eta values compare resolved: "eta_out" and the number it stands for are the same scene */
    int same = K->type == T_INT || K->type == T_CHOICE ? int_of(a, k) == int_of(b, k) : real_of(a, k) == real_of(b, k);
    if (same) continue;
    written_value(a, k, va, sizeof va);
    written_value(b, k, vb, sizeof vb);
    if (buf && n) snprintf(buf, n, "%s = %s against %s", name, va, vb);
    return k;
  }
  if (buf && n) *buf = 0;
  return -1;
}

/* text as comment lines "; ..." of at most 96 characters, broken at blanks where possible
 * (the reader rejects lines longer than inih's buffer).  Returns nonzero on a write error. */
static int write_comment(FILE *f, const char *text)
{
  enum { W = 94 };
  int bad = 0;
  size_t n = strlen(text);
  while (n > 0) {
    size_t len = n;
    if (len > W) {
      len = W;
      while (len > W / 2 && text[len] != ' ') len--;
      if (text[len] != ' ') len = W;
    }
    bad |= fprintf(f, "; %.*s\n", (int)len, text) < 0;
    text += len, n -= len;
    while (n > 0 && *text == ' ') text++, n--;
  }
  return bad;
}

int scene_write(const scene *s, FILE *f)
{
  int st = PF_OK, bad = 0, overrides = 0;
  char v[64], need[256], def[64], text[1024];
  PF_CHECK(s && f, PF_ERR_ARG, "scene_write: NULL argument");
  for (int k = 0; k < SCENE_NKEYS; k++) overrides |= s->line[k] < 0;
  snprintf(text, sizeof text, "pfcell scene, fully resolved%s%s%s. Every key with its meaning, allowed values "
           "and default (docs/scenes.md); loading this file gives the same scene.", *s->source ? " from " : "",
           s->source, overrides ? " and command-line overrides" : "");
  bad |= write_comment(f, text);
  for (int k = 0; k < SCENE_NKEYS; k++) {
    const key_info *K = &scene_keys[k];
    if (k == 0 || strcmp(K->section, scene_keys[k - 1].section)) bad |= fprintf(f, "\n[%s]\n", K->section) < 0;
    allowed_text(K, need, sizeof need);
    written_value(s, k, v, sizeof v);
    if (K->type == T_CHOICE) snprintf(def, sizeof def, "%s", K->choices[(int)K->def]);
    else if (K->type == T_ETA) snprintf(def, sizeof def, "eta_out");
    else snprintf(def, sizeof def, "%g", K->def);
    snprintf(text, sizeof text, "%s. Allowed: %s. Default: %s.", K->doc, need, def);
    bad |= write_comment(f, text);
    bad |= fprintf(f, "%s = %s\n", K->name, v) < 0;
  }
  bad |= fflush(f) != 0;
  PF_CHECK(!bad && !ferror(f), PF_ERR_IO, "scene_write: write failed: %s", strerror(errno));
done:
  return st;
}
