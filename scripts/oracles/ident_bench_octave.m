## Octave's n4sid (octave-control, SLICOT IB01AD/IB01BD) timed on the data file of bench_ident
## (`bench_ident --write-data=FILE.csv`: columns t, u1 … u4, y1, y2), order 9. Run by
## scripts/oracles/ident_bench_vs_octave.sh, which times ours on the same file; not part of CI.
##   octave-cli scripts/oracles/ident_bench_octave.m FILE.csv [S|default [ALG]] | baseline
## S: block rows (default: Octave's, min(2n, n + 10) = 18 at n = 9); ALG: cholesky (Octave's default: the
## correlation matrix's Cholesky factor), "fast qr" or qr (a QR factorisation of the Hankel matrix, as ours).
## Prints the wall and CPU time of the n4sid call alone and the largest pole radius; "baseline" loads the
## package and the data and stops (the interpreter's own peak memory).
pkg load control
args = argv ();
file = args{1};
d = dlmread (file, ",", 1, 0);
dat = iddata (d(:, 6:7), d(:, 2:5), 1);
if (numel (args) >= 2 && strcmp (args{2}, "baseline")) return; endif  # the interpreter and the data alone
opts = {};
if (numel (args) >= 2 && ! strcmp (args{2}, "default")) opts = [opts, {"s", str2double(args{2})}]; endif
if (numel (args) >= 3) opts = [opts, {"alg", args{3}}]; endif
t0 = cputime (); tic ();
sys = n4sid (dat, 9, opts{:});
wall = toc (); cpu = cputime () - t0;
printf ("octave n4sid %s: %.3f s wall, %.3f s cpu, largest |pole| %.6f\n", strjoin (args(2:end), " "), wall, cpu, ...
        max (abs (eig (sys.a))));
