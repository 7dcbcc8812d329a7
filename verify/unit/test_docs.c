/* docs: the README's equation map names files and functions that exist, and every docs/NAME.md
 * and notes/NAME.md the README names exists.
 *
 * The map is the Markdown table under "## Equation map": | paper | `file` | `fn`, `fn` |.  A
 * function counts as defined in a file when a line starts (column 0) with its return type and
 * qualifiers, or with the name itself, then the name and "(", and the first character after the
 * balanced parameter list (skipping blanks and comments) is "{".  Prototypes, calls, macros and
 * names that merely end with the wanted one do not count. */
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "unit.h"

#ifndef PFCELL_SOURCE_DIR
#define PFCELL_SOURCE_DIR "../.."
#endif

#define DOCS_MSG 4096

/* Whole file as a string (caller frees), NULL if it cannot be read. */
static char *docs_slurp(const char *rel)
{
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", PFCELL_SOURCE_DIR, rel);
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  char *buf = NULL;
  long n = fseek(f, 0, SEEK_END) == 0 ? ftell(f) : -1;
  if (n >= 0 && fseek(f, 0, SEEK_SET) == 0 && (buf = malloc((size_t)n + 1))) {
    if (fread(buf, 1, (size_t)n, f) != (size_t)n) n = 0;
    buf[n] = '\0';
  }
  fclose(f);
  return buf;
}

static int ident_char(char c) { return isalnum((unsigned char)c) || c == '_'; }

/* Skip blanks, newlines and C comments from s. */
static const char *skip_space(const char *s)
{
  for (;;) {
    while (isspace((unsigned char)*s)) s++;
    if (s[0] == '/' && s[1] == '*') {
      const char *e = strstr(s + 2, "*/");
      if (!e) return s + strlen(s);
      s = e + 2;
    } else if (s[0] == '/' && s[1] == '/') {
      while (*s && *s != '\n') s++;
    } else {
      return s;
    }
  }
}

/* The prefix [line, p) of a definition: empty, or type words and '*' starting at column 0. */
static int is_type_prefix(const char *line, const char *p)
{
  if (p == line) return 1;
  if (!(isalpha((unsigned char)*line) || *line == '_')) return 0;
  for (const char *q = line; q < p; q++)
    if (!(ident_char(*q) || *q == ' ' || *q == '\t' || *q == '*')) return 0;
  return p[-1] == ' ' || p[-1] == '\t' || p[-1] == '*';
}

/* 1 if text holds a definition of function name: a line "type ... name(...)" or "name(...)"
 * whose balanced parameter list is followed by "{". */
static int docs_defines(const char *text, const char *name)
{
  size_t len = strlen(name);
  for (const char *line = text; line && *line; line = strchr(line, '\n') ? strchr(line, '\n') + 1 : NULL) {
    const char *eol = strchr(line, '\n');
    if (!eol) eol = line + strlen(line);
    for (const char *p = line; p + len < eol; p++) {
      if (strncmp(p, name, len) != 0 || p[len] != '(' || !is_type_prefix(line, p)) continue;
      int depth = 0;
      const char *q = p + len;
      for (; *q; q++) {
        if (*q == '(') depth++;
        else if (*q == ')' && --depth == 0) break;
        else if (*q == ';' || *q == '{') break;
      }
      if (*q == ')' && *skip_space(q + 1) == '{') return 1;
    }
  }
  return 0;
}

/* Split the Markdown table row ln (NUL-terminated, no newline) into at most max cells at
 * unescaped '|'; the cells point into ln, which is modified.  Returns the number of cells. */
static int split_row(char *ln, char **cell, int max)
{
  int n = 0;
  char *s = strchr(ln, '|');
  if (!s) return 0;
  for (char *p = s + 1, *start = p; *p && n < max; p++) {
    if (*p == '|' && p[-1] != '\\') {
      *p = '\0';
      cell[n++] = start;
      start = p + 1;
    }
  }
  return n;
}

/* Next `...` span in s: copies it into out (size n) and returns the position after it. */
static const char *next_code(const char *s, char *out, size_t n)
{
  const char *a = strchr(s, '`'), *b = a ? strchr(a + 1, '`') : NULL;
  if (!b) return NULL;
  size_t k = (size_t)(b - a - 1) < n - 1 ? (size_t)(b - a - 1) : n - 1;
  memcpy(out, a + 1, k);
  out[k] = '\0';
  return b + 1;
}

static int is_ident(const char *s)
{
  if (!(isalpha((unsigned char)*s) || *s == '_')) return 0;
  while (*s && ident_char(*s)) s++;
  return *s == '\0';
}

static void msg_add(char *msg, const char *fmt, const char *a, const char *b)
{
  size_t k = strlen(msg);
  if (k + 1 < DOCS_MSG) snprintf(msg + k, DOCS_MSG - k, fmt, a, b);
}

/* Check one map row (cells[1] the file, cells[2] the functions); problems go to msg.
 * Returns the number of functions named. */
