"""FMU hardening: large k with the default stack, and FMU states checked byte for byte.

Both run the FMU in a child process, so that a crash (SIGSEGV, SIGFPE, abort) is seen as a
failed test with the signal named, not as the end of the test run.

* An instance holds the k × k arrays (about 8 MiB at k = 300): nothing model-sized may be
  on the stack, so instantiating and stepping at k ≥ 300 must work with the default 8 MiB
  stack (the child's stack limit is set to 8 MiB whatever the parent's is).
* A serialized FMU state carries the FMU's instantiation token, its sizes and a 64-bit
  FNV-1a checksum of all its bytes: > 1000 random corruptions (bit flips, bytes, spans,
  truncation, extension, changed size fields), states of other FMUs of the same k, and
  forged states (a valid checksum over invalid sizes or indices) are all refused with an
  error status and a log line, and the good state restores and steps afterwards.
"""

from __future__ import annotations

import json
import resource
import signal
import subprocess
import sys
import time
import zipfile
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from pdnn_circuit import QP
from pdnn_circuit.loop.examples import example_problem
from helpers import require_tool

STACK = 8 * 1024 * 1024


def _limit_stack():
    """preexec_fn: the default 8 MiB stack, whatever the parent's limit (e.g. unlimited)."""
    hard = resource.getrlimit(resource.RLIMIT_STACK)[1]
    soft = STACK if hard == resource.RLIM_INFINITY else min(STACK, hard)
    resource.setrlimit(resource.RLIMIT_STACK, (soft, hard))


def _run_child(script: str, arg: dict, timeout: float):
    """Run ``script`` in a fresh interpreter with the 8 MiB stack; its last stdout line is JSON."""
    res = subprocess.run([sys.executable, "-c", script, json.dumps(arg)], capture_output=True, text=True,
                         timeout=timeout, preexec_fn=_limit_stack)
    if res.returncode < 0:
        pytest.fail(f"the FMU killed its host with {signal.Signals(-res.returncode).name}\n{res.stderr[-2000:]}")
    assert res.returncode == 0, res.stderr[-3000:]
    return json.loads(res.stdout.strip().splitlines()[-1])


# ------------------------------------------------------------------------- large k
_LARGE_CHILD = r"""
import json, shutil, sys
import numpy as np
from fmpy import extract, read_model_description

arg = json.loads(sys.argv[1])
out = {}
for key, path in arg["fmus"].items():
    md = read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    d = extract(path)
    k, n = arg["k"], arg["n"]
    runs = []
    for params in ({}, {"gbw": 1e9}):  # Dormand-Prince; with summer poles the ARK path (6k states)
        msgs = []
        if md.fmiVersion == "2.0":
            from fmpy.fmi2 import FMU2Slave
            s = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier,
                          instanceName="big")
            s.instantiate()
            s.setupExperiment(startTime=0.0)
            s.enterInitializationMode()
            for name, val in params.items():
                s.setReal([vr[name]], [val])
            s.exitInitializationMode()
            state = s.getFMUstate()
            blob = s.serializeFMUstate(state)
            s.freeFMUstate(state)
            s.setFMUstate(s.deSerializeFMUstate(blob))
            s.doStep(0.0, arg["t"])
            dd = np.array(s.getReal([vr[f"d[{i + 1}]"] for i in range(n)]))
            settled = bool(s.getBoolean([vr["settled"]])[0])
        else:
            from fmpy.fmi3 import FMU3Slave
            s = FMU3Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier,
                          instanceName="big")
            s.instantiate()
            s.enterInitializationMode(startTime=0.0)
            for name, val in params.items():
                s.setFloat64([vr[name]], [val])
            s.exitInitializationMode()
            state = s.getFMUState()
            blob = s.serializeFMUState(state)
            s.freeFMUState(state)
            s.setFMUState(s.deserializeFMUState(blob))
            s.doStep(0.0, arg["t"])
            dd = np.array(s.getFloat64([vr["d"]], nValues=k))[:n]
            settled = bool(s.getBoolean([vr["settled"]])[0])
        s.terminate()
        s.freeInstance()
        runs.append({"d": dd.tolist(), "settled": settled, "state_bytes": len(blob)})
    out[key] = runs
    shutil.rmtree(d, ignore_errors=True)
print(json.dumps(out))
"""


