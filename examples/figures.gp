# The paper's Figs. 2-11 from the TSV tables of examples/figures.sh.
#   gnuplot -e "dir='examples/figures'; ath2_09=...; ath2_08=..." examples/figures.gp
# Styles follow the paper: mu = 2 dashed lines and circles, mu = 1 solid lines and
# triangles, mu = 1/2 dotted lines and squares (Fig. 4: alpha = 1, 0.9, 0.8 as solid,
# dashed, dotted with circles, squares, triangles); theory lines, DSMC symbols with
# error bars (the blocked jackknife); a dotted vertical line at a_th^2; the continued branch
# (a < a_th, gamma < 0) on a grey background and drawn thinner.
if (!exists("dir")) dir = "examples/figures"
if (!exists("ath2_09")) ath2_09 = 0.0827
if (!exists("ath2_08")) ath2_08 = 0.1815

set datafile separator "\t"
set datafile missing "-"
set datafile columnheaders
set encoding utf8
FONT = "DejaVu Sans,13"

c2 = "#c0392b"; c1 = "#1f3a93"; c05 = "#1e8449"      # mu = 2, 1, 1/2
ca = "#000000"; cb = "#c0392b"; cc = "#1f3a93"       # alpha = 1, 0.9, 0.8 (Fig. 4)
grey = "#eeeeee"

pts = dir."/dsmc_points.tsv"
th(a, m) = sprintf("%s/theory_a%s_mu%s.tsv", dir, a, m)
thc(a, m) = sprintf("%s/theory_cont_a%s_mu%s.tsv", dir, a, m)
is(x, v) = abs(x - v) < 1e-6

# x range from the DSMC points
stats pts using (column("a")**2) nooutput
xmax = STATS_max * 1.12
if (xmax < 0.5) xmax = 0.5

# ---------------------------------------------------------------- Fig. 2
set terminal pngcairo enhanced size 800,600 font FONT linewidth 1.5
set output dir."/fig02_threshold.png"
set xlabel "coefficient of restitution {/Symbol a}"
set ylabel "threshold shear rate a_{th}"
set xrange [0:1]
set yrange [0:*]
set key at graph 0.03, graph 0.03 bottom left Left reverse box opaque font "DejaVu Sans,11" spacing 1.2 width 1
set grid lc rgb "#dddddd"
set title "Fig. 2: threshold shear rate of the nonlinear Couette flow (d = 3)"
plot dir."/theory_thresholds.tsv" using "alpha":"a_th" with lines lw 2 lc rgb ca dt 1 \
        title "a_{th}: exact solution of the kinetic model (III.15)", \
     "" using "alpha":"a_th_ns_model" with lines lw 2 lc rgb cb dt 2 \
        title "a@^{NS}_{th}: Navier-Stokes, kinetic-model coefficients", \
     "" using "alpha":"a_th_ns_hard_spheres" with lines lw 2 lc rgb cc dt 4 \
        title "a@^{NS}_{th}: Navier-Stokes, hard spheres (1st Sonine)", \
     "" using "alpha":"a_min" with lines lw 1 lc rgb "#777777" dt 3 \
        title "a_{min}: lower end of the continued branch"
unset title
unset grid

