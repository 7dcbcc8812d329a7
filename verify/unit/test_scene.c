/* scene: Table I defaults, the shipped scene files, write/load round trip, command-line
 * overrides, and a table of malformed scene files, each of which must fail with PF_ERR_INPUT
 * and one message naming the file, the line, the section.key and the offending value. */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "scene.h"
#include "unit.h"

#ifndef PFCELL_SOURCE_DIR
#define PFCELL_SOURCE_DIR "../.."
#endif

/* Temporary file holding text; path receives its name (caller unlinks). */
static void tmp_scene(const char *text, char *path, size_t n)
{
  snprintf(path, n, "/tmp/pfcell_scene_XXXXXX");
  int fd = mkstemp(path);
  ck_assert_msg(fd >= 0, "mkstemp failed");
  FILE *f = fdopen(fd, "w");
  ck_assert_ptr_nonnull(f);
  ck_assert_int_eq(fputs(text, f) >= 0, 1);
  ck_assert_int_eq(fclose(f), 0);
}

/* Whole file as a string (caller frees), NULL if it cannot be read. */
static char *slurp(const char *path)
{
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  rewind(f);
  char *buf = malloc((size_t)n + 1);
  if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) n = 0;
  if (buf) buf[n] = '\0';
  fclose(f);
  return buf;
}

/* The value part of a scene (everything before the provenance). */
static void assert_same_values(const scene *a, const scene *b)
{
  ck_assert_msg(memcmp(a, b, offsetof(scene, source)) == 0, "scenes differ after the round trip");
}

/* scene_write of s as a string (caller frees). */
static char *written(const scene *s)
{
  char path[64];
  tmp_scene("", path, sizeof path);
  FILE *f = fopen(path, "w");
  ck_assert_ptr_nonnull(f);
  ck_assert_int_eq(scene_write(s, f), PF_OK);
  fclose(f);
  char *text = slurp(path);
  unlink(path);
  ck_assert_ptr_nonnull(text);
  return text;
}

START_TEST(test_defaults)
{
  scene s;
  ck_assert_int_eq(scene_defaults(&s), PF_OK);
  /* Table I */
  ck_assert(s.numerics.dt == 0.01 && s.numerics.h_bulk == 0.25 && s.numerics.h_int == 5.52e-3);
  ck_assert(s.model.M == 1e-3 && s.model.eps == 0.02 && s.model.beta == 0.01 && s.model.alpha == 0.25);
  ck_assert(s.model.nu == 1 && s.model.eta_in == 1 && s.model.eta_out == 1 && s.model.Pe == 25);
  /* the rest of the brief */
  ck_assert(s.domain.length == 12 && s.domain.radius == 1 && s.domain.slant_deg == 0);
  ck_assert(s.cell.shape == SCENE_CIGAR && s.cell.length == 3.24 && s.cell.height == 1.84);
  ck_assert(s.cell.radius == 0.92 && s.cell.center == 0 && s.cell.count == 1 && s.cell.spacing == 4);
  ck_assert(s.model.flow == SCENE_FLOW_STOKES && s.model.interface == SCENE_INTERFACE_CH);
  ck_assert(s.model.surface == SCENE_SURFACE_ACTIVE && s.model.extension == SCENE_ON);
  ck_assert(s.model.coupling == SCENE_COUPLING_SPLIT && s.model.mu_laplacian == SCENE_LAPLACIAN_PLANAR);
  ck_assert(s.model.eta_out_left == 1 && s.model.eta_out_right == 1);
  ck_assert(!s.model.eta_out_left_set && !s.model.eta_out_right_set);
  ck_assert(s.model.friction_left == 0 && s.model.friction_right == 0 && s.model.friction_layer == 0.05);
  ck_assert(s.model.grad_cut == 1e-4 && s.model.diffusion_floor == 0.1);
  ck_assert(s.boundary.ends == SCENE_ENDS_OPEN && s.boundary.u_in == 0);
  ck_assert(s.boundary.p_left == 0 && s.boundary.p_right == 0);
  ck_assert(s.init.concentration == SCENE_INIT_NOISE && s.init.c0 == 1 && s.init.width == 0.1);
  ck_assert(s.init.mode == 1 && s.init.amplitude == 0.002 && s.init.seed == 1);
  ck_assert(s.numerics.t_end == 15 && s.numerics.adapt_interval == 10 && s.numerics.adapt_margin == 2);
  ck_assert(s.numerics.ordering == SCENE_ORDER_DEFAULT);
  ck_assert(s.output.table_interval == 0.1 && s.output.field_interval == 1);
  ck_assert(s.output.checkpoint_interval == 1);
  for (int k = 0; k < SCENE_NKEYS; k++) ck_assert_int_eq(s.line[k], 0);
  ck_assert_int_eq(scene_validate(&s), PF_OK);
  ck_assert_int_eq(scene_defaults(NULL), PF_ERR_ARG);
}
END_TEST