@pytest.mark.slow
def test_fmu_at_k_300_instantiates_and_steps_with_the_default_stack(tmp_path):
    """k = 300 (``export-fmu --N 25 --Nu 25`` has this k): the Instance is 8.6 MB."""
    require_tool("gcc")
    from pdnn_circuit.export.fmu import export_fmu
    from pdnn_circuit.circuit.spec import get_spec

    n, m = 100, 200  # k = n + m = 300
    rng = np.random.default_rng(7)
    w = rng.uniform(1.0, 2.0, n)
    E = np.vstack([np.eye(n), -np.eye(n)])  # u_i <= b_i (active), -u_i <= 1 (slack >= 1.2)
    b = np.concatenate([rng.uniform(0.2, 1.0, n), np.ones(n)])
    c = -3.0 * w  # unconstrained optimum u = 3, beyond every bound
    qp = QP(W=np.diag(w), c=c, E=E, b=b, lb=np.full(n, -2.0), ub=np.full(n, 2.0))
    u_star = b[:n]
    spec = get_spec("ideal").with_(scale=1.0)  # a fixed scale: no ideal pre-run to fit it

    def build(v):  # FMI 2 dense (as export-fmu --N 25 --Nu 25), FMI 3 sparse; both k x k arrays
        t0 = time.perf_counter()
        res = export_fmu(qp, tmp_path / f"k300_fmi{v}.fmu", fmi_version=v, circuit=spec, sparse=v == 3)
        assert res.k == 300
        return str(res.path), time.perf_counter() - t0

    with ThreadPoolExecutor(2) as pool:  # gcc is most of the cost: two at a time
        built = dict(zip((2, 3), pool.map(build, (2, 3))))
    fmus = {f"fmi{v}": path for v, (path, _) in built.items()}
    t0 = time.perf_counter()
    out = _run_child(_LARGE_CHILD, {"fmus": fmus, "k": 300, "n": n, "t": 2e-4}, timeout=300)
    t_run = time.perf_counter() - t0
    for key, runs in out.items():
        for run in runs:
            assert run["state_bytes"] > 11 * 8 * 300 ** 2  # the k x k arrays: megabytes, on the heap
            assert run["settled"], key
            assert np.max(np.abs(np.array(run["d"]) - u_star)) < 1e-4, key
    print(f"\nk = 300: export + compile FMI 2 (dense) {built[2][1]:.1f} s, FMI 3 (sparse) {built[3][1]:.1f} s "
          f"(in parallel); the child's runs {t_run:.1f} s")


# ------------------------------------------------------------------------ FMU state
_OFFSETS_C = r"""
#include <stdio.h>
#include "model.h"
#define H(f) printf("\"h." #f "\": %lu,\n", (unsigned long)offsetof(PdnnStateHeader, f))
#define S(f) printf("\"m." #f "\": %lu,\n", (unsigned long)(offsetof(PdnnModel, f) - offsetof(PdnnModel, k)))
int main(void)
{
    printf("{\n");
    H(version); H(fmi_version); H(fmi_state); H(token); H(k); H(n); H(nin); H(npar);
    H(model_size); H(state_size); H(n_doubles); H(n_ints);
    S(k); S(n); S(ns_max); S(par); S(inputs_changed); S(bw); S(ns);
    S(ibw); S(rec); S(mbw); S(mpp); S(lags); S(off_ri); S(off_q); S(off_ma); S(off_mb);
    S(started); S(settled); S(rate_n); S(rate_stride); S(steps);
    printf("\"header_bytes\": %lu, \"RATE_BUF\": %d}\n",
           (unsigned long)((sizeof(PdnnStateHeader) + sizeof(double) - 1) / sizeof(double) * sizeof(double)),
           PDNN_RATE_BUF);
    return 0;
}
"""


