/* The scene's key table (scene_keys.c), private to the scene module: one entry per section.key
 * with its type, its place in struct scene, its range, default and meaning.  The parser, the
 * checks, scene_write and docs/scenes.md all follow it (scene.c). */
#ifndef PF_SCENE_KEYS_H
#define PF_SCENE_KEYS_H

#include <stddef.h>

#include "scene.h"

enum { T_REAL, T_INT, T_CHOICE, T_ETA }; /* T_ETA: real > 0, or the word eta_out */

typedef struct {
  const char *section, *name;
  int type;
  size_t off;                 /* of the value in scene */
  double lo, hi;              /* allowed range of T_REAL, T_INT, T_ETA */
  char lo_open, hi_open;      /* 1: the bound itself is excluded */
  const char *const *choices; /* T_CHOICE: the words, index = enum value, NULL-terminated */
  double def;                 /* default (T_CHOICE: index) */
  size_t flag_off;            /* T_ETA: the *_set flag */
  const char *doc;            /* meaning (scene_write comments) */
} key_info;

extern const key_info scene_keys[SCENE_NKEYS];
extern const char *const scene_sections[]; /* NULL-terminated, in file order */
extern const char *const scene_ends_words[]; /* boundary.ends, index = scene_ends */

#endif