START_TEST(test_scene_files)
{
  const char *dir = PFCELL_SOURCE_DIR "/data/scenes";
  DIR *d = opendir(dir);
  ck_assert_msg(d != NULL, "cannot open %s", dir);
  struct dirent *e;
  int nfile = 0;
  while ((e = readdir(d))) {
    size_t n = strlen(e->d_name);
    if (n < 5 || strcmp(e->d_name + n - 4, ".ini")) continue;
    char path[1024];
    scene s;
    snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
    int st = scene_load(path, &s);
    ck_assert_msg(st == PF_OK, "%s: %s", path, pf_error_message());
    st = scene_validate(&s);
    ck_assert_msg(st == PF_OK, "%s: %s", path, pf_error_message());
    nfile++;
  }
  closedir(d);
  ck_assert_int_ge(nfile, 3);

  scene s, def;
  scene_defaults(&def);
  ck_assert_int_eq(scene_load(PFCELL_SOURCE_DIR "/data/scenes/default.ini", &s), PF_OK);
  assert_same_values(&s, &def);
  ck_assert_int_eq(scene_load(PFCELL_SOURCE_DIR "/data/scenes/droplet.ini", &s), PF_OK);
  ck_assert(s.model.surface == SCENE_SURFACE_PASSIVE && s.numerics.t_end == 5);
  ck_assert_int_eq(scene_load(PFCELL_SOURCE_DIR "/data/scenes/smoke.ini", &s), PF_OK);
  ck_assert(s.numerics.h_int == 0.02 && s.model.eps == 0.04 && s.numerics.t_end == 0.05);
}
END_TEST

/* Every key that scene_write emits has a row "| section | key |" in docs/scenes.md. */
START_TEST(test_docs_table)
{
  scene s;
  scene_defaults(&s);
  char *text = written(&s), *docs = slurp(PFCELL_SOURCE_DIR "/docs/scenes.md");
  ck_assert_msg(docs != NULL, "cannot read docs/scenes.md");
  char section[64] = "", *save = NULL;
  int nkey = 0;
  for (char *ln = strtok_r(text, "\n", &save); ln; ln = strtok_r(NULL, "\n", &save)) {
    char key[64], row[160];
    if (sscanf(ln, "[%63[^]]]", section) == 1) continue;
    if (ln[0] == ';' || sscanf(ln, "%63s =", key) != 1) continue;
    snprintf(row, sizeof row, "| %s | %s |", section, key);
    ck_assert_msg(strstr(docs, row), "docs/scenes.md has no row \"%s\"", row);
    nkey++;
  }
  ck_assert_int_eq(nkey, SCENE_NKEYS);
  free(text);
  free(docs);
}
END_TEST

