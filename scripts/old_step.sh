# The split step as it ran until 2026-12-20, before the figures' method (docs/decisions.md 23):
# fig2.ini now sets adapt_margin 1, remesh_mass conserve and a sub-stepped start, so the studies
# whose committed tables were made with the old step (bench/step.sh's "today", bench/stability.sh,
# verify/film_mobility.sh, reproduce/fig2_ladder.sh) source this and add these overrides.
# shellcheck disable=SC2034
# numerics.memory = system: the allocator as it was then; numerics.cholesky = auto: the
# extension's supernodal CHOLMOD factorisations as they were then (both give the same results as
# today's defaults to the tables' digits, only slower).
OLD_STEP=(numerics.adapt_margin=2 numerics.remesh_mass=interpolate numerics.start_time=0 numerics.memory=system
  numerics.cholesky=auto)