# ---------------------------------------------------------------- Figs. 3, 11
prof(name, fig, what) = 0
do for [F in "fig03_kinetic fig11_boltzmann"] {
    if (F eq "fig03_kinetic") { out = "fig03_profiles.png"; ttl = "Fig. 3: kinetic-model DSMC, {/Symbol a} = 0.9, {/Symbol m} = 2, {/Symbol w} = 1, L = 3.25, U = 10" }
    if (F eq "fig11_boltzmann") { out = "fig11_boltzmann_profiles.png"; ttl = "Fig. 11: Boltzmann DSMC (hard spheres), {/Symbol a} = 0.9, {/Symbol m} = 2, {/Symbol w} = 1, L = 7.14, U = 10" }
    t1 = dir."/".F."_t1.tsv"
    st = dir."/".F."_steady.tsv"
    set terminal pngcairo enhanced size 800,1200 font FONT linewidth 1.5
    set output dir."/".out
    stats st using "y" nooutput
    yb = 0.5 * STATS_max                           # the bulk: |y| < L/4
    set obj 2 rect from -yb, graph 0 to yb, graph 1 fc rgb "#f2f2f2" fs solid noborder behind
    set label 3 "bulk" at 0, graph 0.93 center front font "DejaVu Sans,10" tc rgb "#777777"
    set multiplot layout 3,1 title ttl font "DejaVu Sans,12"
    set xlabel "y / ℓ̄"
    set autoscale xfix
    set offsets graph 0.03, graph 0.03, graph 0.05, graph 0.05
    set xrange [*:*]
    set yrange [*:*]
    set ylabel "p_i / (n̄_i T_w)"
    set key default
    set key at graph 0.5, graph 0.45 center horizontal box opaque font "DejaVu Sans,11" maxrows 2 width -2
    plot t1 using "y":"p_2" with points pt 6 ps 1.2 lc rgb c1 title "gas, t ≈ τ̄", \
         t1 using "y":"p_1" with points pt 8 ps 1.2 lc rgb c2 title "impurity, t ≈ τ̄", \
         st using "y":"p_2" with points pt 7 ps 1.0 lc rgb c1 title "gas, steady state", \
         st using "y":"p_1" with points pt 9 ps 1.0 lc rgb c2 title "impurity, steady state"
    set ylabel "u_{x,i} / v_0"
    set key default
    set key top left vertical box opaque font "DejaVu Sans,11"
    plot t1 using "y":"ux_2" with points pt 6 ps 1.2 lc rgb c1 title "gas, t ≈ τ̄", \
         t1 using "y":"ux_1" with points pt 8 ps 1.2 lc rgb c2 title "impurity, t ≈ τ̄", \
         st using "y":"ux_2" with points pt 7 ps 1.0 lc rgb c1 title "gas, steady state", \
         st using "y":"ux_1" with points pt 9 ps 1.0 lc rgb c2 title "impurity, steady state"
    # the enslaving of the impurity in the steady state (the theory: both uniform in the bulk)
    set ylabel "steady state"
    set key default
    set key at graph 0.5, graph 0.5 center vertical box opaque font "DejaVu Sans,11"
    set yrange [0.85:*]
    plot st using "y":(column("T_1") / column("T_2")) with linespoints pt 9 ps 0.9 lc rgb c2 title "{/Symbol c} = T_1/T_2", \
         st using "y":(column("n_1") / column("n_2")) with linespoints pt 5 ps 0.8 lc rgb c05 title "n_1/n_2 (each over its mean)"
    set yrange [*:*]
    unset multiplot
    unset obj 2; unset label 3
    set autoscale x
    set offsets 0, 0, 0, 0
}

# ---------------------------------------------------------------- Fig. 4: gamma
set terminal pngcairo enhanced size 800,600 font FONT linewidth 1.5
set output dir."/fig04_gamma.png"
set title "Fig. 4: thermal curvature {/Symbol g} of the gas, eq. (III.9)\nlines: theory; symbols: DSMC ({/Symbol m} = 1 runs); grey: continued branch" font "DejaVu Sans,12"
set xlabel "a^2"
set ylabel "{/Symbol g}"
set xrange [0:xmax]
set yrange [*:*]
set key default
set key top left box opaque font "DejaVu Sans,11" samplen 3
set arrow 1 from ath2_09, graph 0 to ath2_09, graph 1 nohead dt 3 lc rgb cb
set arrow 2 from ath2_08, graph 0 to ath2_08, graph 1 nohead dt 3 lc rgb cc
set obj 1 rect from 0, graph 0 to ath2_08, graph 1 fc rgb grey fs solid noborder behind
set xzeroaxis lt 1 lc rgb "#999999"
plot NaN with linespoints lw 2 dt 1 pt 7 ps 1.1 lc rgb ca title "{/Symbol a} = 1", \
     NaN with linespoints lw 2 dt 2 pt 5 ps 1.1 lc rgb cb title "{/Symbol a} = 0.9", \
     NaN with linespoints lw 2 dt 3 pt 9 ps 1.3 lc rgb cc title "{/Symbol a} = 0.8", \
     th("1", "1") using "a2":"gamma" with lines lw 2 dt 1 lc rgb ca notitle, \
     pts using (is($1, 1) && is($2, 1) ? column("a")**2 : NaN):"gamma":(2 * column("a") * column("a_err")):"gamma_err" \
         with xyerrorbars pt 7 ps 1.1 lc rgb ca notitle, \
     th("0.9", "1") using "a2":"gamma" with lines lw 2 dt 2 lc rgb cb notitle, \
     thc("0.9", "1") using "a2":"gamma" with lines lw 1 dt 2 lc rgb cb notitle, \
     pts using (is($1, 0.9) && is($2, 1) ? column("a")**2 : NaN):"gamma":(2 * column("a") * column("a_err")):"gamma_err" \
         with xyerrorbars pt 5 ps 1.1 lc rgb cb notitle, \
     th("0.8", "1") using "a2":"gamma" with lines lw 2 dt 3 lc rgb cc notitle, \
     thc("0.8", "1") using "a2":"gamma" with lines lw 1 dt 3 lc rgb cc notitle, \
     pts using (is($1, 0.8) && is($2, 1) ? column("a")**2 : NaN):"gamma":(2 * column("a") * column("a_err")):"gamma_err" \
         with xyerrorbars pt 9 ps 1.3 lc rgb cc notitle