START_TEST(test_round_trip)
{
  static const char *const set[] = {
    "domain.slant_deg=1", "domain.length=16", "cell.shape=sphere", "cell.center=-0.3",
    "cell.count=2", "cell.spacing=4.5", "model.flow=off", "model.interface=frozen",
    "model.surface=off", "model.extension=off", "model.coupling=monolithic",
    "model.mu_laplacian=axisymmetric", "model.Pe=22.125", "model.nu=0.1", "model.eta_out=0.3",
    "model.eta_out_left=0.25", "model.friction_right=1000", "model.M=1.0000000000000002e-3",
    "model.eps=0.030000000000000002", "boundary.ends=pressure", "boundary.p_left=10",
    "init.concentration=mode", "init.mode=3", "init.amplitude=-0.002", "init.seed=2147483647",
    "numerics.dt=0.005", "numerics.h_int=0.0123456789012345", "numerics.adapt_interval=7",
    "numerics.ordering=cholmod", "output.table_interval=0.1", "model.alpha=3e-300"};
  scene s, r;
  char path[64];
  ck_assert_int_eq(scene_defaults(&s), PF_OK);
  for (size_t i = 0; i < sizeof set / sizeof set[0]; i++)
    ck_assert_msg(scene_override(&s, set[i]) == PF_OK, "%s: %s", set[i], pf_error_message());
  s.model.beta = 0.1 + 0.2; /* not the shortest decimal of anything simple */
  ck_assert_msg(scene_validate(&s) == PF_OK, "%s", pf_error_message());
  for (int pass = 0; pass < 2; pass++) {
    tmp_scene("", path, sizeof path);
    FILE *f = fopen(path, "w");
    ck_assert_ptr_nonnull(f);
    ck_assert_int_eq(scene_write(&s, f), PF_OK);
    fclose(f);
    ck_assert_msg(scene_load(path, &r) == PF_OK, "%s", pf_error_message());
    unlink(path);
    assert_same_values(&s, &r);
    if (pass == 0) {
      ck_assert(r.model.eta_out_left == 0.25 && r.model.eta_out_left_set);
      ck_assert(r.model.eta_out_right == 0.3 && !r.model.eta_out_right_set);
      ck_assert_int_eq(r.init.seed, 2147483647);
    }
    char *a = written(&s), *b = written(&r);
    ck_assert_str_eq(strchr(a, '['), strchr(b, '[')); /* the header names the source */
    free(a), free(b);
    scene_defaults(&s); /* second pass: the defaults */
  }
  /* a long source path in the header still gives lines that the reader accepts */
  scene_defaults(&s);
  memset(s.source, 'a', sizeof s.source - 1);
  s.source[sizeof s.source - 1] = '\0';
  char *text = written(&s), *save = NULL;
  for (char *ln = strtok_r(text, "\n", &save); ln; ln = strtok_r(NULL, "\n", &save))
    ck_assert_msg(strlen(ln) <= 100, "written line of %zu characters", strlen(ln));
  free(text);
  ck_assert_int_eq(scene_write(NULL, stdout), PF_ERR_ARG);
}
END_TEST

START_TEST(test_overrides)
{
  scene s;
  ck_assert_int_eq(scene_load(PFCELL_SOURCE_DIR "/data/scenes/droplet.ini", &s), PF_OK);
  ck_assert_int_eq(scene_override(&s, "model.Pe=20"), PF_OK);
  ck_assert_int_eq(scene_override(&s, "  numerics.dt = 0.005 "), PF_OK);
  ck_assert_int_eq(scene_override(&s, "model.surface=active"), PF_OK);
  ck_assert_int_eq(scene_override(&s, "numerics.t_end=1"), PF_OK); /* over the file's value */
  ck_assert(s.model.Pe == 20 && s.numerics.dt == 0.005 && s.model.surface == SCENE_SURFACE_ACTIVE);
  ck_assert(s.numerics.t_end == 1);
  /* eta_out sides follow eta_out until set; "eta_out" resets a side */
  ck_assert_int_eq(scene_override(&s, "model.eta_out=2"), PF_OK);
  ck_assert(s.model.eta_out_left == 2 && s.model.eta_out_right == 2);
  ck_assert_int_eq(scene_override(&s, "model.eta_out_left=0.25"), PF_OK);
  ck_assert_int_eq(scene_override(&s, "model.eta_out=3"), PF_OK);
  ck_assert(s.model.eta_out_left == 0.25 && s.model.eta_out_right == 3);
  ck_assert_int_eq(scene_override(&s, "model.eta_out_left=eta_out"), PF_OK);
  ck_assert(s.model.eta_out_left == 3 && !s.model.eta_out_left_set);
  ck_assert_int_eq(scene_validate(&s), PF_OK);

  static const struct { const char *arg, *want[3]; int at_validate; } bad[] = {
    {"numerics.dt=-1", {"numerics.dt = -1", "dt > 0"}, 0},
    {"model.Pee=20", {"model.Pee = 20", "did you mean model.Pe?"}, 0},
    {"model.flow=stoke", {"model.flow = stoke", "stokes, off"}, 0},
    {"modle.Pe=20", {"modle.Pe = 20", "[model]"}, 0},
    {"init.seed=1.5", {"init.seed = 1.5", "not an integer"}, 0},
    {"model.Pe", {"\"model.Pe\"", "section.key=value"}, 0},
    {"Pe=20", {"\"Pe=20\"", "section.key=value"}, 0},
    {"numerics.h_int=0.05",
     {"numerics.h_int = 0.05 is too coarse for eps = 0.02: need h_int <= eps"}, 1},
    {"cell.height=2", {"cell.height = 2", "does not fit"}, 1},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    scene t = s;
    int st = scene_override(&t, bad[i].arg);
    if (bad[i].at_validate) {
      ck_assert_msg(st == PF_OK, "%s: %s", bad[i].arg, pf_error_message());
      st = scene_validate(&t);
    }
    const char *msg = pf_error_message();
    ck_assert_msg(st == PF_ERR_INPUT, "%s: status %d", bad[i].arg, st);
    ck_assert_msg(strstr(msg, "command line"), "%s: no \"command line\" in \"%s\"", bad[i].arg, msg);
    for (int j = 0; j < 3 && bad[i].want[j]; j++)
      ck_assert_msg(strstr(msg, bad[i].want[j]), "%s: no \"%s\" in \"%s\"", bad[i].arg, bad[i].want[j], msg);
  }
  ck_assert_int_eq(scene_override(NULL, "model.Pe=1"), PF_ERR_ARG);
  ck_assert_int_eq(scene_override(&s, NULL), PF_ERR_ARG);
}
END_TEST