def _state_offsets(fmu_path, work):
    """Byte offsets of the state's header fields and of the model's scalars within their part,
    from the C compiler (the layout is model.h's; the child places the parts)."""
    src = work / "src"
    with zipfile.ZipFile(fmu_path) as zf:
        zf.extractall(src)
    (work / "offsets.c").write_text(_OFFSETS_C)
    exe = work / "offsets"
    subprocess.run(["gcc", "-std=c99", "-Wall", "-Werror", "-I", str(src / "sources"), "-o", str(exe),
                    str(work / "offsets.c")], check=True, capture_output=True, text=True)
    return json.loads(subprocess.run([str(exe)], check=True, capture_output=True, text=True).stdout)


_STATE_CHILD = r"""
import ctypes, glob, json, os, random, re, shutil, struct, sys
import numpy as np
from fmpy import extract, read_model_description

arg = json.loads(sys.argv[1])
off = arg["offsets"]
M64 = 2 ** 64 - 1


def fnv1a64(b):
    h = 14695981039346656037
    for x in b:
        h = ((h ^ x) * 1099511628211) & M64
    return h


def fnv_c(fmu_dir):  # the FMU's own pdnn_fnv1a64 (fast), checked once against fnv1a64 above
    lib = ctypes.CDLL(glob.glob(os.path.join(fmu_dir, "binaries", "*", "*.so"))[0])
    f = lib.pdnn_fnv1a64
    f.restype, f.argtypes = ctypes.c_uint64, [ctypes.c_char_p, ctypes.c_size_t]
    return lambda b: f(bytes(b), len(b))


class Inst:
    def __init__(self, path, name):
        self.md = md = read_model_description(path)
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.k = next(int(v.start) for v in md.modelVariables if v.name == "k")
        self.dir = extract(path)
        self.v3 = md.fmiVersion.startswith("3")
        self.msgs = []
        kw = dict(guid=md.guid, unzipDirectory=self.dir, modelIdentifier=md.coSimulation.modelIdentifier,
                  instanceName=name)
        if self.v3:
            from fmpy.fmi3 import FMU3Slave
            self.s = FMU3Slave(**kw)
            self.s.instantiate(logMessage=lambda env, st, cat, msg: self.msgs.append(msg.decode()))
            self.s.enterInitializationMode(startTime=0.0)
        else:
            from fmpy.fmi2 import FMU2Slave
            from pdnn_circuit.export.fmu.runner import fmi2_callbacks
            self._cb = cb = fmi2_callbacks(lambda env, inst, st, cat, msg: self.msgs.append(msg.decode()))
            self.s = FMU2Slave(**kw)
            self.s.instantiate(callbacks=cb)
            self.s.setupExperiment(startTime=0.0)
            self.s.enterInitializationMode()
        self.s.exitInitializationMode()
        self.t = 0.0

    def step(self, h):
        self.s.doStep(self.t, h)
        self.t += h

    def d(self):
        if self.v3:
            return np.array(self.s.getFloat64([self.vr["d"]], nValues=self.k))
        return np.array(self.s.getReal([self.vr[f"d[{i + 1}]"] for i in range(self.k)]))

    def save(self):
        st = self.s.getFMUState() if self.v3 else self.s.getFMUstate()
        blob = self.s.serializeFMUState(st) if self.v3 else self.s.serializeFMUstate(st)
        (self.s.freeFMUState if self.v3 else self.s.freeFMUstate)(st)
        return blob

    def restore(self, blob):
        # raises (fmpy's FMICallException) on an error status
        st = self.s.deserializeFMUState(blob) if self.v3 else self.s.deSerializeFMUstate(blob)
        (self.s.setFMUState if self.v3 else self.s.setFMUstate)(st)
        (self.s.freeFMUState if self.v3 else self.s.freeFMUstate)(st)

    def refused(self, blob):
        before = len(self.msgs)
        try:
            st = self.s.deserializeFMUState(blob) if self.v3 else self.s.deSerializeFMUstate(blob)
        except Exception as exc:
            if "failed with status 3" not in str(exc):
                raise
            new = self.msgs[before:]
            return bool(new) and all("deserializefmu" in m.lower() for m in new), (new[-1] if new else "")
        (self.s.freeFMUState if self.v3 else self.s.freeFMUstate)(st)
        return False, "accepted"


fmu = Inst(arg["fmu"], "main")
fresh = fmu.save()  # before the first step: nothing programmed yet
fmu.step(arg["t_save"])
t_saved = fmu.t
good = fmu.save()
fmu.step(arg["t_more"])
d_ref = fmu.d()


def check_good():
    fmu.restore(good)
    fmu.t = t_saved
    fmu.step(arg["t_more"])
    return bool(np.array_equal(fmu.d(), d_ref))


# the parts of a state: header, scalars (model_size bytes), doubles, ints (model.h)
HB, K = off["header_bytes"], fmu.k
KK = K * K
model_size, state_size, n_doubles = (struct.unpack_from("<Q", good, off[f])[0]
                                     for f in ("h.model_size", "h.state_size", "h.n_doubles"))
assert len(good) == state_size + 8, (len(good), state_size)
for key in [key for key in off if key.startswith("m.")]:
    off[key] += HB
off["m.M"] = HB + model_size  # the first saved double
off["m.nzA_ptr"] = off["m.M"] + 8 * n_doubles  # the first saved int
off["m.nzA_col"] = off["m.nzA_ptr"] + 4 * (K + 1)
off["m.nzB_ptr"] = off["m.nzA_col"] + 4 * KK
off["m.nzB_col"] = off["m.nzB_ptr"] + 4 * (K + 1)
off["state"] = state_size
rng = random.Random(arg["seed"])
n = len(good)
hdr = off["m.par"]  # the header's bytes
cases, failures, reasons = [], [], {}


def case(kind, blob):
    cases.append(kind)
    ok, why = fmu.refused(bytes(blob))
    if not ok:
        failures.append((kind, why))
    else:  # the refusal's reason, numbers and tokens elided
        key = re.sub(r"\{[^}]*\}|[-0-9]+", "#", why.split(": ", 1)[-1])[:44]
        reasons[key] = reasons.get(key, 0) + 1
    if len(cases) % 100 == 0 and not check_good():
        failures.append((kind, "the good state no longer restores the same run"))


for _ in range(500):  # one bit anywhere
    b = bytearray(good)
    i = rng.randrange(n)
    b[i] ^= 1 << rng.randrange(8)
    case("bit", b)
for _ in range(200):  # one byte, half of them in the header or the checksum
    b = bytearray(good)
    i = rng.randrange(n) if rng.random() < 0.5 else rng.choice([rng.randrange(hdr), n - 1 - rng.randrange(8)])
    b[i] = (b[i] + rng.randrange(1, 256)) % 256
    case("byte", b)
for _ in range(100):  # a span of random bytes
    b = bytearray(good)
    ln = rng.randrange(2, 64)
    i = rng.randrange(n - ln)
    old = b[i:i + ln]
    while b[i:i + ln] == old:
        b[i:i + ln] = bytes(rng.randrange(256) for _ in range(ln))
    case("span", b)
for _ in range(100):  # truncated
    case("truncated", good[:rng.randrange(n)])
for _ in range(50):  # extended
    case("extended", good + bytes(rng.randrange(256) for _ in range(rng.randrange(1, 64))))
sizes = ["h.k", "h.n", "h.nin", "h.npar", "h.model_size", "h.state_size", "h.n_doubles", "h.n_ints"]
for _ in range(60):  # a size field of the header changed (checksum left as it was)
    b = bytearray(good)
    o = off[rng.choice(sizes)]
    v = struct.unpack_from("<Q", b, o)[0]
    struct.pack_into("<Q", b, o, rng.choice([v + 1, v - 1, 2 * v, 0, rng.randrange(2 ** 64)]) & M64)
    case("size field", b)

# forged: the checksum recomputed over invalid contents (what no corruption can reach)
fnv = fnv_c(fmu.dir)
assert fnv(good[:-8]) == fnv1a64(good[:-8]) == struct.unpack("<Q", good[-8:])[0]
BUF = off["RATE_BUF"]
ns = struct.unpack_from("<i", good, off["m.ns"])[0]
bw, ibw, rec, mbw, mpp = (struct.unpack_from("<i", good, off[f])[0]
                          for f in ("m.bw", "m.ibw", "m.rec", "m.mbw", "m.mpp"))
nnz = struct.unpack_from("<i", good, off["m.nzA_ptr"] + 4 * K)[0]
# the layout of model.h: d, the summers (5k), ri (k), q (k), mA and mB (one per multiplier
# present each per product, k each as row sums), where present
assert 0 < nnz <= KK and (ns == K * (1 + 5 * bw + ibw + rec) + 2 * K * mbw if not mpp
                          else K * (1 + 5 * bw + ibw + rec) < ns <= K * (1 + 5 * bw + ibw + rec) + 2 * KK), \
    (ns, bw, ibw, rec, mbw, mpp, nnz)
off_ma = struct.unpack_from("<i", good, off["m.off_ma"])[0]
forged = [("h.fmi_state", "<i", v) for v in (-1, 5, 99)] + [("h.fmi_version", "<I", v) for v in (1, 5)]
forged += [("h.version", "<I", 2), ("h.k", "<Q", K + 1), ("h.model_size", "<Q", off["state"]),
           ("h.state_size", "<Q", off["state"] + 8), ("h.token", "B", 0), ("h.n", "<Q", 0)]
forged += [("m.ns", "<i", v) for v in (K if bw else 6 * K, ns + 1, ns - K, -1, 2 ** 31 - 1)]
forged += [("m.bw", "<i", v) for v in (1 - bw, 2)] + [("m.mbw", "<i", v) for v in (1 - mbw, 2)]
forged += [("m.ibw", "<i", 1 - ibw), ("m.rec", "<i", 1 - rec), ("m.lags", "<i", 2), ("m.mpp", "<i", 1 - mpp)]
forged += [("m.off_ma", "<i", v) for v in (off_ma + 1, -1, 2 ** 31 - 1)] + [("m.off_mb", "<i", off_ma)]
forged += [(f, "<i", v) for f in ("m.started", "m.settled", "m.inputs_changed") for v in (2, -1)]
forged += [("m.k", "<i", K + 1), ("m.k", "<i", -1), ("m.n", "<i", K + 1), ("m.ns_max", "<i", 2 ** 31 - 1)]
forged += [("h.n_doubles", "<Q", n_doubles + 1), ("h.n_ints", "<Q", 0)]
forged += [("m.rate_n", "<i", v) for v in (BUF + 1, -1, 2 ** 31 - 1)]
forged += [("m.rate_stride", "<i", v) for v in (0, -2, 3)]
forged += [("m.nzA_ptr", "<i", 1), ("m.nzB_ptr", "<i", -1), ("m.steps", "<q", -5)]
forged += [("m.nzA_ptr+K", "<i", v) for v in (KK + 1, -1, nnz + K * K)]
forged += [("m.nzA_col", "<i", v) for v in (K, -1, 2 ** 31 - 1)] + [("m.nzB_col", "<i", K)]
forged += [("m.par", "<d", float("nan")), ("m.M", "<d", float("nan")), ("m.M", "<d", float("inf"))]
forged += [("m.M", "<d", 2.0)]  # beyond the typical multipliers' range (mul_range = 1)
for field, fmt, v in forged:
    b = bytearray(good[:-8])
    o = off[field.replace("+K", "")] + (4 * K if field.endswith("+K") else 0)
    struct.pack_into(fmt, b, o, v)
    assert bytes(b) != good[:-8], field
    case("forged " + field, b + struct.pack("<Q", fnv(b)))

# states of other FMUs of the same k: other board, other problem; and the other FMI version
foreign = {}
for name, path in arg["others"].items():
    other = Inst(path, name)
    assert other.k == fmu.k
    other.step(arg["t_save"])
    blob = other.save()
    foreign[name] = len(blob) == n
    case("foreign " + name, blob)
    ok, _ = other.refused(good)  # and ours is not theirs
    if not ok:
        failures.append(("ours into " + name, "accepted"))
    other.s.freeInstance()
    shutil.rmtree(other.dir, ignore_errors=True)

restores = check_good()
fmu.restore(fresh)  # the state before the first step restores too, and runs the same transient
fmu.t = 0.0
fmu.step(arg["t_save"])
fmu.step(arg["t_more"])
restores = restores and bool(np.array_equal(fmu.d(), d_ref))
fmu.s.terminate()
fmu.s.freeInstance()
shutil.rmtree(fmu.dir, ignore_errors=True)
print(json.dumps({"cases": len(cases), "failures": failures[:20], "n_failures": len(failures),
                  "restores": restores, "reasons": reasons, "foreign_same_size": foreign, "bytes": n}))
"""


