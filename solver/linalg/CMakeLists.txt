# linalg: sparse matrices (sp), direct factorisations by UMFPACK and CHOLMOD (lin), FGMRES (krylov)
target_sources(pfcell_core PRIVATE sp.c lin.c krylov.c)