/* Values changed by the program, not through scene_override, are still checked. */
START_TEST(test_validate_program)
{
  scene s;
  scene_defaults(&s);
  s.numerics.dt = -1;
  ck_assert_int_eq(scene_validate(&s), PF_ERR_INPUT);
  ck_assert_msg(strstr(pf_error_message(), "set by the program: numerics.dt = -1"), "%s", pf_error_message());
  scene_defaults(&s);
  s.model.flow = (scene_flow)7;
  ck_assert_int_eq(scene_validate(&s), PF_ERR_INPUT);
  ck_assert_msg(strstr(pf_error_message(), "model.flow = ?"), "%s", pf_error_message());
  scene_defaults(&s);
  s.model.eta_out = 2; /* eta_out_left/right would not follow */
  ck_assert_int_eq(scene_validate(&s), PF_ERR_INPUT);
  ck_assert_msg(strstr(pf_error_message(), "model.eta_out_left"), "%s", pf_error_message());
  ck_assert_int_eq(scene_validate(NULL), PF_ERR_ARG);
  ck_assert_int_eq(scene_load(NULL, &s), PF_ERR_ARG);
  ck_assert_int_eq(scene_load("/nonexistent/pfcell.ini", &s), PF_ERR_IO);
  ck_assert_msg(strstr(pf_error_message(), "/nonexistent/pfcell.ini"), "%s", pf_error_message());
}
END_TEST

/* A malformed scene: its text, whether scene_load (0) or scene_validate (1) must reject it,
 * the line the message must name ("FILE:LINE"; 0: none) and substrings it must contain. */
typedef struct {
  const char *text;
  int stage, line;
  const char *want[3];
} bad_scene;

