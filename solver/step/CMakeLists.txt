# step: the field set, the scene-to-solver parameters, the state and observables (sim), the time step (step, coupled), guards, timings
target_sources(pfcell_core PRIVATE fields.c coupled.c params.c sim.c step.c guard.c timing.c)
