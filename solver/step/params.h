/* params: the one place where a scene (scene.h) becomes the parameters of every sub-solver.
 * Each function starts from the sub-solver's defaults and sets what the scene decides; the
 * time step (step.h) and the verification programs that rebuild parts of it use the same
 * maps, so a scene key acts identically everywhere. */
#ifndef PF_PARAMS_H
#define PF_PARAMS_H

#include "adapt.h"
#include "cahn_hilliard.h"
#include "concentration.h"
#include "extension.h"
#include "lin.h"
#include "scene.h"
#include "stokes.h"

/* Factor reuse of the linear steps (numerics.solver, krylov_tol, krylov_max_its). */
asm_reuse params_reuse(const scene *sc);
/* Fill-reducing ordering of the direct solvers (numerics.ordering). */
lin_ordering params_ordering(const scene *sc);
/* Cahn-Hilliard with target volume V0; P->V (the current volume) is the caller's. */
void params_ch(const scene *sc, double V0, ch_params *P);
/* Stokes: viscosities, surface viscosity, friction and the channel ends; no force. */
void params_stokes(const scene *sc, stokes_params *P);
/* Velocity extension: cut-off, diffusion floor, wall condition. */
void params_ext(const scene *sc, ext_params *P);
/* Concentration with initial surface mass m0; P->m_prev is the caller's. */
void params_conc(const scene *sc, double m0, conc_params *P);
/* Mesh adaptation: h_int, h_bulk, eps, band margin. */
void params_adapt(const scene *sc, adapt_params *P);

#endif
