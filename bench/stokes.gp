# stokes.gp: phase times of bench_stokes against ndof, log-log, with the fitted exponents.
# usage: gnuplot -e "datafile='reports/bench/stokes.dat'; outfile='stokes.png'; config='...'" bench/stokes.gp
# Lines: the best time of each phase over the solves of a size; circles: first-solve numeric.
# The fits (least squares of log t on log ndof over the larger half of the sizes) come from
# the "# fit PHASE exponent B prefactor C over ndof LO..HI" lines that bench_stokes writes.
if (!exists("datafile")) datafile = 'reports/bench/stokes.dat'
if (!exists("outfile")) outfile = 'reports/bench/stokes.png'
if (!exists("config")) config = ''

if (strstrt(GPVAL_TERMINALS, "pngcairo") > 0) {
  set terminal pngcairo size 960,680 font "Sans,11"
} else {
  set terminal png size 960,680
}
set output outfile

fitfield(ph, k) = system(sprintf("awk -v p=%s '$2 == \"fit\" && $3 == p { print $%d }' '%s'", ph, k, datafile))
num(s) = s eq "" ? NaN : real(s)   # a missing fit (too few sizes) gives NaN
b(ph) = num(fitfield(ph, 5))
c(ph) = num(fitfield(ph, 7))
lo = num(system(sprintf("awk '$2 == \"fit\" { split($10, r, /[.][.]/); print r[1]; exit }' '%s'", datafile)))
hi = num(system(sprintf("awk '$2 == \"fit\" { split($10, r, /[.][.]/); print r[2]; exit }' '%s'", datafile)))
# the mapped BLAS provider, as directory/file: OpenBLAS's core library if loaded, else libblas
blas = system(sprintf("awk -F': ' '/^# blas_loaded:/ { n = split($2, a, \" \"); p = \"\"; \
  for (i = 1; i <= n; i++) if (a[i] ~ /libopenblas/ || (p == \"\" && a[i] ~ /libblas/)) p = a[i]; \
  m = split(p, d, \"/\"); print d[m-1] \"/\" d[m] }' '%s'", datafile))
threads = system(sprintf("awk -F': ' '/^# OPENBLAS_NUM_THREADS:/ { print $2 }' '%s'", datafile))

set title sprintf("Stokes P2/P1 channel (straight, surface viscosity on), UMFPACK ordering %s\n" . \
                 "libblas: %s (OPENBLAS_NUM_THREADS %s)", config, blas, threads) noenhanced
set logscale xy
set format x "10^{%L}"
set format y "10^{%L}"
set xlabel "unknowns (ndof)"
set ylabel "time [s]"
set grid xtics ytics mxtics mytics lc rgb "#dddddd"
set key bottom right box opaque Left reverse spacing 1.3
set key title sprintf("lines: best of all solves; dashed: fit, n = %d..%d", lo, hi)
set samples 50
set xrange [*:*]
set offsets graph 0.05, graph 0.05, 0, 0

b1 = b("assemble"); b2 = b("symbolic"); b3 = b("numeric"); b4 = b("solve")
c1 = c("assemble"); c2 = c("symbolic"); c3 = c("numeric"); c4 = c("solve")
# fitted power law, drawn over the sizes it was fitted to
f(x, c, b) = (x >= lo && x <= hi) ? c * x**b : 1/0

# best time over the solves of a size (what the fits use): min(first solve, re-solves)
best(a, b) = a < b ? a : b
plot datafile u 1:(best($2, $11)) w lp pt 7 lc 1 title sprintf("assemble: t = %.2g n^{%.2f}", c1, b1), \
     f(x, c1, b1) w l dt 2 lc 1 notitle, \
     datafile u 1:3 w lp pt 5 lc 2 title sprintf("symbolic: t = %.2g n^{%.2f}", c2, b2), \
     f(x, c2, b2) w l dt 2 lc 2 notitle, \
     datafile u 1:(best($4, $13)) w lp pt 9 lc 7 title sprintf("numeric: t = %.2g n^{%.2f}", c3, b3), \
     f(x, c3, b3) w l dt 2 lc 7 notitle, \
     datafile u 1:(best($5, $14)) w lp pt 11 lc 4 title sprintf("solve: t = %.2g n^{%.2f}", c4, b4), \
     f(x, c4, b4) w l dt 2 lc 4 notitle, \
     datafile u 1:4 w p pt 6 ps 1.5 lc 7 title "numeric, first solve (with symbolic)"