unset title
unset arrow 1; unset arrow 2; unset obj 1; unset label 1; unset xzeroaxis

# ---------------------------------------------------------------- Figs. 5-10
# one figure per impurity quantity, three panels alpha = 1, 0.9, 0.8
names = "chi eta1 N1 M1 lambda1 phi1"
files = "fig05_chi fig06_eta1 fig07_N1 fig08_M1 fig09_lambda1 fig10_phi1"
array labels[6] = ["{/Symbol c} = T_1/T_2", "{/Symbol h}_1", "N_1", "M_1", "{/Symbol l}_1", "{/Symbol f}_1"]
eqs = "(n9) (III.29) (III.30) (III.31) (III.32) (III.33)"
alphas = "1 0.9 0.8"
do for [k = 1:6] {
    q = word(names, k)
    qe = q."_err"
    set terminal pngcairo enhanced size 800,1150 font FONT linewidth 1.5
    set output dir."/".word(files, k).".png"
    set multiplot layout 3,1 title sprintf("Fig. %d: %s of the impurity, eq. %s\nlines: theory; symbols: DSMC; grey: continued branch a < a_{th} ({/Symbol g} < 0)", k + 4, labels[k], word(eqs, k)) font "DejaVu Sans,12"
    do for [j = 1:3] {
        A = word(alphas, j)
        av = A + 0
        ath2 = (j == 1) ? 0 : ((j == 2) ? ath2_09 : ath2_08)
        set xrange [0:xmax]
        set yrange [*:*]
        set xlabel (j == 3) ? "a^2" : ""
        set ylabel labels[k]
        set key default
        if (j == 1) { set key top center horizontal outside font "DejaVu Sans,11" samplen 3 width 1 } else { unset key }
        set label 2 sprintf("{/Symbol a} = %s", A) at graph 0.03, graph 0.9 left front font "DejaVu Sans,12"
        if (j > 1) {
            set arrow 1 from ath2, graph 0 to ath2, graph 1 nohead dt 3 lc rgb "#000000"
            set obj 1 rect from 0, graph 0 to ath2, graph 1 fc rgb grey fs solid noborder behind
            set label 2 at graph 0.03 + 1.0 * ath2 / xmax, graph 0.9
        }
        plot NaN with linespoints lw 2 dt 2 pt 7 ps 1.0 lc rgb c2 title "{/Symbol m} = 2", \
             NaN with linespoints lw 2 dt 1 pt 9 ps 1.2 lc rgb c1 title "{/Symbol m} = 1", \
             NaN with linespoints lw 2 dt 3 pt 5 ps 1.0 lc rgb c05 title "{/Symbol m} = 1/2", \
             th(A, "2") using "a2":q with lines lw 2 dt 2 lc rgb c2 notitle, \
             th(A, "1") using "a2":q with lines lw 2 dt 1 lc rgb c1 notitle, \
             th(A, "0.5") using "a2":q with lines lw 2 dt 3 lc rgb c05 notitle, \
             thc(A, "2") using "a2":q with lines lw 1 dt 2 lc rgb c2 notitle, \
             thc(A, "1") using "a2":q with lines lw 1 dt 1 lc rgb c1 notitle, \
             thc(A, "0.5") using "a2":q with lines lw 1 dt 3 lc rgb c05 notitle, \
             pts using (is($1, av) && is($2, 2) ? column("a")**2 : NaN):q:(2 * column("a") * column("a_err")):qe \
                 with xyerrorbars pt 7 ps 1.0 lc rgb c2 notitle, \
             pts using (is($1, av) && is($2, 1) ? column("a")**2 : NaN):q:(2 * column("a") * column("a_err")):qe \
                 with xyerrorbars pt 9 ps 1.2 lc rgb c1 notitle, \
             pts using (is($1, av) && is($2, 0.5) ? column("a")**2 : NaN):q:(2 * column("a") * column("a_err")):qe \
                 with xyerrorbars pt 5 ps 1.0 lc rgb c05 notitle
        unset arrow 1; unset obj 1; unset label 2
    }
    unset multiplot
}
