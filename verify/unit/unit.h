#ifndef PF_UNIT_H
#define PF_UNIT_H
#include <check.h>
Suite *suite_quad(void);
Suite *suite_mesh(void);
Suite *suite_asm(void);
Suite *suite_lin(void);
#endif
