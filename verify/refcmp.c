/* refcmp: compare verification tables with their committed references (like Basilisk's .ref
 * files), entry by entry, within the tolerances of one committed file.
 *   refcmp TOLERANCES REF_DIR OUT_DIR TABLE...
 * compares OUT_DIR/TABLE with REF_DIR/TABLE for each TABLE; with REFCMP_BLESS=1 in the
 * environment it copies OUT_DIR/TABLE to REF_DIR/TABLE instead (make verify-bless).
 *
 * Tables are gnuplot files: '#' comment lines, blank lines between blocks, data rows of
 * whitespace-separated fields (numbers, or words such as a case name).  Comment lines and the
 * blank lines are not compared; the data rows must match one to one, with the same number of
 * fields.  A column's name is taken from the reference: the nearest comment line above the row
 * whose words before the first "(" (after an optional "block N:" prefix) are as many as the row
 * has fields; without one the columns are c1, c2, ...
 *
 * TOLERANCES is an ini file, one section per table name (the same section serves a table in
 * reports/verify/ and in reports/verify/fast/), one key per column name or glob pattern
 * (fnmatch; an exact name wins over patterns, patterns in file order):
 *   abs A | rel R | abs A rel R   |out - ref| <= A + R |ref|
 *   exact                          the same text (abs 0 for numbers)
 *   ignore                         not compared (timings)
 * Every column must have a tolerance and every exact name must be a column, so a renamed
 * column or a misspelt key fails instead of silently not comparing.  Words compare as text;
 * nan matches nan only, inf matches inf of the same sign.
 * Prints one line per entry outside its tolerance (table, row, column, value, reference,
 * difference, tolerance), with REFCMP_ALL=1 one line per compared entry with pass or FAIL (the
 * nightly's checks), with REFCMP_MARGIN=1 one line per compared column, "margin TABLE COLUMN
 * MAX_DIFF ROW SHARE" (the largest |out - ref| over the rows and the largest share of the tolerance
 * A + R |ref|, 1 at the tolerance; inf for a differing exact entry; verify/machines.sh), then one
 * line per table ending in pass or FAIL; exits 1 if any entry is outside, 2 on a missing file,
 * table or section. */
#include <errno.h>
#include <fnmatch.h>
#include <ini.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

enum { MAXCOL = 64, MAXTOL = 64, MAXPRINT = 40 };
typedef enum { TOL_NUM, TOL_EXACT, TOL_IGNORE } tol_kind;
typedef struct { char key[64]; tol_kind kind; double abs, rel; int used; } tol;
typedef struct { const char *want; tol t[MAXTOL]; int n, found, bad; } tol_set;

/* a table: data rows as lines, with the column names of each row */
typedef struct { char **line; char (*names)[MAXCOL][64]; int *lineno, n, cap; } table;

/* per column: the largest difference and share of the tolerance (REFCMP_MARGIN) */
enum { MAXMARGIN = 256 };
typedef struct { char col[64]; double diff, share; int row; } margin;
typedef struct { margin m[MAXMARGIN]; int n; } margin_set;

static void margin_add(margin_set *M, const char *col, const tol *t, double d, double ref, int ok, int row)
{
  if (t->kind == TOL_IGNORE) return;
  int k = 0;
  while (k < M->n && strcmp(M->m[k].col, col) != 0) k++;
  if (k == M->n) {
    if (M->n == MAXMARGIN) return;
    snprintf(M->m[k].col, sizeof M->m[k].col, "%s", col);
    M->m[k].diff = 0, M->m[k].share = 0, M->m[k].row = row, M->n++;
  }
  double bound = t->kind == TOL_NUM ? t->abs + t->rel * fabs(ref) : 0;
  double share = isnan(d) ? (ok ? 0 : INFINITY) : d == 0 ? 0 : bound > 0 ? d / bound : INFINITY;
  if (!isnan(d) && d > M->m[k].diff) M->m[k].diff = d;
  if (share > M->m[k].share) M->m[k].share = share, M->m[k].row = row;
}

