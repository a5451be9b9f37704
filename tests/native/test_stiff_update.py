"""The stiff integrator's linear algebra (``native/stiff.c``) on a synthetic piecewise-linear
right-hand side, through a small C driver compiled with gcc.

``f(y) = p - a∘y + R·clip(S·y + c, lo, hi)``: the limiters' inputs ``s = S·y + c`` sit
where the board's nets keep them (``w_nets``, role s), so the integrator tracks their
regions as on a board. A sequence of states switches chosen limiters one group at a time;
the integrator that follows it keeps one Jacobian and updates it by the switched
limiters' rank, one that starts afresh at every state computes it by finite differences.

Checked: the updated Jacobian equals the exact one (``−diag(a) + R·D·S``) as closely as a
fresh finite-difference one does (both ~1e-7 of ``max|J|``: the differences' rounding), and
the steps taken with either agree to 1e-9 (measured ~1e-11); a switch of more than
``STIFF_UPDATE_RANK`` limiters takes a fresh Jacobian; differences that would cross a
limiter sitting next to its threshold go the other way (the Jacobian of the state's
region, not of its neighbour's); the RODAS4 step through the
blocked LU (61 states: panels and tiles with remainders, a step size that makes the
partial pivoting swap rows) equals :func:`pdnn_circuit.core.ode.rosenbrock_step` with a
dense numpy solve of the same Jacobian to 1e-12.
"""

from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np
import pytest

from helpers import require_tool
from pdnn_circuit.core import ode
from pdnn_circuit.native.constants import HEADER_NAME, constants_header

N = 61
H = 0.37  # a step far beyond the explicit stability bound: pivoting in I/(h gamma) - J
H_SMOOTH = 1e-3  # a step that stays in its limiters' regions (accepted at rtol 1e-6)
DRIVER = r"""
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "stiff.h"

static int N;
static double *Sm, *Rm, *cv, *pv, *av;

static void rhs(PdnnModel *m, const double *y, double *f)
{
    double *s = m->w_nets + PDNN_ROLE_S * N;
    int i, j;
    for (i = 0; i < N; i++) {
        double t = cv[i];
        for (j = 0; j < N; j++) t += Sm[i * N + j] * y[j];
        s[i] = t;
    }
    for (i = 0; i < N; i++) {
        double t = pv[i] - av[i] * y[i];
        for (j = 0; j < N; j++) t += Rm[i * N + j] * fmin(fmax(s[j], m->lo_v[j]), m->hi_v[j]);
        f[i] = t;
    }
}

static double *get(FILE *in, size_t n)
{
    double *v = malloc(sizeof(double) * n);
    if (!v || fread(v, sizeof(double), n, in) != n) exit(3);
    return v;
}

int main(int argc, char **argv)
{
    FILE *in = fopen(argv[1], "rb"), *out = fopen(argv[2], "wb");
    const int fresh = argc > 3;
    double hdr[3], h, *Y;
    PdnnModel m;
    PdnnStiff *w = NULL;
    int t, nt;
    (void)argc;
    if (!in || !out || fread(hdr, sizeof(double), 3, in) != 3) return 2;
    N = (int)hdr[0];
    nt = (int)hdr[1];
    h = hdr[2];
    Sm = get(in, (size_t)N * N);
    Rm = get(in, (size_t)N * N);
    cv = get(in, N);
    pv = get(in, N);
    av = get(in, N);
    memset(&m, 0, sizeof m);
    m.k = m.ns = m.n = N;
    m.lo_v = get(in, N);
    m.hi_v = get(in, N);
    Y = get(in, (size_t)nt * N);
    m.par[P_KAPPA] = 1.0;
    m.rail = m.sr = m.xr = m.srm = INFINITY;
    m.y = calloc(N, sizeof(double));
    m.f = calloc(N, sizeof(double));
    m.ytmp = calloc(N, sizeof(double));
    m.w_nets = calloc((size_t)PDNN_NROLES * N, sizeof(double));
    for (t = 0; t < nt; t++) {
        double err, cnt[3];
        if (fresh || !w) {
            pdnn_stiff_free(w);
            w = pdnn_stiff_new(N, N);
            if (!w) return 4;
        } else {
            pdnn_stiff_moved(w);
        }
        memcpy(m.y, Y + (size_t)t * N, sizeof(double) * N);
        rhs(&m, m.y, m.f);
        err = pdnn_stiff_step(&m, w, rhs, h, 1e-6, 1e-6, 1.0);
        cnt[0] = (double)pdnn_stiff_jacobians(w);
        cnt[1] = (double)pdnn_stiff_updates(w);
        cnt[2] = err;
        fwrite(cnt, sizeof(double), 3, out);
        fwrite(pdnn_stiff_jacobian(w), sizeof(double), (size_t)N * N, out);
        fwrite(m.ytmp, sizeof(double), N, out);
    }
    pdnn_stiff_free(w);
    fclose(out);
    return 0;
}
"""


