## Cross-check of engine/lti (hinf_norm, margins) against Octave's control package, outside CI.
## Issue 15; the figures it prints are quoted in engine/lti/README.md.
##
## Run from the repository root, after building the engine (Release) and the driver:
##   g++ -std=c++20 -O2 -I engine -I /usr/include/eigen3 scripts/oracles/lti_oracle.cpp \
##       build/engine/libambengine.a -o build/lti_oracle && build/lti_oracle build/oracle
##   octave-cli scripts/oracles/lti_vs_octave.m build/oracle
## (Debian 12: apt-get install octave octave-control.)
##
## The driver writes 60 seeded systems (40 for H-infinity, continuous and discrete, ζ from 1e-3 to 5e-2;
## 20 SISO loops) with our results, and the 50-state 4x4 benchmark system of tests/bench/bench_lti.cpp.
## A third referee, independent of both: a dense frequency sweep (5000 log points plus 4001 points across
## every pole's resonance), a lower bound of the peak.
pkg load control
args = argv ();
dir = "build/oracle";
if (numel (args) >= 1) dir = args{1}; endif

function sys = read_systems (file)
  fid = fopen (file, "r");
  sys = {};
  while true
    hdr = fgetl (fid);
    if (! ischar (hdr)) break; endif
    t = strsplit (strtrim (hdr));
    s.name = t{1}; s.Ts = str2double (t{2});
    n = str2double (t{3}); m = str2double (t{4}); p = str2double (t{5});
    rd = @(r, c) reshape (fscanf (fid, "%f", r * c), c, r).';
    s.A = rd (n, n); s.B = rd (n, m); s.C = rd (p, n); s.D = rd (p, m);
    fgetl (fid);
    sys{end+1} = s;
  endwhile
  fclose (fid);
endfunction

function G = make_ss (s)
  if (s.Ts > 0) G = ss (s.A, s.B, s.C, s.D, s.Ts); else G = ss (s.A, s.B, s.C, s.D); endif
endfunction

## max σ over a dense grid: log points plus points across every pole's resonance.
function [peak, wpk] = sweep_peak (s)
  p = eig (s.A);
  if (s.Ts > 0)
    wn = abs (log (p(abs (p) > 0))) / s.Ts; wmax = pi / s.Ts;
    w = [0, logspace(log10(wmax) - 6, log10(wmax), 5000)];
  else
    wn = abs (p); w = [0, logspace(-4, 4, 5000)];
  endif
  for k = 1:numel (wn)
    z = max (-real (p(k)) / max (abs (p(k)), eps), 1e-6);
    if (s.Ts > 0) z = max ((1 - abs (p(k))), 1e-6); endif
    w = [w, abs(wn(k)) * (1 + 20 * z * linspace(-1, 1, 4001))];
  endfor
  if (s.Ts > 0) w = w(w >= 0 & w <= pi / s.Ts); else w = w(w >= 0); endif
  peak = 0; wpk = 0;
  n = rows (s.A);
  for x = w
    if (s.Ts > 0) pt = exp (1i * x * s.Ts); else pt = 1i * x; endif
    v = max (svd (s.C * ((pt * eye (n) - s.A) \ s.B) + s.D));
    if (v > peak) peak = v; wpk = x; endif
  endfor
endfunction

function pt = ifelse_pt (s, x)
  if (s.Ts > 0) pt = exp (1i * x * s.Ts); else pt = 1i * x; endif
endfunction

function r = ifelse_s (c, a, b)
  if (c) r = a; else r = b; endif
endfunction

function k = kind (s)
  if (s.Ts > 0) k = "dt"; else k = "ct"; endif
endfunction

sys = read_systems (fullfile (dir, "systems.txt"));
ours = textscan (fopen (fullfile (dir, "our_norms.txt")), "%s %f %f %f");

## ---- H-infinity --------------------------------------------------------------------------------------
printf ("%-7s %-4s %22s %22s %22s %10s %10s %9s\n", "system", "type", "ours", "octave(1e-10)", "sweep", ...
        "ours/swp-1", "oct/swp-1", "octdef-1");
worst_ours = 0; worst_oct = 0; worst_def = 0; below_ours = 0; below_oct = 0;
for k = 1:40
  s = sys{k}; G = make_ss (s);
  h_oct = norm (G, inf, 1e-10); h_def = norm (G, inf);
  h_our = ours{2}(k);
  sw = sweep_peak (s);
  e_our = h_our / sw - 1; e_oct = h_oct / sw - 1; e_def = h_def / h_our - 1;
  worst_ours = max (worst_ours, abs (e_our)); worst_oct = max (worst_oct, abs (e_oct));
  worst_def = max (worst_def, abs (e_def));
  below_ours += (e_our < -1e-9); below_oct += (e_oct < -1e-9);
  printf ("%-7s %-4s %22.15g %22.15g %22.15g %10.2e %10.2e %9.1e\n", s.name, kind (s), ...
          h_our, h_oct, sw, e_our, e_oct, e_def);
endfor
printf ("H-infinity, 40 systems: max |ours/sweep - 1| = %.2e, max |octave(1e-10)/sweep - 1| = %.2e\n", ...
        worst_ours, worst_oct);
printf ("  below the sweep's lower bound by > 1e-9: ours %d, octave %d; octave default tolerance vs ours: max %.2e\n", ...
        below_ours, below_oct, worst_def);