static int parse_tol(const char *v, tol *t)
{
  char w1[16] = "", w2[16] = "";
  double a = 0, b = 0;
  int k = sscanf(v, "%15s %lf %15s %lf", w1, &a, w2, &b);
  t->kind = TOL_NUM, t->abs = 0, t->rel = 0;
  if (k == 1 && strcmp(w1, "exact") == 0) return t->kind = TOL_EXACT, 0;
  if (k == 1 && strcmp(w1, "ignore") == 0) return t->kind = TOL_IGNORE, 0;
  if (k != 2 && k != 4) return -1;
  for (int i = 0; i < k / 2; i++) {
    const char *w = i ? w2 : w1;
    double x = i ? b : a;
    if (!(x >= 0)) return -1;
    if (strcmp(w, "abs") == 0) t->abs = x;
    else if (strcmp(w, "rel") == 0) t->rel = x;
    else return -1;
  }
  return 0;
}

static int on_entry(void *user, const char *section, const char *key, const char *value)
{
  tol_set *s = user;
  if (strcmp(section, s->want) != 0) return 1;
  s->found = 1;
  if (s->n == MAXTOL || strlen(key) >= sizeof s->t[0].key) return s->bad = 1, 0;
  tol *t = &s->t[s->n];
  snprintf(t->key, sizeof t->key, "%s", key);
  t->used = 0;
  if (parse_tol(value, t) != 0) {
    fprintf(stderr, "refcmp: [%s] %s = %s: expected abs A, rel R, abs A rel R, exact or ignore\n", section, key,
            value);
    return s->bad = 1, 0;
  }
  s->n++;
  return 1;
}

static int is_pattern(const char *k) { return strpbrk(k, "*?[") != NULL; }

static tol *lookup(tol_set *s, const char *name)
{
  for (int i = 0; i < s->n; i++)
    if (!is_pattern(s->t[i].key) && strcmp(s->t[i].key, name) == 0) return &s->t[i];
  for (int i = 0; i < s->n; i++)
    if (is_pattern(s->t[i].key) && fnmatch(s->t[i].key, name, 0) == 0) return &s->t[i];
  return NULL;
}

static int split(char *s, char **f, int max)
{
  int n = 0;
  for (char *p = strtok(s, " \t\r\n"); p; p = strtok(NULL, " \t\r\n"))
    if (n < max) f[n++] = p;
    else return max + 1;
  return n;
}

/* the column names a comment line gives for rows of nf fields, or 0 */
static int header_names(const char *comment, int nf, char names[MAXCOL][64])
{
  char buf[4096], *f[MAXCOL + 2];
  snprintf(buf, sizeof buf, "%s", comment + 1);
  char *paren = strchr(buf, '(');
  if (paren) *paren = '\0';
  int n = split(buf, f, MAXCOL + 1), s = 0;
  if (n >= 2 && strcmp(f[0], "block") == 0 && f[1][strlen(f[1]) - 1] == ':') s = 2;
  if (n - s != nf) return 0;
  for (int i = 0; i < nf; i++) {
    if (strlen(f[s + i]) >= 64 || strpbrk(f[s + i], "=,:;")) return 0;
    snprintf(names[i], 64, "%s", f[s + i]);
  }
  return 1;
}

static void table_free(table *t)
{
  for (int i = 0; i < t->n; i++) free(t->line[i]);
  free(t->line), free(t->names), free(t->lineno);
  memset(t, 0, sizeof *t);
}