static const bad_scene BAD[] = {
  /* structure */
  {"[domian]\nlength = 12\n", 0, 1, {"[domian]", "unknown section", "did you mean [domain]?"}},
  {"[model]\nPe = 25\n[outptu]\n", 0, 3, {"[outptu]", "did you mean [output]?"}},
  {"[numerics]\ndtt = 0.1\n", 0, 2, {"numerics.dtt = 0.1", "unknown key", "did you mean numerics.dt?"}},
  {"[model]\ndt = 0.1\n", 0, 2, {"model.dt = 0.1", "did you mean numerics.dt?"}},
  {"; comment\ndt = 0.1\n", 0, 2, {"dt = 0.1", "outside any section"}},
  {"[numerics]\ndt = 0.01\nt_end = 1\ndt = 0.02\n", 0, 4, {"numerics.dt = 0.02", "duplicate", "line 2"}},
  {"[cell]\ncount = 2\n[model]\nPe = 20\n[cell]\ncount = 1\n", 0, 6, {"cell.count = 1", "duplicate", "line 2"}},
  {"[model]\nPe 25\n", 0, 2, {"\"Pe 25\"", "syntax error"}},
  {"[model\nPe = 25\n", 0, 1, {"[model", "missing ']'"}},
  {"[model] Pe = 25\n", 0, 1, {"[model] Pe = 25", "syntax error"}},
  /* numbers */
  {"[numerics]\ndt = 0.0.1\n", 0, 2, {"numerics.dt = 0.0.1", "not a number", "dt > 0"}},
  {"[model]\nPe = 25x\n", 0, 2, {"model.Pe = 25x", "not a number"}},
  {"[model]\nPe =\n", 0, 2, {"model.Pe = \"\"", "not a number"}},
  {"[model]\nM = nan\n", 0, 2, {"model.M = nan", "not a finite number"}},
  {"[model]\n\n  eps = -inf\n", 0, 3, {"model.eps = -inf", "not a finite number"}},
  {"[domain]\nlength = 1e999\n", 0, 2, {"domain.length = 1e999", "not a finite number"}},
  {"[model]\nPe = 1e-400\n", 0, 2, {"model.Pe = 1e-400", "underflows"}},
  {"[model]\n = 5\n", 0, 2, {"[model] = 5", "missing key name"}},
  {"[numerics]\ndt = 0.01 # comment\n", 0, 2, {"numerics.dt = 0.01 # comment", "not a number"}},
  /* integers */
  {"[init]\nmode = 1.5\n", 0, 2, {"init.mode = 1.5", "not an integer", "mode >= 1"}},
  {"[init]\nseed = 12abc\n", 0, 2, {"init.seed = 12abc", "not a number"}},
  {"[init]\nseed = 99999999999\n", 0, 2, {"init.seed = 99999999999", "integer out of range"}},
  {"[init]\nseed = -3\n", 0, 2, {"init.seed = -3", "out of range", "seed >= 0"}},
  {"[cell]\ncount = 3\n", 0, 2, {"cell.count = 3", "0 <= count <= 2"}},
  {"[cell]\ncount = -1\n", 0, 2, {"cell.count = -1", "0 <= count <= 2"}},
  {"[init]\nmode = 0\n", 0, 2, {"init.mode = 0", "mode >= 1"}},
  {"[numerics]\nadapt_interval = 0\n", 0, 2, {"numerics.adapt_interval = 0", "adapt_interval >= 1"}},
  /* ranges */
  {"[numerics]\ndt = 0\n", 0, 2, {"numerics.dt = 0", "out of range", "dt > 0"}},
  {"[numerics]\nt_end = -1\n", 0, 2, {"numerics.t_end = -1", "t_end >= 0"}},
  {"[model]\nPe = -5\n", 0, 2, {"model.Pe = -5", "Pe >= 0"}},
  {"[model]\nnu = -0.5\n", 0, 2, {"model.nu = -0.5", "nu >= 0"}},
  {"[model]\neps = 0\n", 0, 2, {"model.eps = 0", "eps > 0"}},
  {"[model]\nM = -1e-3\n", 0, 2, {"model.M = -1e-3", "M > 0"}},
  {"[model]\nalpha = -0.25\n", 0, 2, {"model.alpha = -0.25", "alpha >= 0"}},
  {"[model]\nbeta = -1\n", 0, 2, {"model.beta = -1", "beta >= 0"}},
  {"[model]\neta_out_left = -1\n", 0, 2, {"model.eta_out_left = -1", "eta_out_left > 0, or the word eta_out"}},
  {"[model]\neta_out_right = high\n", 0, 2, {"model.eta_out_right = high", "not a number"}},
  {"[numerics]\nh_int = 0\n", 0, 2, {"numerics.h_int = 0", "h_int > 0"}},
  {"[domain]\nradius = 0\n", 0, 2, {"domain.radius = 0", "radius > 0"}},
  {"[domain]\nlength = -12\n", 0, 2, {"domain.length = -12", "length > 0"}},
  {"[domain]\nslant_deg = 45\n", 0, 2, {"domain.slant_deg = 45", "-45 < slant_deg < 45"}},
  {"[init]\nwidth = -0.1\n", 0, 2, {"init.width = -0.1", "width >= 0"}},
  {"[output]\ntable_interval = 0\n", 0, 2, {"output.table_interval = 0", "table_interval > 0"}},
  {"[output]\ncheckpoint_interval = -1\n", 0, 2,
   {"output.checkpoint_interval = -1", "checkpoint_interval > 0"}},
  /* choices */
  {"[model]\nflow = stoke\n", 0, 2, {"model.flow = stoke", "one of: stokes, off"}},
  {"[model]\nsurface = activ\n", 0, 2, {"model.surface = activ", "one of: active, passive, off"}},
  {"[model]\nextension = yes\n", 0, 2, {"model.extension = yes", "one of: off, on"}},
  {"[boundary]\nends = shut\n", 0, 2, {"boundary.ends = shut", "one of: open, inflow, pressure, closed"}},
  {"[numerics]\nordering = colamd\n", 0, 2, {"numerics.ordering = colamd", "default, amd, metis, cholmod"}},
  {"[cell]\nshape = ellipsoid\n", 0, 2, {"cell.shape = ellipsoid", "cigar, sphere"}},
  {"[guards]\ncourant = 0\n", 0, 2, {"guards.courant = 0", "courant > 0"}},
  {"[guards]\ntopology_action = maybe\n", 0, 2, {"guards.topology_action = maybe", "one of: off, warn, stop, auto"}},
  {"[guards]\nvolume_action = auto\n", 0, 2, {"guards.volume_action = auto", "one of: off, warn, stop"}},
  /* control characters (found by verify/fuzz_scene.c: they were echoed into the messages) */
  {"[model]\nPe = 2\x1b[0m\n", 0, 2, {"control character 0x1b at column 7", "plain text"}},
  {"[model]\nPe = 2\r5\n", 0, 2, {"control character 0x0d at column 7"}},
  /* consistency (scene_validate) */
  {"[numerics]\nh_int = 0.05\n", 1, 2,
   {"numerics.h_int = 0.05 is too coarse for eps = 0.02: need h_int <= eps"}},
  {"[model]\neps = 0.004\n", 1, 2, {"numerics.h_int = 0.00552 is too coarse", "model.eps = 0.004"}},
  {"[numerics]\nh_bulk = 0.001\n", 1, 2, {"numerics.h_bulk = 0.001", "h_bulk >= h_int"}},
  {"[cell]\nheight = 2.1\nlength = 3.24\n", 1, 2, {"cell.height = 2.1", "does not fit"}},
  {"[cell]\nshape = sphere\nradius = 1\n", 1, 3, {"cell.radius = 1", "does not fit"}},
  {"[cell]\nlength = 1.5\n", 1, 2, {"cell.length = 1.5", "length >= height"}},
  {"[numerics]\nsubstep_courant = 0.1\n", 1, 0, {"numerics.max_substeps = 1", "need max_substeps >= 2"}},
  {"[cell]\ncenter = 5\n", 1, 2, {"cell.center = 5", "cell spans z in [3.38, 6.62]"}},
  {"[domain]\nlength = 3.26\n", 1, 2, {"domain.length = 3.26", "within [-1.59, 1.59]"}},
  {"[cell]\ncount = 2\nspacing = 3\n", 1, 3, {"cell.spacing = 3", "overlap", "spacing >= 3.28"}},
  {"[cell]\ncount = 2\nspacing = 9\n", 1, 3, {"cell.spacing = 9", "cells span z in [-6.12, 6.12]"}},
  {"[domain]\nslant_deg = 10\n", 1, 2, {"domain.slant_deg = 10", "must stay positive"}},
  {"[domain]\nslant_deg = -8\n", 1, 2, {"domain.slant_deg = -8", "does not fit"}},
  {"[init]\nc0 = 0.01\n", 1, 2, {"init.c0 = 0.01", "init.width = 0.1", "c negative"}},
  {"[init]\nconcentration = mode\namplitude = 2\n", 1, 3, {"init.amplitude = 2", "c negative"}},
};

