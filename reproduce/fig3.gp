# Fig. 3: gnuplot -e "dir='reports/fig3'" reproduce/fig3.gp  (runs: reproduce/figures/fig3.ini).
# Per gradient (friction, viscosity) and Pe level that has runs: (a I) the snapshot at t = 1.65 of
# seed 1 with the gradient to the right; (a II) its outlines at the profile times; (b) the velocity
# of both cell ends against t for the gradient and the uniform case (seed 1); (c) u_cell of every
# seed, coloured by case (gradient right, gradient left, uniform), passive droplet dashed.
if (!exists("dir")) dir = 'reports/fig3'
have(f) = system("test -e ".f." && echo 1 || echo 0") + 0
# gradient, its case names, its Pe levels (10% above our threshold, the paper's, the e02 check's);
# the rungs: the ensembles' (m011 with the surface measure cut at 0.5, m011_gc05, decisions 31),
# r02_gc05 (their check), the paper's cut on r02 and m011 (decisions 29), r02 with the bdf2h step
# (r02_bdf2h, decisions 30) and e02
grads = "friction viscosity"
cright(g) = g eq 'friction' ? 'fright' : 'vright'
cleft(g) = g eq 'friction' ? 'fleft' : 'vleft'
cunif(g) = g eq 'friction' ? 'funiform' : 'vuniform'
pes(g) = g eq 'friction' ? "pe28p4 pe22 pe30" : "pe18p6 pe15 pe19p7"
rungs = "m011_gc05 r02_gc05 m011 r02 r02_bdf2h e02"
# the passive droplets are the same runs for both steps
prung(rg) = rg eq 'r02_bdf2h' ? 'r02' : rg
# a run the Courant guard stopped is rerun at dt 0.005 under the name with _dt005 (fig3.ini): prefer it
run(g, c, p, s, r) = (rd = dir.'/runs/'.g.'_'.c.'_'.p.'_s'.s.'_'.r, have(rd.'_dt005/timeseries.dat') ? rd.'_dt005' : rd)
set grid lc rgb "#dddddd"
do for [g in grads] {
  do for [p in pes(g)] {
    do for [rg in rungs] {
      r1 = run(g, cright(g), p, 1, rg)
      if (have(r1.'/timeseries.dat')) {
        tag = g.'_'.p.'_'.rg
        call 'reproduce/snapshot.gp' r1 dir.'/fig3_'.tag.'_s1' g.', gradient to the right, '.p.', seed 1, '.rg
        set terminal pngcairo size 1400,760 font ",11"
        set output dir.'/fig3_'.tag.'.png'
        set multiplot layout 2,2 title 'Fig. 3, '.g.' gradient, '.p.', rung '.rg noenhanced
        files = system("ls ".r1."/surface_t*.dat 2>/dev/null | awk -F surface_t '{print $NF, $0}' | sort -g | cut -d' ' -f2")
        set title "(a II) phi = 1/2 outlines, gradient to the right, seed 1"
        set xlabel "z"
        set ylabel "rho"
        set key top left font ",9"
        if (words(files) > 0) {
          plot for [f in files] f u 3:4 w l lw 2 title "t = ".substr(f, strstrt(f, "surface_t") + 9, strlen(f) - 4), \
               1 w l lc rgb "black" title 'wall'
        } else { plot 1 w l lc rgb "black" title 'wall' }
        ru = run(g, cunif(g), p, 1, rg)
        set title "(b) velocity of the cell ends, seed 1: gradient (solid), uniform (dashed)"
        set xlabel "t"
        set ylabel "u"
        plot r1.'/timeseries.dat' u 2:8 w l lw 2 lc rgb "#2b3a8c" title 'left end', \
             r1.'/timeseries.dat' u 2:9 w l lw 2 lc rgb "#d7301f" title 'right end', \
             (have(ru.'/timeseries.dat') ? ru.'/timeseries.dat' : '/dev/null') u 2:8 w l lw 2 dt 2 lc rgb "#2b3a8c" title 'left end, uniform', \
             (have(ru.'/timeseries.dat') ? ru.'/timeseries.dat' : '/dev/null') u 2:9 w l lw 2 dt 2 lc rgb "#d7301f" title 'right end, uniform', \
             0 w l lc rgb "black" notitle
        set title "c_R - c_L, every seed: gradient right (blue), left (red), uniform (grey)"
        set ylabel "c_R - c_L"
        set key off
        plot for [s = 1:10] (f = run(g, cright(g), p, s, rg).'/timeseries.dat', have(f) ? f : '/dev/null') u 2:($11 - $10) w l lw 1.5 lc rgb "#2b3a8c", \
             for [s = 1:10] (f = run(g, cleft(g), p, s, rg).'/timeseries.dat', have(f) ? f : '/dev/null') u 2:($11 - $10) w l lw 1.5 lc rgb "#d7301f", \
             for [s = 1:10] (f = run(g, cunif(g), p, s, rg).'/timeseries.dat', have(f) ? f : '/dev/null') u 2:($11 - $10) w l lw 1.5 lc rgb "#888888", \
             0 w l lc rgb "black" notitle
        rp = dir.'/runs/'.g.'_passive_'.prung(rg)
        set title "(c) u_{cell}: gradient right (blue), left (red), uniform (grey), passive (dashed)"
        set ylabel "u_{cell}"
        plot for [s = 1:10] (f = run(g, cright(g), p, s, rg).'/timeseries.dat', have(f) ? f : '/dev/null') u 2:5 w l lw 1.5 lc rgb "#2b3a8c", \
             for [s = 1:10] (f = run(g, cleft(g), p, s, rg).'/timeseries.dat', have(f) ? f : '/dev/null') u 2:5 w l lw 1.5 lc rgb "#d7301f", \
             for [s = 1:10] (f = run(g, cunif(g), p, s, rg).'/timeseries.dat', have(f) ? f : '/dev/null') u 2:5 w l lw 1.5 lc rgb "#888888", \
             (have(rp.'/timeseries.dat') ? rp.'/timeseries.dat' : '/dev/null') u 2:5 w l lw 2 dt 2 lc rgb "black", \
             0 w l lc rgb "black" notitle
        unset multiplot
      }
    }
  }
}
