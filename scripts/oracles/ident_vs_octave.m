## Cross-check of engine/ident against Octave's control package (SLICOT IB01AD/IB01BD through n4sid, moesp,
## moen4), outside CI. The figures it prints are quoted in engine/ident/README.md beside test_ident's.
##
## Run from the repository root (Debian 12: apt-get install octave octave-control):
##   octave-cli scripts/oracles/ident_vs_octave.m ../shared/data/daisy
## The split and the fit are the ones of test_ident (DaisyData.*): estimation on the first half, validation on
## the second, fit % = 100 (1 - |y - yhat| / |y - mean(y)|) per output, the initial state estimated by least
## squares from the validation data (MATLAB compare's default) and x0 = 0 beside it.
pkg load control
args = argv ();
dir = "../shared/data/daisy";
if (numel (args) >= 1) dir = args{1}; endif

function f = fits (sys, u, y, x0)
  yh = lsim (sys, u, [], x0);
  f = 100 * (1 - sqrt (sum ((y - yh) .^ 2)) ./ sqrt (sum ((y - mean (y)) .^ 2)));
endfunction

function x0 = initial_state (sys, u, y)
  [A, ~, C] = ssdata (sys);
  n = rows (A); p = columns (y); N = rows (y);
  e = y - lsim (sys, u, [], zeros (n, 1));
  O = zeros (N * p, n); M = C;
  for k = 1:N
    O((k - 1) * p + (1:p), :) = M; M = M * A;
  endfor
  x0 = O \ reshape (e.', [], 1);
endfunction

cases = {"CD_player_arm.dat", 2, 4; "robot_arm.dat", 1, 4};
for c = 1:rows (cases)
  d = load ([dir "/" cases{c, 1}]);
  m = cases{c, 2}; n = cases{c, 3};
  N = rows (d); h = floor (N / 2);
  u = d(:, 1:m); y = d(:, m + 1:end);
  est = iddata (y(1:h, :), u(1:h, :), 1);
  uv = u(h + 1:end, :); yv = y(h + 1:end, :);
  for method = {"n4sid", "moesp", "moen4"}
    tic; sys = feval (method{1}, est, n); t = toc;
    x0 = initial_state (sys, uv, yv);
    printf ("%s %s order %d: fit %s %% (x0 = 0: %s %%), %.3f s\n", cases{c, 1}, method{1}, n, ...
            mat2str (fits (sys, uv, yv, x0), 4), mat2str (fits (sys, uv, yv, zeros (n, 1)), 4), t);
  endfor
endfor
