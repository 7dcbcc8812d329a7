# fem: P2/P1 elements and quadrature with the weight rho (fe), sparse assembly (asm), point location and transfer (locate)
target_sources(pfcell_core PRIVATE fe.c asm.c locate.c)
