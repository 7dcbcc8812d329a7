# physics: one file per equation: Stokes with surface viscosity and friction, Cahn-Hilliard, the velocity extension, the surface concentration, the surface force
target_sources(pfcell_core PRIVATE stokes.c cahn_hilliard.c extension.c concentration.c surface_force.c)