START_TEST(test_malformed)
{
  const bad_scene *b = &BAD[_i];
  char path[64], at[96];
  scene s;
  tmp_scene(b->text, path, sizeof path);
  int st = scene_load(path, &s);
  if (b->stage == 1) {
    ck_assert_msg(st == PF_OK, "case %d: scene_load: %s", _i, pf_error_message());
    st = scene_validate(&s);
  }
  unlink(path);
  const char *msg = pf_error_message();
  ck_assert_msg(st == PF_ERR_INPUT, "case %d: status %d, message \"%s\"", _i, st, msg);
  ck_assert_msg(strstr(msg, path), "case %d: no file name in \"%s\"", _i, msg);
  snprintf(at, sizeof at, "%s:%d", path, b->line);
  ck_assert_msg(b->line == 0 || strstr(msg, at), "case %d: no \"%s\" in \"%s\"", _i, at, msg);
  for (int j = 0; j < 3 && b->want[j]; j++)
    ck_assert_msg(strstr(msg, b->want[j]), "case %d: no \"%s\" in \"%s\"", _i, b->want[j], msg);
  ck_assert_msg(!strchr(msg, '\n'), "case %d: more than one line in \"%s\"", _i, msg);
}
END_TEST

START_TEST(test_long_line)
{
  char text[600], path[64];
  scene s;
  snprintf(text, sizeof text, "[model]\n; %0500d\nPe = 20\n", 0);
  tmp_scene(text, path, sizeof path);
  ck_assert_int_eq(scene_load(path, &s), PF_ERR_INPUT);
  unlink(path);
  char at[96];
  snprintf(at, sizeof at, "%s:2: line longer than", path);
  ck_assert_msg(strstr(pf_error_message(), at), "%s", pf_error_message());
}
END_TEST