static int table_read(const char *path, table *t)
{
  FILE *f = fopen(path, "r");
  if (!f) return fprintf(stderr, "refcmp: cannot read %s: %s\n", path, strerror(errno)), -1;
  char line[8192], comments[16][4096];
  int nc = 0, ln = 0;
  memset(t, 0, sizeof *t);
  while (fgets(line, sizeof line, f)) {
    ln++;
    char *p = line + strspn(line, " \t");
    if (*p == '#') {
      snprintf(comments[nc % 16], sizeof comments[0], "%s", p);
      nc++;
      continue;
    }
    if (*p == '\n' || *p == '\0' || *p == '\r') continue;
    if (t->n == t->cap) {
      t->cap = t->cap ? 2 * t->cap : 64;
      t->line = realloc(t->line, t->cap * sizeof *t->line);
      t->names = realloc(t->names, t->cap * sizeof *t->names);
      t->lineno = realloc(t->lineno, t->cap * sizeof *t->lineno);
      if (!t->line || !t->names || !t->lineno) exit(2);
    }
    char tmp[8192], *fl[MAXCOL + 2];
    snprintf(tmp, sizeof tmp, "%s", p);
    int nf = split(tmp, fl, MAXCOL);
    int named = 0;
    for (int k = nc - 1; k >= 0 && k >= nc - 16 && !named && nf <= MAXCOL; k--)
      named = header_names(comments[k % 16], nf, t->names[t->n]);
    for (int i = 0; !named && i < nf && i < MAXCOL; i++) snprintf(t->names[t->n][i], 64, "c%d", i + 1);
    t->line[t->n] = malloc(strlen(p) + 1);
    if (!t->line[t->n]) exit(2);
    strcpy(t->line[t->n], p);
    t->lineno[t->n++] = ln;
  }
  fclose(f);
  return 0;
}

static int as_number(const char *s, double *x)
{
  char *end;
  *x = strtod(s, &end);
  return end != s && *end == '\0';
}

/* 1 when out matches ref within t; *diff gets |out - ref| when both are numbers */
static int entry_ok(const char *out, const char *ref, const tol *t, double *diff)
{
  double a, b;
  int numbers = as_number(out, &a) && as_number(ref, &b);
  *diff = numbers ? fabs(a - b) : NAN;
  if (t->kind == TOL_IGNORE) return 1;
  if (t->kind == TOL_EXACT || !numbers) return strcmp(out, ref) == 0;
  if (isnan(a) || isnan(b)) return isnan(a) && isnan(b);
  if (isinf(a) || isinf(b)) return a == b;
  return *diff <= t->abs + t->rel * fabs(b);
}

static void tol_text(const tol *t, char *buf, size_t n)
{
  if (t->kind == TOL_EXACT) snprintf(buf, n, "exact");
  else snprintf(buf, n, "abs %.3g + rel %.3g", t->abs, t->rel);
}

/* every column of the reference has a tolerance, every exact key names a column */
static int check_names(const char *tolfile, tol_set *s, const table *R)
{
  int bad = 0;
  for (int i = 0; i < R->n; i++) {
    char l[8192], *f[MAXCOL + 2];
    snprintf(l, sizeof l, "%s", R->line[i]);
    int n = split(l, f, MAXCOL);
    for (int j = 0; j < n && j < MAXCOL; j++) {
      tol *t = lookup(s, R->names[i][j]);
      if (t) t->used = 1;
      else if (!bad++) fprintf(stderr, "refcmp: %s: [%s] has no tolerance for column %s\n", tolfile, s->want, R->names[i][j]);
    }
  }
  for (int k = 0; k < s->n; k++)
    if (!is_pattern(s->t[k].key) && !s->t[k].used && R->n > 0) {
      fprintf(stderr, "refcmp: %s: [%s] %s is not a column of the reference\n", tolfile, s->want, s->t[k].key);
      bad++;
    }
  return bad ? -1 : 0;
}

