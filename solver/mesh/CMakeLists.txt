# mesh: the triangle mesh, its P2 edge numbering and newest-vertex bisection
target_sources(pfcell_core PRIVATE mesh.c)
