# io: scene files: the key table and the parser (scene); fields, checkpoints and XDMF in HDF5 (io_h5)
target_sources(pfcell_core PRIVATE io_h5.c scene.c scene_keys.c)
