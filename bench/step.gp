# step.gp: seconds per simulated time unit against unknowns, both methods, log-log, with the
# fitted exponent of each (gnuplot -e "dat='reports/bench/step.dat'; png='reports/bench/step.png'").
set terminal pngcairo size 900,600 font ",11"
set output png
set logscale xy
set xlabel "unknowns (Stokes, mean over the run)"
set ylabel "seconds per simulated time unit"
set key bottom right
set grid
today(x) = a1 * x**b1
new(x) = a2 * x**b2
base(x) = a3 * x**b3
reuse(x) = a4 * x**b4
a1 = 1e-3; b1 = 1.2; a2 = 1e-3; b2 = 1.2; a3 = 1e-3; b3 = 1.2; a4 = 1e-3; b4 = 1.2
set fit quiet logfile '/dev/null'
# the fits take the rows at dt 0.01 (coarse_dt01, default, scale): cost per time unit scales with 1/dt
# (a table of issue 34's rows alone, BENCH_SET=issue34, has no today rows: no fit, no line)
ntoday = int(system(sprintf("awk '!/^#/ && $2 == \"today\" && $4 == 0.01' '%s' | wc -l", dat)))
if (ntoday >= 2) fit log(today(x)) dat u 5:(strcol(2) eq "today" && abs($4 - 0.01) < 1e-9 ? log($16) : 1/0) via a1, b1
fit log(new(x)) dat u 5:(strcol(2) eq "new" && abs($4 - 0.01) < 1e-9 ? log($16) : 1/0) via a2, b2
# base: issue 34's baseline (the figures' method with the allocator as before), at eps 0.02 only
ncoarse = int(system(sprintf("awk '!/^#/ && $2 == \"new\" && $4 != 0.01' '%s' | wc -l", dat)))
nbase = int(system(sprintf("awk '!/^#/ && $2 == \"base\"' '%s' | wc -l", dat)))
if (nbase >= 2) fit log(base(x)) dat u 5:(strcol(2) eq "base" ? log($16) : 1/0) via a3, b3
# reuse: the new method with the ensembles' solves (numerics.solver = reuse), at eps 0.02 only
nreuse = int(system(sprintf("awk '!/^#/ && $2 == \"reuse\"' '%s' | wc -l", dat)))
if (nreuse >= 2) fit log(reuse(x)) dat u 5:(strcol(2) eq "reuse" ? log($16) : 1/0) via a4, b4
set title "Fig. 2 time step: cost against size (bench/step.sh)"
plot dat u 5:(strcol(2) eq "today" && abs($4 - 0.01) < 1e-9 ? $16 : 1/0) w p pt 7 ps 1.5 lc rgb "#c0392b" t (ntoday > 0 ? "today (dt 0.01)" : ""), \
     dat u 5:(strcol(2) eq "new" && abs($4 - 0.01) < 1e-9 ? $16 : 1/0) w p pt 5 ps 1.5 lc rgb "#2471a3" t "new (dt 0.01)", \
     dat u 5:(strcol(2) eq "today" && abs($4 - 0.01) >= 1e-9 ? $16 : 1/0) w p pt 6 ps 1.5 lc rgb "#c0392b" t (ntoday > 0 ? "today (coarse, dt 0.02)" : ""), \
     dat u 5:(strcol(2) eq "new" && abs($4 - 0.01) >= 1e-9 ? $16 : 1/0) w p pt 4 ps 1.5 lc rgb "#2471a3" t (ncoarse > 0 ? "new (coarse, dt 0.02 and 0.005)" : ""), \
     (ntoday >= 2 ? today(x) : 1/0) w l lc rgb "#c0392b" dt 2 t (ntoday >= 2 ? sprintf("today: exponent %.2f", b1) : ""), \
     new(x) w l lc rgb "#2471a3" dt 2 t sprintf("new: exponent %.2f", b2), \
     dat u 5:(strcol(2) eq "base" ? $16 : 1/0) w p pt 9 ps 1.5 lc rgb "#7d3c98" t (nbase > 0 ? "base: issue 34's baseline (the figures' method as it was)" : ""), \
     (nbase >= 2 ? base(x) : 1/0) w l lc rgb "#7d3c98" dt 2 t (nbase >= 2 ? sprintf("base: exponent %.2f", b3) : ""), \
     dat u 5:(strcol(2) eq "reuse" ? $16 : 1/0) w p pt 13 ps 1.5 lc rgb "#1e8449" t (nreuse > 0 ? "reuse: the new method with the ensembles' solves" : ""), \
     (nreuse >= 2 ? reuse(x) : 1/0) w l lc rgb "#1e8449" dt 2 t (nreuse >= 2 ? sprintf("reuse: exponent %.2f", b4) : ""), \
     dat u 5:16:1 w labels offset 0,1 font ",9" noenhanced notitle
