"""The compiled core with every lag on, against an independent reference of the circuit model.

The reference below is the model of docs/circuit-model.md written out once more, directly
from its equations and the lowered board's drawn values (``Board.real``, thresholds and
sources), with nothing taken from the C core or the numpy emulator: quantised weights,
multiplier input clip, multiplier products and their poles with a slew limit, summer poles,
limiter overdrive recovery, integrator op-amp poles, the integrator with its leak, slew
limit and rails. It is integrated by scipy's Radau (implicit, order 5) to rtol 1e-10, so
its own error is far below what is compared.

The kernel runs at tol = 1e-9, where its own step control is tight on the integrators
(local error ``ERR_FACTOR·tol`` = 1e-11 relative) and on the lags at rest
(``POLE_ATOL_FRACTION·tol·κ``). What remains is the motion term of the lags' error scale,
``POLE_ATOL_MOTION·q`` (V per step, q the quiescence, ~1 V early in a transient), which
does not shrink with tol: harmless for fast poles (their errors decay within τ ≪ λ), it
lets a slow lag (a recovery memory of 0.2 λ, a slewing multiplier, which follows its
target only at SR) carry errors of that size into ``λḋ`` for a while (the k² per-product
states of a slewing bank weigh 1/k each in the error norm, which loosens them further).
Measured: ≤ 1e-10 with only fast lags or none, ≤ 6.7e-6 with slow ones (1.3e-4 at
tol = 1e-6; 6e-9 at 1e-9 without the motion term); we ask 1e-8 and 1e-5.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from helpers import random_qp, require_tool
from pdnn_circuit.circuit.spec import get_spec
from pdnn_circuit.core.lvi import LVI



@pytest.fixture(scope="module")
def gcc():
    return require_tool("gcc")


def softclip(x, lo, hi, knee):
    if knee <= 0:
        return np.minimum(np.maximum(x, lo), hi)
    out = x.copy()
    out = np.where(np.isfinite(lo), lo + knee * np.logaddexp(0.0, (x - lo) / knee), out)
    return out - np.where(np.isfinite(hi), knee * np.logaddexp(0.0, (x - hi) / knee), 0.0)


class Reference:
    """``λẏ`` of one board (volts, time in λ) from the model's equations."""

    def __init__(self, board):
        R, sp, lvi = board.real, board.spec, board.lvi
        k = self.k = lvi.k
        self.sp = sp
        W = lvi.M.astype(float)
        if np.isfinite(sp.mul_bits):
            q = sp.mul_range / 2.0 ** (sp.mul_bits - 1)
            W = q * np.rint(W / q)
        self.MA = R.gmA[0] * W * R.maskA
        self.MB = R.gmB[0] * W.T * R.maskB
        self.omA, self.omB, self.gsA, self.gsB = R.omA[0], R.omB[0], R.gsA[0], R.gsB[0]
        self.o = [R.o1[0], R.o2[0], R.o3[0], R.o4[0], R.o5[0]]
        self.g2, self.g3, self.g5 = R.g2[0], R.g3[0], R.g5[0]
        self.hasMd, self.hasMTe = R.hasMd, R.hasMTe
        self.p_v, self.lo_v, self.hi_v = board.p_v, board.lo_v[0], board.hi_v[0]
        self.lam_ratio, self.oI = R.lam_ratio[0], R.oI[0]
        lam = sp.lam
        pole = lambda f: 1.0 / (2 * np.pi * f) / lam  # noqa: E731
        self.tau_s = R.tau[0] if np.isfinite(sp.gbw) else None  # (5, k)
        self.tau_i = pole(sp.int_gbw) if np.isfinite(sp.int_gbw) else None
        self.tau_q = sp.lim_recovery / lam if sp.lim_recovery > 0 else None
        self.tau_m = pole(sp.mul_bandwidth) if np.isfinite(sp.mul_bandwidth) else None
        self.sr_m = sp.mul_slew_rate * lam
        self.sizes = [("d", k)] + ([("sum", 5 * k)] if self.tau_s is not None else []) \
            + ([("ri", k)] if self.tau_i is not None else []) + ([("q", k)] if self.tau_q is not None else []) \
            + ([("mA", k * k), ("mB", k * k)] if self.tau_m is not None else [])

    def sat(self, x):
        r = self.sp.rail
        return np.clip(x, -r, r) if np.isfinite(r) else x

    def split(self, y):
        out, at = {}, 0
        for name, n in self.sizes:
            out[name] = y[at:at + n]
            at += n
        return out

    def evaluate(self, y, init=False):
        """(rates, the lags' targets); with ``init`` the lags are taken at their targets."""
        st, k, X = self.split(y), self.k, self.sp.mul_input_range
        d = st["d"]
        tg, val = {}, {}

        def node(name, target):
            tg[name] = target
            val[name] = target if (init or name not in st) else st[name]
            return val[name]

        sums = {}

        def summer(i, target):
            if "sum" not in st:
                return target
            tg.setdefault("sum", np.empty(5 * k))[i * k:(i + 1) * k] = target
            if init:
                return target
            return st["sum"][i * k:(i + 1) * k]

        PA = self.sat(self.MA * np.clip(d, -X, X)[None, :] + self.omA)
        mA = node("mA", PA.reshape(-1)).reshape(k, k)
        Md = summer(0, self.sat(np.sum(self.gsA * mA, axis=1) + self.o[0]) * self.hasMd)
        s = summer(1, self.sat(self.g2[:, 0] * d - self.g2[:, 1] * Md - self.g2[:, 2] * self.p_v + self.o[1]))
        q = node("q", s - np.clip(s, self.lo_v, self.hi_v)) if self.tau_q is not None else 0.0
        g = softclip(s + q, self.lo_v, self.hi_v, self.sp.lim_knee)
        e = summer(2, self.sat(self.g3[:, 0] * g - self.g3[:, 1] * d + self.o[2]))
        PB = self.sat(self.MB * np.clip(e, -X, X)[None, :] + self.omB)
        mB = node("mB", PB.reshape(-1)).reshape(k, k)
        MTe = summer(3, self.sat(np.sum(self.gsB * mB, axis=1) + self.o[3]) * self.hasMTe)
        r = summer(4, self.sat(self.g5[:, 0] * e + self.g5[:, 1] * MTe + self.o[4]))
        ri = node("ri", r) if self.tau_i is not None else r
        dv = ri + self.oI
        if np.isfinite(self.sp.int_dc_gain):
            dv = dv - d / self.sp.int_dc_gain
        dv = dv / self.lam_ratio
        sr = self.sp.slew_rate * self.sp.lam
        dv = np.clip(dv, -sr, sr)
        rail = self.sp.rail
        if np.isfinite(rail):
            dv = np.where(((d >= rail) & (dv > 0)) | ((d <= -rail) & (dv < 0)), 0.0, dv)
        rates = [dv]
        for name, _ in self.sizes[1:]:
            if name == "sum":
                t = self.tau_s.reshape(-1)
                rates.append(np.where(t > 0, (tg["sum"] - st["sum"]) / np.where(t > 0, t, 1.0), 0.0))
            else:
                tau = {"ri": self.tau_i, "q": self.tau_q, "mA": self.tau_m, "mB": self.tau_m}[name]
                rate = (tg[name] - st[name]) / tau
                if name in ("mA", "mB"):
                    rate = np.clip(rate, -self.sr_m, self.sr_m)
                rates.append(rate)
        return np.concatenate(rates), tg

    def initial(self):
        y = np.zeros(sum(n for _, n in self.sizes))
        for _ in range(2):  # the chain is feed-forward: targets from targets
            _, tg = self.evaluate(y, init=True)
            at = self.k
            for name, n in self.sizes[1:]:
                y[at:at + n] = tg[name]
                at += n
        return y

    def run(self, times):
        y0 = self.initial()
        sol = solve_ivp(lambda t, y: self.evaluate(y)[0], (0.0, times[-1]), y0, method="Radau", t_eval=times,
                        rtol=1e-10, atol=1e-12)
        assert sol.success, sol.message
        return sol.y[:self.k].T