## ---- margins -----------------------------------------------------------------------------------------
## our_margins.txt: name, margin's choice (GM, w, PM, w), then all_margins: nG (GM w)..., nP (PM w)...
## (rad/s). Checks: (1) each of our crossings, evaluated here: |L| = 1 or L real negative; (2) is the
## crossing Octave's margin reports among ours; (3) do the single choices agree (they need not: Octave
## picks the smallest GM >= 1 if any, else the largest < 1, and min(180 + arg L) unwrapped; ours are
## MATLAB's closest-to-0-dB and smallest |PM|).
fid = fopen (fullfile (dir, "our_margins.txt"));
ok_cross = 0; n_cross = 0; oct_found_gm = 0; oct_found_pm = 0; oct_gm = 0; oct_pm = 0;
same_gm = 0; same_pm = 0; oct_nan = 0; oct_nyq = 0;
wrap = @(x) mod (x + 180, 360) - 180;
printf ("\n%-7s %-3s %10s %10s %9s %10s | %10s %10s %9s %10s | %s\n", "loop", "", "GM ours", "w", "PM ours", "w", ...
        "GM octave", "w", "PM octave", "w", "Octave's crossings among ours / same choice");
for k = 1:20
  t = strsplit (strtrim (fgetl (fid)));
  v = str2double (t(2:end));
  choice = v(1:4); nG = v(5); G = reshape (v(6:5 + 2 * nG), 2, []).'; nP = v(6 + 2 * nG);
  P = reshape (v(7 + 2 * nG:6 + 2 * nG + 2 * nP), 2, []).';
  s = sys{40 + k}; n = rows (s.A);
  L = @(x) s.C * ((ifelse_pt (s, x) * eye (n) - s.A) \ s.B) + s.D;
  for i = 1:nG
    l = L (G(i, 2)); n_cross += 1;
    ok_cross += abs (imag (l)) <= 1e-8 * abs (l) && real (l) < 0 && abs (-1 / real (l) / G(i, 1) - 1) < 1e-9;
  endfor
  for i = 1:nP
    l = L (P(i, 2)); n_cross += 1;
    ok_cross += abs (abs (l) - 1) < 1e-9 && abs (wrap (180 + angle (l) * 180 / pi) - P(i, 1)) < 1e-6;
  endfor
  [gm, pm, wgm, wpm] = margin (make_ss (s));
  note = "";
  if (isfinite (gm))
    oct_gm += 1;
    hit = any (abs (G(:, 2) - wgm) <= 1e-6 * max (wgm, 1) & abs (G(:, 1) / gm - 1) < 1e-6);
    oct_found_gm += hit;
    if (! hit)
      if (s.Ts > 0 && abs (wgm - pi / s.Ts) < 1e-9 / s.Ts) oct_nyq += 1; note = [note " GM at Nyquist:"]; endif
      note = [note sprintf(" GM(%.6g at %.6g) not ours: L there = %s", gm, wgm, num2str (L (wgm)))];
    endif
  endif
  if (isnan (wpm) || isnan (wgm)) oct_nan += (isnan (wpm) && nP > 0) + (isnan (wgm) && nG > 0); endif
  if (isfinite (wpm))
    oct_pm += 1;
    hit = any (abs (P(:, 2) - wpm) <= 1e-6 * wpm & abs (P(:, 1) - wrap (pm)) < 1e-5);
    oct_found_pm += hit;
    if (! hit) note = [note sprintf(" PM(%.6g at %.6g) not ours: |L| there = %.12g", pm, wpm, abs (L (wpm)))]; endif
  endif
  sg = (isinf (gm) && isinf (choice(1))) || abs (gm / choice(1) - 1) < 1e-6;
  sp = (isnan (wpm) && isnan (choice(4))) || abs (wrap (pm) - choice(3)) < 1e-5;
  same_gm += sg; same_pm += sp;
  printf ("%-7s %-3s %10.6g %10.6g %9.4g %10.6g | %10.6g %10.6g %9.4g %10.6g | nG %d nP %d%s%s%s\n", s.name, kind (s), ...
          choice, gm, wgm, pm, wpm, nG, nP, ifelse_s (sg, "", " GM choice differs"), ifelse_s (sp, "", " PM choice differs"), note);
endfor
fclose (fid);
printf ("margins, 20 loops: %d of our %d crossings confirmed by direct evaluation here\n", ok_cross, n_cross);
printf ("  Octave's reported GM crossing among ours: %d of %d; PM crossing: %d of %d; crossings Octave missed (NaN): %d\n", ...
        oct_found_gm, oct_gm, oct_found_pm, oct_pm, oct_nan);
printf ("  Octave GM at Nyquist not among ours: %d; same single choice: GM %d/20, PM %d/20\n", oct_nyq, same_gm, same_pm);

## ---- timing: norm(sys, inf, 1e-10) on the benchmark system -------------------------------------------
b = read_systems (fullfile (dir, "bench_system.txt")){1};
G = make_ss (b);
t = zeros (1, 200);
for k = 1:numel (t)
  tic; h = norm (G, inf, 1e-10); t(k) = toc;
endfor
ourb = load (fullfile (dir, "our_bench.txt"));
printf ("\nbenchmark system (50 states, 4x4): ours %.15g; octave norm(sys, inf, 1e-10) = %.15g, median %.2f ms, min %.2f ms\n", ...
        ourb, h, 1e3 * median (t), 1e3 * min (t));
