# interface: the phi = 1/2 contour and the sharp volume (contour), cells (components of phi > 1/2), the mesh adapted to the interface band (adapt)
target_sources(pfcell_core PRIVATE contour.c cells.c adapt.c)