/* scene_first_difference: the first differing key in docs order, the skip list, eta resolved */
START_TEST(test_first_difference)
{
  scene a, b;
  char what[256];
  scene_defaults(&a);
  b = a;
  ck_assert_int_eq(scene_first_difference(&a, &b, NULL, what, sizeof what), -1);
  ck_assert_str_eq(what, "");
  ck_assert_int_eq(scene_override(&b, "init.noise_length=0.5"), PF_OK);
  ck_assert_int_eq(scene_override(&b, "numerics.t_end=3"), PF_OK);
  ck_assert_int_ge(scene_first_difference(&a, &b, NULL, what, sizeof what), 0);
  ck_assert_msg(strcmp(what, "init.noise_length = 0 against 0.5") == 0, "%s", what);
  static const char *const skip_t[] = {"numerics.t_end", NULL};
  static const char *const skip_both[] = {"init.noise_length", "numerics.t_end", NULL};
  ck_assert_int_ge(scene_first_difference(&a, &b, skip_t, what, sizeof what), 0);
  ck_assert_msg(strcmp(what, "init.noise_length = 0 against 0.5") == 0, "%s", what);
  ck_assert_int_eq(scene_first_difference(&a, &b, skip_both, what, sizeof what), -1);
  /* t_end alone, when noise_length is the same again */
  ck_assert_int_eq(scene_override(&b, "init.noise_length=0"), PF_OK);
  ck_assert_int_ge(scene_first_difference(&a, &b, NULL, what, sizeof what), 0);
  ck_assert_msg(strncmp(what, "numerics.t_end = ", 17) == 0, "%s", what);
  /* an exterior viscosity given as eta_out and as the same number is the same scene */
  scene c = a;
  ck_assert_int_eq(scene_override(&c, "model.eta_out_left=1"), PF_OK);
  ck_assert_int_eq(scene_first_difference(&a, &c, NULL, what, sizeof what), -1);
  ck_assert_int_eq(scene_override(&c, "model.eta_out_left=0.25"), PF_OK);
  ck_assert_int_ge(scene_first_difference(&a, &c, NULL, what, sizeof what), 0);
  ck_assert_msg(strcmp(what, "model.eta_out_left = eta_out against 0.25") == 0, "%s", what);
}
END_TEST

Suite *suite_scene(void)
{
  Suite *s = suite_create("scene");
  TCase *tc = tcase_create("scene");
  tcase_set_timeout(tc, UNIT_TIMEOUT);
  tcase_add_test(tc, test_defaults);
  tcase_add_test(tc, test_scene_files);
  tcase_add_test(tc, test_docs_table);
  tcase_add_test(tc, test_round_trip);
  tcase_add_test(tc, test_overrides);
  tcase_add_test(tc, test_validate_program);
  tcase_add_loop_test(tc, test_malformed, 0, (int)(sizeof BAD / sizeof BAD[0]));
  tcase_add_test(tc, test_long_line);
  tcase_add_test(tc, test_first_difference);
  suite_add_tcase(s, tc);
  return s;
}
