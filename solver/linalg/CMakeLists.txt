# linalg: sparse matrices (sp), direct factorisations by UMFPACK and CHOLMOD (lin), FGMRES (krylov),
# the block-preconditioned saddle-point solve (saddle)
target_sources(pfcell_core PRIVATE sp.c lin.c krylov.c saddle.c)
