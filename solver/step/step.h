/* step: one time step of the paper's appendix scheme (docs/model.md "Time step"), on a sim.
 *
 * step_split (model.coupling = split, the default), step n:
 *   1. Cahn-Hilliard for (phi^n, mu^n), advected by v^{n-1}, W' linearised about phi^{n-1},
 *      volume correction with the sharp volume of phi^{n-1}                  (cahn_hilliard.h)
 *   2. Stokes for (u^n, p^n) with geometry phi^{n-1}, c^{n-1} and the new mu^n, force
 *      Pe (3 sqrt 2 sigma(c^{n-1}) mu^n grad phi^{n-1} + Marangoni)   (stokes.h, surface_force.h)
 *   3. velocity extension v^n from phi^n and u^n (extension = off: v^n = u^n)    (extension.h)
 *   4. concentration c^n from phi^n, phi^{n-1}, v^n                          (concentration.h)
 * step_monolithic (coupling = monolithic) solves 1 and 2 as one system (coupled.h): phi advected
 * by u^n, the capillary force with mu^n on the left-hand side; then 3 and 4 as above.
 * step_remesh rebuilds the mesh around phi^n every numerics.adapt_interval steps, or when the
 * interface reaches the edge of the fine band, and moves every field to it (fields.h).
 * step_advance is one whole step: the scheme of the scene, the clock, then step_remesh, with
 * the time of each phase in S->tm. */
#ifndef PF_STEP_H
#define PF_STEP_H

#include "sim.h"

int step_split(sim *S);
int step_monolithic(sim *S);
int step_remesh(sim *S);
int step_advance(sim *S);

#endif