@pytest.fixture(scope="module")
def state_fmus(tmp_path_factory):
    """The paper QP (k = 30) on the typical board (summer poles: 6k states): FMI 2 and 3,
    and FMUs of the same k that are not them: FMI 2 of another board, FMI 3 of another
    problem (built two at a time: gcc is most of the cost)."""
    require_tool("gcc")
    from pdnn_circuit.export.fmu import export_fmu

    d = tmp_path_factory.mktemp("fmu_state")
    qp = example_problem("paper-circle")
    other_qp = QP(W=qp.W, c=-qp.c, E=qp.E, b=qp.b, lb=qp.lb, ub=qp.ub)
    jobs = {2: (qp, 2, 0), 3: (qp, 3, 0), "other board": (qp, 2, 1), "other problem": (other_qp, 3, 0)}
    with ThreadPoolExecutor(2) as pool:
        futs = {key: pool.submit(export_fmu, q, d / f"{str(key).replace(' ', '_')}.fmu", fmi_version=v,
                                 circuit="typical", seed=seed) for key, (q, v, seed) in jobs.items()}
        out = {key: f.result() for key, f in futs.items()}
    out["offsets"] = _state_offsets(out[2].path, d / "offsets")
    return out


@pytest.mark.slow
@pytest.mark.parametrize("version", [2, 3])
def test_corrupted_or_foreign_states_are_refused(state_fmus, version):
    other_version = 5 - version
    same = "other board" if version == 2 else "other problem"  # same k, same FMI version
    others = {same: state_fmus[same].path, f"FMI {other_version}": state_fmus[other_version].path}
    arg = {"fmu": str(state_fmus[version].path), "others": {k: str(v) for k, v in others.items()},
           "offsets": state_fmus["offsets"], "t_save": 1e-5, "t_more": 3e-5, "seed": 1000 + version}
    out = _run_child(_STATE_CHILD, arg, timeout=120)
    assert out["cases"] >= 1000
    assert out["n_failures"] == 0, out["failures"]
    assert out["restores"], "the good state did not restore the same run after the corruptions"
    # the other board's or problem's state has exactly our size: only the token tells it apart
    assert out["foreign_same_size"][same]