@pytest.fixture(scope="module")
def driver(tmp_path_factory):
    gcc = require_tool("gcc")
    tmp = tmp_path_factory.mktemp("stiff_driver")
    src = Path(ode.__file__).resolve().parent.parent / "native"
    for name in ("model.h", "stiff.h", "stiff.c"):
        (tmp / name).write_text((src / name).read_text())
    (tmp / HEADER_NAME).write_text(constants_header())
    (tmp / "driver.c").write_text(DRIVER)
    exe = tmp / "driver"
    cmd = [gcc, "-O3", "-Wall", "-Wextra", "-Werror", "-std=c99", "-ffp-contract=off", "-I", str(tmp), "-o", str(exe),
           str(tmp / "driver.c"), str(tmp / "stiff.c"), "-lm"]
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    return exe, tmp


def _problem(seed=3, spread=0.5):
    rng = np.random.default_rng(seed)
    S = np.eye(N) + 0.3 * rng.standard_normal((N, N)) / np.sqrt(N)
    R = -(np.eye(N) + spread * rng.standard_normal((N, N)) / np.sqrt(N)) * 40.0  # stiff
    c = rng.uniform(-0.3, 0.3, N)
    p = rng.standard_normal(N)
    a = rng.uniform(0.5, 2.0, N)
    lo, hi = -np.ones(N), np.ones(N)
    # states: y0, then groups of limiters pushed across a threshold, the others' inputs kept
    y = np.linalg.solve(S, rng.uniform(-0.8, 0.8, N) - c)
    groups = [[5], [7, 20, 33], list(range(40, 42 + ode.STIFF_UPDATE_RANK)), [1, 59], [10]]
    states = [y]
    for t, g in enumerate(groups):
        s = S @ states[-1] + c
        ds = np.zeros(N)
        ds[g] = np.where(np.abs(s[g]) < 1, np.sign(s[g] + 1e-3) * 1.5 - s[g], -s[g] * 0.5)
        if t == len(groups) - 1:  # a limiter left 1e-13 inside its upper threshold: differences cross it
            ds[11] = hi[11] - 1e-13 - s[11]
        states.append(states[-1] + np.linalg.solve(S, ds))
    return S, R, c, p, a, lo, hi, np.array(states), groups


def _run(driver, prob, fresh, h=H):
    exe, tmp = driver
    S, R, c, p, a, lo, hi, Y, _ = prob
    inp, out = tmp / "in.bin", tmp / ("fresh.bin" if fresh else "chain.bin")
    np.concatenate([[N, len(Y), h], S.ravel(), R.ravel(), c, p, a, lo, hi, Y.ravel()]).astype(float).tofile(inp)
    subprocess.run([str(exe), str(inp), str(out)] + (["fresh"] if fresh else []), check=True)
    raw = np.fromfile(out)
    per = 3 + N * N + N
    rows = []
    for t in range(len(Y)):
        blk = raw[t * per:(t + 1) * per]
        rows.append((blk[:3], blk[3:3 + N * N].reshape(N, N).T, blk[3 + N * N:]))  # J column-major
    return rows


def _exact_jacobian(prob, y):
    S, R, c, _, a, lo, hi, _, _ = prob
    s = S @ y + c
    return -np.diag(a) + R @ (((s >= lo) & (s <= hi)).astype(float)[:, None] * S)


def test_rank_update_equals_a_fresh_jacobian(driver):
    prob = _problem()
    Y, groups = prob[7], prob[8]
    chain, fresh = _run(driver, prob, False, H_SMOOTH), _run(driver, prob, True, H_SMOOTH)
    switched = [len(g) for g in groups]
    assert all(n <= ode.STIFF_UPDATE_RANK for n in switched if n != switched[2]) and switched[2] > ode.STIFF_UPDATE_RANK
    # counters (full Jacobians, rank updates) after each state: the third group is too many
    assert [tuple(r[0][:2]) for r in chain] == [(1, 0), (1, 1), (1, 2), (2, 2), (2, 3), (2, 4)]
    s_last = prob[0] @ Y[-1] + prob[2]
    assert 0 < prob[6][11] - s_last[11] < 1e-12
    for t, y in enumerate(Y):
        J = _exact_jacobian(prob, y)
        scale = np.max(np.abs(J))
        e_chain = np.max(np.abs(chain[t][1] - J)) / scale
        e_fresh = np.max(np.abs(fresh[t][1] - J)) / scale
        assert e_fresh < 1e-7
        assert e_chain < max(10 * e_fresh, 1e-7), (t, e_chain, e_fresh)
        # the step with the updated Jacobian: accepted, the same to the Jacobians' difference
        assert chain[t][0][2] <= 1.0 and fresh[t][0][2] <= 1.0
        assert np.max(np.abs(chain[t][2] - fresh[t][2])) <= 1e-9 * np.max(np.abs(fresh[t][2]))


def test_step_through_the_blocked_lu_equals_a_dense_solve(driver):
    prob = _problem(seed=5, spread=4.0)  # off-diagonal R: the LU swaps rows
    S, R, c, p, a, lo, hi, Y, _ = prob

    def fun(y):
        return p - a * y + R @ np.clip(S @ y + c, lo, hi)

    for y, (_, J, ynew) in zip(Y, _run(driver, prob, True)):
        A = np.eye(N) / (H * ode.ROS_GAMMA) - J
        ref, _ = ode.rosenbrock_step(fun, lambda b: np.linalg.solve(A, b), y, fun(y), H)
        assert np.max(np.abs(ynew - ref)) <= 1e-12 * np.max(np.abs(ref))