def small_lvi(seed) -> LVI:
    """A random QP's LVI (n = 3, m = 2) with its weights scaled into ±1 (any LVI is a valid
    program of the board; this one fits every preset's multipliers)."""
    lvi = random_qp(np.random.default_rng(seed), 3, 2, inf_bounds=False).qp.to_lvi()
    c = float(np.max(np.abs(lvi.M)))
    return LVI(M=lvi.M / c, p=lvi.p / c, lo=lvi.lo, hi=lvi.hi, n=lvi.n)


AM = get_spec("analog-multiplier")
OFF = dict(gbw=np.inf, int_gbw=np.inf, mul_bandwidth=np.inf, mul_slew_rate=np.inf, lim_recovery=0.0,
           mul_bits=np.inf, mul_input_range=np.inf, mul_kind="mdac")
CASES = {
    "all": {},
    "mul-poles": dict(OFF, mul_bandwidth=AM.mul_bandwidth),
    "mul-slew": dict(OFF, mul_bandwidth=AM.mul_bandwidth, mul_slew_rate=AM.mul_slew_rate / 2000),
    "int-pole": dict(OFF, int_gbw=AM.int_gbw / 20),
    "recovery": dict(OFF, lim_recovery=2 * AM.lim_recovery),
    "bits": dict(OFF, mul_bits=6),
    "input-clip": dict(OFF, mul_input_range=0.05),
}
SLOW_LAGS = {"all", "mul-slew", "recovery"}


@pytest.mark.slow  # the reference's Radau run: 4-15 s a case
@pytest.mark.parametrize("case", list(CASES))
def test_kernel_follows_the_reference(gcc, case):
    """Each new effect alone on an otherwise ideal board, and all of them (the
    ``analog-multiplier`` preset), on a random LVI (k = 5), board seed 1: d at 1, 3, 6, 10 λ."""
    from pdnn_circuit.circuit.emulator import prepare
    from pdnn_circuit.native.kernel import CircuitKernel

    spec = AM.with_(name=case, **CASES[case])
    lvi = small_lvi(3)
    board = prepare(lvi, spec, seed=1)
    times = np.array([1.0, 3.0, 6.0, 10.0])
    want = Reference(board).run(times) / board.kappa
    ker = CircuitKernel(lvi, spec, seed=1, tol=1e-9)
    try:
        assert ker.kappa == board.kappa
        got, t = [], 0.0
        for ti in times:
            ker.step((ti - t) * spec.lam)
            t = ti
            got.append(ker.outputs().d)
    finally:
        ker.close()
    assert np.max(np.abs(np.array(got) - want)) <= (1e-5 if case in SLOW_LAGS else 1e-8)