static int check_row(char **cell, char *msg)
{
  char file[256], fn[128];
  if (!next_code(cell[1], file, sizeof file)) {
    msg_add(msg, "  row without a `file`: %s%s\n", cell[1], "");
    return 0;
  }
  char *text = docs_slurp(file);
  if (!text) msg_add(msg, "  %s: no such file%s\n", file, "");
  int nfn = 0;
  for (const char *s = cell[2]; (s = next_code(s, fn, sizeof fn)); nfn++) {
    if (!is_ident(fn)) msg_add(msg, "  %s: `%s` is not a function name\n", file, fn);
    else if (text && !docs_defines(text, fn)) msg_add(msg, "  %s: no definition of %s\n", file, fn);
  }
  if (nfn == 0) msg_add(msg, "  %s: row names no function%s\n", file, "");
  free(text);
  return nfn;
}

/* Every (file, function) of the README's equation map exists. */
START_TEST(test_equation_map)
{
  char *readme = docs_slurp("README.md"), msg[DOCS_MSG] = "";
  ck_assert_msg(readme != NULL, "cannot read README.md");
  char *sec = strstr(readme, "\n## Equation map\n");
  ck_assert_msg(sec != NULL, "README.md has no section \"## Equation map\"");
  char *end = strstr(sec + 1, "\n## ");
  if (end) *end = '\0';
  int nrow = 0, nfn = 0, header = 1;
  char *save = NULL;
  for (char *ln = strtok_r(sec, "\n", &save); ln; ln = strtok_r(NULL, "\n", &save)) {
    char *cell[8];
    if (ln[0] != '|' || strspn(ln, "|-: ") == strlen(ln)) continue;
    if (header) {
      header = 0;
      continue;
    }
    ck_assert_msg(split_row(ln, cell, 8) == 3, "equation map row without 3 cells: %s", ln);
    nfn += check_row(cell, msg);
    nrow++;
  }
  free(readme);
  ck_assert_msg(nrow >= 10 && nfn >= 20, "equation map too short: %d rows, %d functions", nrow, nfn);
  ck_assert_msg(msg[0] == '\0', "README.md equation map:\n%s", msg);
}
END_TEST

/* Every docs/NAME.md and notes/NAME.md named in the README exists. */
START_TEST(test_doc_links)
{
  char *readme = docs_slurp("README.md"), msg[DOCS_MSG] = "";
  ck_assert_msg(readme != NULL, "cannot read README.md");
  const char *dirs[2] = {"docs/", "notes/"};
  int found[2] = {0, 0};
  for (int d = 0; d < 2; d++) {
    size_t k = strlen(dirs[d]);
    for (const char *p = readme; (p = strstr(p, dirs[d])); p += k) {
      if (p > readme && (ident_char(p[-1]) || p[-1] == '/')) continue;
      size_t n = k;
      while (ident_char(p[n]) || p[n] == '-' || p[n] == '.') n++;
      while (n > k && p[n - 1] == '.') n--; /* a sentence's full stop */
      if (n < k + 4 || strncmp(p + n - 3, ".md", 3) != 0) continue;
      char rel[256];
      snprintf(rel, sizeof rel, "%.*s", (int)n, p);
      char *text = docs_slurp(rel);
      if (!text) msg_add(msg, "  %s: no such file%s\n", rel, "");
      free(text);
      found[d]++;
    }
  }
  free(readme);
  ck_assert_msg(found[0] >= 4 && found[1] >= 1, "README.md names %d docs/ and %d notes/ files", found[0], found[1]);
  ck_assert_msg(msg[0] == '\0', "README.md links:\n%s", msg);
}
END_TEST

/* The definition finder itself: what counts and what must not. */
START_TEST(test_defines)
{
  const char *src = "int ch_step(ch *c, const double *x,\n            double *y)\n{\n  return 0;\n}\n"
                    "static double viscosity(const P *p) { return 1; }\n"
                    "const lin_stats *ext_stats(const ext *e) { return 0; }\n"
                    "void\nname_alone(void) /* c */\n{\n}\n"
                    "int proto_only(int a);\n"
                    "int caller(void)\n{\n  return ch_step(0, 0, 0) + called_only(1);\n}\n"
                    "#define macro_fn(x) { x }\n"
                    "static int xch_elem(void) { return 0; }\n";
  ck_assert(docs_defines(src, "ch_step"));
  ck_assert(docs_defines(src, "viscosity"));
  ck_assert(docs_defines(src, "ext_stats"));
  ck_assert(docs_defines(src, "name_alone"));
  ck_assert(docs_defines(src, "caller"));
  ck_assert(!docs_defines(src, "proto_only"));   /* prototype */
  ck_assert(!docs_defines(src, "called_only"));  /* call inside a body */
  ck_assert(!docs_defines(src, "macro_fn"));     /* macro */
  ck_assert(!docs_defines(src, "ch_elem"));      /* suffix of another name */
  ck_assert(!docs_defines(src, "ch_stepp"));     /* misspelt */
  ck_assert(!docs_defines(src, "ch_ste"));       /* prefix of a name */
}
END_TEST

Suite *suite_docs(void)
{
  Suite *s = suite_create("docs");
  TCase *tc = tcase_create("core");
  tcase_set_timeout(tc, UNIT_TIMEOUT);
  tcase_add_test(tc, test_defines);
  tcase_add_test(tc, test_equation_map);
  tcase_add_test(tc, test_doc_links);
  suite_add_tcase(s, tc);
  return s;
}