/* compare one table; returns the number of entries outside tolerance, or -1 */
static int compare(const char *tolfile, const char *name, const char *refpath, const char *outpath, int all,
                   margin_set *M)
{
  tol_set s = {name, {{"", 0, 0, 0, 0}}, 0, 0, 0};
  int st = ini_parse(tolfile, on_entry, &s);
  if (st != 0 || s.bad) return fprintf(stderr, "refcmp: %s: error at line %d\n", tolfile, st), -1;
  if (!s.found) return fprintf(stderr, "refcmp: %s: no section [%s]\n", tolfile, name), -1;
  table R, O;
  if (table_read(refpath, &R) != 0) return -1;
  if (table_read(outpath, &O) != 0) return table_free(&R), -1;
  int bad = 0, nent = 0;
  if (check_names(tolfile, &s, &R) != 0) return table_free(&R), table_free(&O), -1;
  if (O.n != R.n) {
    printf("refcmp: %s: %d data rows, the reference has %d\n", name, O.n, R.n);
    bad++;
  }
  for (int i = 0; i < O.n && i < R.n; i++) {
    char lo[8192], lr[8192], *fo[MAXCOL + 2], *fr[MAXCOL + 2];
    snprintf(lo, sizeof lo, "%s", O.line[i]);
    snprintf(lr, sizeof lr, "%s", R.line[i]);
    int no = split(lo, fo, MAXCOL), nr = split(lr, fr, MAXCOL);
    if (no != nr || nr > MAXCOL) {
      printf("refcmp: %s row %d (line %d): %d fields, the reference has %d\n", name, i + 1, O.lineno[i], no, nr);
      bad++;
      continue;
    }
    for (int j = 0; j < nr; j++) {
      const char *col = R.names[i][j];
      const tol *t = lookup(&s, col);
      double d;
      nent += t->kind != TOL_IGNORE;
      int ok = entry_ok(fo[j], fr[j], t, &d);
      double rv;
      if (M) margin_add(M, col, t, d, as_number(fr[j], &rv) ? rv : NAN, ok, i + 1);
      char tt[64];
      tol_text(t, tt, sizeof tt);
      if (all && t->kind != TOL_IGNORE)
        printf("check %s row %d column %s: value %s, reference %s, tolerance %s: %s\n", name, i + 1, col, fo[j], fr[j],
               tt, ok ? "pass" : "FAIL");
      if (ok) continue;
      if (++bad <= MAXPRINT)
        printf("refcmp: %s row %d (line %d) column %s: %s, reference %s, difference %.3g, tolerance %s\n", name, i + 1,
               O.lineno[i], col, fo[j], fr[j], d, tt);
    }
  }
  if (bad > MAXPRINT) printf("refcmp: %s: ... %d more\n", name, bad - MAXPRINT);
  for (int k = 0; M && k < M->n; k++)
    printf("margin %s %s %.3e %d %.3g\n", name, M->m[k].col, M->m[k].diff, M->m[k].row, M->m[k].share);
  printf("refcmp: %s: %d rows, %d entries compared, %d differences: %s\n", name, R.n, nent, bad, bad ? "FAIL" : "pass");
  table_free(&R), table_free(&O);
  return bad;
}

static int copy_file(const char *from, const char *to)
{
  FILE *a = fopen(from, "rb"), *b = a ? fopen(to, "wb") : NULL;
  char buf[65536];
  size_t n;
  int bad = !a || !b;
  while (!bad && (n = fread(buf, 1, sizeof buf, a)) > 0) bad = fwrite(buf, 1, n, b) != n;
  if (a) bad |= ferror(a), fclose(a);
  if (b) bad |= fclose(b) != 0;
  return bad ? -1 : 0;
}

int main(int argc, char **argv)
{
  if (argc < 5) {
    fprintf(stderr, "usage: %s TOLERANCES REF_DIR OUT_DIR TABLE...  (REFCMP_BLESS=1: copy OUT to REF)\n", argv[0]);
    return 2;
  }
  const char *bless = getenv("REFCMP_BLESS");
  int failed = 0, errors = 0;
  if (bless && strcmp(bless, "1") == 0 && mkdir(argv[2], 0777) != 0 && errno != EEXIST) {
    fprintf(stderr, "refcmp: cannot create %s: %s\n", argv[2], strerror(errno));
    return 2;
  }
  for (int k = 4; k < argc; k++) {
    char ref[2048], out[2048];
    snprintf(ref, sizeof ref, "%s/%s", argv[2], argv[k]);
    snprintf(out, sizeof out, "%s/%s", argv[3], argv[k]);
    if (bless && strcmp(bless, "1") == 0) {
      if (copy_file(out, ref) != 0) {
        fprintf(stderr, "refcmp: cannot copy %s to %s\n", out, ref);
        errors++;
      } else {
        printf("refcmp: blessed %s\n", ref);
      }
      continue;
    }
    const char *all = getenv("REFCMP_ALL"), *mg = getenv("REFCMP_MARGIN");
    static margin_set M;
    M.n = 0;
    int bad = compare(argv[1], argv[k], ref, out, all && strcmp(all, "1") == 0, mg && strcmp(mg, "1") == 0 ? &M : NULL);
    if (bad < 0) errors++;
    else failed += bad > 0;
  }
  return errors ? 2 : failed ? 1 : 0;
}
