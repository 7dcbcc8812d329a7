# linalg: sparse matrices (sp), direct factorisations by UMFPACK and CHOLMOD (lin), FGMRES (krylov),
# the factor reuse's account (reuse), the block-preconditioned saddle-point solve (saddle)
target_sources(pfcell_core PRIVATE sp.c lin.c krylov.c reuse.c saddle.c)
