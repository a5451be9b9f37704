"""Convex quadratic programs, validated on construction, and their LVI (SPEC §4).

The problem form is the paper's (26)-(28), with optional equalities:

    min ½ uᵀ W u + cᵀ u   s.t.  E u ≤ b,  Aeq u = beq,  lb ≤ u ≤ ub.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field

import numpy as np

from pdnn_circuit.core.lvi import LVI

__all__ = ["QP", "load_qp", "Feasibility"]

_SYM_RTOL = 1e-9
_PSD_RTOL = 1e-9

FEAS_TOL = 1e-7
"""Infeasibility gap of the elastic phase-1 LP (equilibrated rows), relative to
``1 + ‖b̃‖∞``: well above HiGHS's primal feasibility tolerance (1e-7 absolute on the
equilibrated rows is the solver's own resolution), so a violation it reports above
this is not rounding."""


def _equilibrate_rows(A: np.ndarray, rhs: np.ndarray):
    """Rows of ``A u ≤ rhs`` (or ``= rhs``) divided by their largest |coefficient|
    (rows of zeros keep scale 1); the same feasible set, rows of unit ∞-norm."""
    if A.shape[0] == 0:
        return A, rhs
    s = np.max(np.abs(A), axis=1)
    s = np.where(s > 0, s, 1.0)
    return A / s[:, None], rhs / s


def _real_array(name, value) -> np.ndarray:
    """``value`` as a float array; complex, boolean-object or non-numeric input is refused
    (``np.array(z, dtype=float)`` would silently drop imaginary parts)."""
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: not a numeric array") from None
    if np.iscomplexobj(raw):
        raise ValueError(f"{name}: complex entries are not allowed (the QP is real)")
    if raw.dtype == object and any(isinstance(x, complex) for x in raw.reshape(-1)):
        raise ValueError(f"{name}: complex entries are not allowed (the QP is real)")
    try:
        return np.array(raw, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: not a numeric array") from None


def _matrix(name, value, rows=None, cols=None):
    a = _real_array(name, value)
    if a.ndim == 1 and cols is not None and rows is None and a.size == cols:
        a = a.reshape(1, cols)  # a single constraint row
    if a.ndim != 2:
        raise ValueError(f"{name}: expected a 2-D matrix, got shape {a.shape}")
    if rows is not None and a.shape[0] != rows:
        raise ValueError(f"{name}: expected {rows} rows, got shape {a.shape}")
    if cols is not None and a.shape[1] != cols:
        raise ValueError(f"{name}: expected {cols} columns, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name}: contains NaN or infinite entries")
    return a


def _vector(name, value, size, *, allow_inf=None):
    v = _real_array(name, value)
    if v.ndim == 0 and size > 0:
        v = np.full(size, float(v))
    v = v.reshape(-1) if v.ndim == 2 and 1 in v.shape else v
    if v.ndim != 1 or v.shape[0] != size:
        raise ValueError(f"{name}: expected a vector of length {size}, got shape {np.shape(value)}")
    if np.any(np.isnan(v)):
        raise ValueError(f"{name}: contains NaN")
    if allow_inf is None and not np.all(np.isfinite(v)):
        raise ValueError(f"{name}: contains infinite entries")
    if allow_inf == "+" and np.any(v == -np.inf):
        raise ValueError(f"{name}: contains -inf (an upper bound may only be +inf)")
    if allow_inf == "-" and np.any(v == np.inf):
        raise ValueError(f"{name}: contains +inf (a lower bound may only be -inf)")
    return v


@dataclass(frozen=True)
class Feasibility:
    """Outcome of the digital pre-check of a QP (phase-1 and recession LPs).

    Attributes
    ----------
    status : str
        ``"feasible"``, ``"infeasible"`` (no point satisfies the constraints),
        ``"unbounded"`` (feasible, but the objective is unbounded below) or
        ``"undecided"`` (the LPs could not tell; the circuit is run and decides).
    message : str
        Human-readable explanation.
    """

    status: str
    message: str


@dataclass(frozen=True, eq=False)
class QP:
    """Convex QP ``min ½uᵀWu + cᵀu s.t. Eu ≤ b, Aeq u = beq, lb ≤ u ≤ ub``.

    Parameters
    ----------
    W : array_like, shape (n, n)
        Symmetric positive semidefinite Hessian (paper eq. (26): ``W = 2(GᵀQG + R)``).
    c : array_like, shape (n,)
        Linear cost.
    E : array_like, shape (m, n), optional
        Inequality matrix; requires ``b``.
    b : array_like, shape (m,), optional
        Inequality right-hand side (finite).
    lb, ub : array_like, shape (n,), optional
        Bounds; ``-inf``/``+inf`` (the default) where absent.
    Aeq : array_like, shape (p, n), optional
        Equality matrix; requires ``beq``. Its multipliers are free (unbounded) in the LVI.
    beq : array_like, shape (p,), optional
        Equality right-hand side.
    constant : float, default 0
        Constant term of the objective (as the Maros–Mészáros files carry it): added by
        :meth:`objective`, irrelevant to the minimiser and to the circuit.

    Raises
    ------
    ValueError
        Naming the offending argument: wrong shapes, NaN/inf entries, ``E`` without
        ``b``, ``W`` not symmetric (beyond a relative 1e-9) or not PSD, ``lb > ub``.

    Examples
    --------
    >>> qp = QP([[2.0]], [-2.0], lb=[-0.5], ub=[0.5])
    >>> qp.objective([0.5])
    -0.75
    """

    W: np.ndarray
    c: np.ndarray
    E: np.ndarray | None = None
    b: np.ndarray | None = None
    lb: np.ndarray | None = None
    ub: np.ndarray | None = None
    Aeq: np.ndarray | None = None
    beq: np.ndarray | None = None
    constant: float = 0.0
    _lvi: list = field(default_factory=list, repr=False, compare=False)

    def __post_init__(self):
        W = _matrix("W", self.W)
        n = W.shape[0]
        if W.shape[1] != n:
            raise ValueError(f"W: must be square, got shape {W.shape}")
        if n == 0:
            raise ValueError("W: the problem has no variables")
        c = _vector("c", self.c, n)
        E, b = self._pair("E", self.E, "b", self.b, n)
        Aeq, beq = self._pair("Aeq", self.Aeq, "beq", self.beq, n)
        from pdnn_circuit.core import limits

        k = n + E.shape[0] + Aeq.shape[0]
        limits.check("MAX_K", k, f"QP with n = {n}, m = {E.shape[0]}, meq = {Aeq.shape[0]}: k = {k} neurons")
        scale = max(1.0, float(np.max(np.abs(W))))
        asym = float(np.max(np.abs(W - W.T)))
        if asym > _SYM_RTOL * scale:
            raise ValueError(f"W: not symmetric (max |W - Wᵀ| = {asym:.3g})")
        W = 0.5 * (W + W.T)
        lam_min = float(np.linalg.eigvalsh(W)[0])
        if lam_min < -_PSD_RTOL * scale:
            raise ValueError(f"W: not positive semidefinite (smallest eigenvalue {lam_min:.3g})")
        lb = np.full(n, -np.inf) if self.lb is None else _vector("lb", self.lb, n, allow_inf="-")
        ub = np.full(n, np.inf) if self.ub is None else _vector("ub", self.ub, n, allow_inf="+")
        bad = np.flatnonzero(lb > ub)
        if bad.size:
            i = int(bad[0])
            raise ValueError(f"lb: lb[{i}] = {lb[i]:g} exceeds ub[{i}] = {ub[i]:g}")
        const = _real_array("constant", self.constant)
        if const.size != 1 or not np.isfinite(const).all():
            raise ValueError(f"constant: expected one finite number, got {self.constant!r}")
        object.__setattr__(self, "constant", float(const.reshape(-1)[0]))
        for name, val in (("W", W), ("c", c), ("E", E), ("b", b), ("lb", lb), ("ub", ub),
                          ("Aeq", Aeq), ("beq", beq)):
            val.setflags(write=False)
            object.__setattr__(self, name, val)

    # ------------------------------------------------------- other conventions
    @classmethod
    def from_qpsolvers(cls, P, q, G=None, h=None, A=None, b=None, lb=None, ub=None) -> "QP":
        """The QP in the convention of `qpsolvers <https://qpsolvers.github.io/qpsolvers/>`_:

            min ½xᵀPx + qᵀx   s.t.  Gx ≤ h,  Ax = b,  lb ≤ x ≤ ub.

        Parameters
        ----------
        P : array_like or scipy.sparse matrix, shape (n, n) — symmetric PSD Hessian
        q : array_like, shape (n,) — linear cost
        G, h : optional — inequalities ``Gx ≤ h`` (a 1-D ``G`` is one row)
        A, b : optional — equalities ``Ax = b``
        lb, ub : optional — bounds (``±inf`` where absent)

        Sparse matrices (anything with ``toarray()``) are accepted and densified: the circuit
        has one multiplier per matrix entry. Errors name the qpsolvers argument (``P``, ``h``,
        …). Note that this ``b`` is the *equality* right-hand side (the QP's ``beq``).

        Examples
        --------
        >>> qp = QP.from_qpsolvers(P=[[2.0]], q=[-2.0], G=[[1.0]], h=[0.5])
        >>> qp.E.tolist(), qp.b.tolist()
        ([[1.0]], [0.5])
        """
        names = {"W": "P", "c": "q", "E": "G", "b": "h", "Aeq": "A", "beq": "b"}
        return _renamed(names, lambda: cls(W=_dense("P", P), c=_dense("q", q), E=_dense("G", G),
                                           b=_dense("h", h), Aeq=_dense("A", A), beq=_dense("b", b),
                                           lb=_dense("lb", lb), ub=_dense("ub", ub)))

    @classmethod
    def from_osqp(cls, P, q, A=None, l=None, u=None) -> "QP":  # noqa: E741 (OSQP's name)
        """The QP in the convention of `OSQP <https://osqp.org>`_:

            min ½xᵀPx + qᵀx   s.t.  l ≤ Ax ≤ u.

        Rows with ``l_i = u_i`` become equalities (``Aeq``); every other row gives ``E``
        rows for its finite sides (``A_i x ≤ u_i`` and ``−A_i x ≤ −l_i``); a row with both
        sides infinite (``±inf``, or OSQP's ``±1e30`` and beyond) is dropped. As OSQP does,
        only the upper triangle of ``P`` is read (a full symmetric ``P`` gives the same
        problem). Sparse matrices are accepted and densified.

        Examples
        --------
        >>> qp = QP.from_osqp(P=[[2.0, 0.0], [0.0, 2.0]], q=[0.0, 0.0], A=[[1.0, 1.0], [1.0, 0.0]],
        ...                   l=[1.0, -float("inf")], u=[1.0, 0.25])
        >>> qp.meq, qp.m, qp.E.tolist(), qp.b.tolist()
        (1, 1, [[1.0, 0.0]], [0.25])
        """
        P = _dense("P", P)
        Pm = _matrix("P", P)
        if Pm.shape[0] != Pm.shape[1]:
            raise ValueError(f"P: must be square, got shape {Pm.shape}")
        W = np.triu(Pm) + np.triu(Pm, 1).T
        n = W.shape[0]
        if A is None:
            if l is not None or u is not None:
                raise ValueError("A: l or u given without A")
            return _renamed({"W": "P", "c": "q"}, lambda: cls(W=W, c=_dense("q", q)))
        A = _matrix("A", _dense("A", A), cols=n)
        r = A.shape[0]
        lo = np.full(r, -np.inf) if l is None else _vector("l", _dense("l", l), r, allow_inf="-")
        hi = np.full(r, np.inf) if u is None else _vector("u", _dense("u", u), r, allow_inf="+")
        lo = np.where(lo <= -_OSQP_INF, -np.inf, lo)
        hi = np.where(hi >= _OSQP_INF, np.inf, hi)
        bad = np.flatnonzero(lo > hi)
        if bad.size:
            i = int(bad[0])
            raise ValueError(f"l: l[{i}] = {lo[i]:g} exceeds u[{i}] = {hi[i]:g}")
        eq = lo == hi
        up = ~eq & np.isfinite(hi)
        down = ~eq & np.isfinite(lo)
        E = np.vstack([A[up], -A[down]])
        bb = np.concatenate([hi[up], -lo[down]])
        kw = {"E": E, "b": bb} if E.shape[0] else {}
        if eq.any():
            kw.update(Aeq=A[eq], beq=hi[eq])
        return _renamed({"W": "P", "c": "q"}, lambda: cls(W=W, c=_dense("q", q), **kw))

    @staticmethod
    def _pair(mname, M, vname, v, n):
        if M is None and v is None:
            return np.zeros((0, n)), np.zeros(0)
        if M is None:
            raise ValueError(f"{vname}: given without {mname}")
        if v is None:
            raise ValueError(f"{mname}: given without {vname}")
        M = _matrix(mname, M, cols=n)
        return M, _vector(vname, v, M.shape[0])

    # ------------------------------------------------------------------ sizes
    @property
    def n(self) -> int:
        """Number of primal variables."""
        return int(self.W.shape[0])

    @property
    def m(self) -> int:
        """Number of inequality rows of ``E``."""
        return int(self.E.shape[0])

    @property
    def meq(self) -> int:
        """Number of equality rows of ``Aeq``."""
        return int(self.Aeq.shape[0])

    # ---------------------------------------------------------------- methods
    def objective(self, u) -> float:
        """``½uᵀWu + cᵀu + constant``."""
        u = np.asarray(u, dtype=float)
        return float(0.5 * u @ self.W @ u + self.c @ u + self.constant)

    def violation(self, u) -> float:
        """Largest constraint violation of ``u`` (0 when feasible), in problem units."""
        u = np.asarray(u, dtype=float)
        v = [np.maximum(self.lb - u, 0.0), np.maximum(u - self.ub, 0.0)]
        if self.m:
            v.append(np.maximum(self.E @ u - self.b, 0.0))
        if self.meq:
            v.append(np.abs(self.Aeq @ u - self.beq))
        return float(max(np.max(x) if x.size else 0.0 for x in v))

    def to_lvi(self) -> LVI:
        """The LVI ``(M, p, d⁻, d⁺)`` of eqs. (29)-(30).

        ``d = [u; y; ν]`` with ``y ≥ 0`` the multipliers of ``Eu ≤ b`` and ``ν`` (free)
        those of ``Aeq u = beq``::

            M = [[W, Eᵀ, Aeqᵀ], [−E, 0, 0], [−Aeq, 0, 0]],  p = [c; b; beq]
            d⁻ = [lb; 0; −∞],  d⁺ = [ub; +∞; +∞]
        """
        if self._lvi:
            return self._lvi[0]
        n, m, me = self.n, self.m, self.meq
        A = np.vstack([self.E, self.Aeq])
        k = n + m + me
        M = np.zeros((k, k))
        M[:n, :n] = self.W
        M[:n, n:] = A.T
        M[n:, :n] = -A
        p = np.concatenate([self.c, self.b, self.beq])
        lo = np.concatenate([self.lb, np.zeros(m), np.full(me, -np.inf)])
        hi = np.concatenate([self.ub, np.full(m + me, np.inf)])
        for a in (M, p, lo, hi):
            a.setflags(write=False)
        lvi = LVI(M=M, p=p, lo=lo, hi=hi, n=n)
        self._lvi.append(lvi)
        return lvi

    def check_feasibility(self) -> Feasibility:
        """Digital pre-check: is there a feasible point, and is the objective bounded?

        Two small LPs with scipy's HiGHS, on the problem with every constraint row
        equilibrated (divided by its largest coefficient, so that rows of any magnitude,
        1e-300 to 1e300, are judged alike):

        * an **elastic phase-1 LP** ``min t`` s.t. ``Ẽu − b̃ ≤ t``, ``|Ãeq u − b̃eq| ≤ t``,
          ``lb ≤ u ≤ ub``, ``t ≥ 0``, which always has a solution; the problem is called
          infeasible only when ``t* > FEAS_TOL·(1 + ‖b̃‖∞)`` (a clear gap, in the
          equilibrated rows' units). A smaller positive ``t*``, or an LP that HiGHS cannot
          solve, is **undecided** (status ``"undecided"``): the circuit is run and decides.
        * a **recession LP** ``min cᵀr`` over directions ``r`` with ``Wr = 0`` in the
          recession cone of the feasible set (a feasible convex QP is unbounded below iff
          such an ``r`` has ``cᵀr < 0``).

        The circuit itself cannot settle on infeasible or unbounded problems (its LVI has
        no solution); the check turns a hopeless transient into a clear status.
        """
        from scipy.optimize import linprog

        n = self.n
        bounds = [(None if not np.isfinite(lo) else lo, None if not np.isfinite(hi) else hi)
                  for lo, hi in zip(self.lb, self.ub)]
        E, b = _equilibrate_rows(self.E, self.b)
        Aeq, beq = _equilibrate_rows(self.Aeq, self.beq)
        if self.m or self.meq:
            # variables [u; t]: minimise t
            rows = [np.hstack([E, -np.ones((self.m, 1))]),
                    np.hstack([Aeq, -np.ones((self.meq, 1))]),
                    np.hstack([-Aeq, -np.ones((self.meq, 1))])]
            rhs = [b, beq, -beq]
            cost = np.zeros(n + 1)
            cost[-1] = 1.0
            res = linprog(cost, A_ub=np.vstack(rows), b_ub=np.concatenate(rhs),
                          bounds=bounds + [(0.0, None)], method="highs")
            if res.status != 0 or not np.isfinite(res.fun):
                return Feasibility("undecided", f"phase-1 LP inconclusive ({res.message.strip()}); "
                                                "the circuit decides")
            gap = FEAS_TOL * (1.0 + max(float(np.max(np.abs(np.concatenate([b, beq])))), 0.0))
            if res.fun > gap:
                return Feasibility("infeasible", f"no point satisfies the constraints (phase-1 LP: the "
                                                 f"least violation of the equilibrated rows is {res.fun:.3g})")
            if res.fun > 0.0:
                return Feasibility("undecided", f"phase-1 LP: the least violation {res.fun:.3g} of the "
                                                "equilibrated rows is too small to call the problem "
                                                "infeasible; the circuit decides")
        # Recession directions r = Z z with W r = 0.
        w, V = np.linalg.eigh(self.W)
        tol = 1e-9 * max(1.0, float(np.max(np.abs(w))))
        Z = V[:, w <= tol]
        if Z.shape[1] == 0:
            return Feasibility("feasible", "feasible; W positive definite, so bounded")
        rows, rhs = [], []
        if self.m:
            rows.append(E @ Z)
        fin_lo, fin_hi = np.isfinite(self.lb), np.isfinite(self.ub)
        if fin_lo.any():
            rows.append(-Z[fin_lo])
        if fin_hi.any():
            rows.append(Z[fin_hi])
        A_ub = np.vstack(rows) if rows else None
        b_ub = np.zeros(A_ub.shape[0]) if rows else None
        A_eq = Aeq @ Z if self.meq else None
        b_eq = np.zeros(self.meq) if self.meq else None
        cz = Z.T @ self.c
        cn = float(np.max(np.abs(cz))) if cz.size else 0.0
        if cn == 0.0:
            return Feasibility("feasible", "feasible and bounded (no descent along zero curvature)")
        rec = linprog(cz / cn, A_ub=A_ub, b_ub=b_ub, A_eq=A_eq, b_eq=b_eq,
                      bounds=[(-1, 1)] * Z.shape[1], method="highs")
        if rec.status != 0:
            return Feasibility("undecided", f"recession LP inconclusive ({rec.message.strip()}); "
                                            "the circuit decides")
        if rec.fun < -1e-9:
            return Feasibility("unbounded", "feasible, but the objective decreases without bound "
                                            "along a direction of zero curvature")
        return Feasibility("feasible", "feasible and bounded")

    def to_npz(self, path) -> None:
        """Write ``W, c, E, b, lb, ub`` (and ``Aeq, beq`` when present) to an ``.npz``
        (atomically; ``.npz`` is appended to a name without it, as :func:`numpy.savez` does)."""
        from pdnn_circuit.core.atomic import atomic_write

        path = os.fspath(path)
        if not path.endswith(".npz"):
            path += ".npz"
        arrays = {"W": self.W, "c": self.c, "lb": self.lb, "ub": self.ub}
        if self.m:
            arrays.update(E=self.E, b=self.b)
        if self.meq:
            arrays.update(Aeq=self.Aeq, beq=self.beq)
        if self.constant:
            arrays.update(constant=np.float64(self.constant))
        with atomic_write(path, "wb") as fh:
            np.savez(fh, **arrays)


_OSQP_INF = 1e30
"""OSQP's infinity: a bound at or beyond it is absent."""


def _dense(name, value):
    """``value`` as a dense array (a scipy.sparse matrix is densified after a size check)."""
    if value is None or not hasattr(value, "toarray"):
        return value
    from pdnn_circuit.core import limits

    shape = tuple(int(x) for x in getattr(value, "shape", ()))
    if len(shape) == 2:
        limits.check("MAX_K", max(shape), f"{name}: a sparse matrix of shape {shape}")
    return value.toarray()


def _renamed(names: dict, build):
    """Run ``build()``; a ``ValueError`` naming one of our arguments is re-raised naming the
    caller's (``names``: ours -> theirs), so that errors speak the convention used."""
    try:
        return build()
    except ValueError as exc:
        msg = str(exc)
        head, sep, rest = msg.partition(":")
        base = head.split("[", 1)[0]
        if sep and base in names:
            import re

            rest = re.sub(r"given without (\w+)", lambda mt: f"given without {names.get(mt[1], mt[1])}", rest)
            if base == "W":
                rest = rest.replace("W - Wᵀ", f"{names['W']} - {names['W']}ᵀ")
            raise ValueError(names[base] + head[len(base):] + sep + rest) from None
        raise


_NPZ_KEYS = ("W", "c", "E", "b", "lb", "ub", "Aeq", "beq", "constant")
_QPSOLVERS_KEYS = ("P", "q", "G", "h", "A", "b", "lb", "ub")
_OSQP_KEYS = ("P", "q", "A", "l", "u")


def _check_npz_sizes(path: str) -> None:
    """Refuse an ``.npz`` whose arrays would exceed the work limit ``MAX_K`` — read from
    the arrays' headers, before any is loaded (a small compressed file can hold a huge
    matrix)."""
    import zipfile

    from pdnn_circuit.core import limits

    try:
        zf = zipfile.ZipFile(path)
    except (zipfile.BadZipFile, OSError):
        return  # not a zip: np.load says what it is
    shapes = {}
    with zf:
        for key in dict.fromkeys(_NPZ_KEYS + _QPSOLVERS_KEYS + _OSQP_KEYS):
            name = key + ".npy"
            if name not in zf.namelist():
                continue
            try:
                with zf.open(name) as fh:
                    version = np.lib.format.read_magic(fh)
                    read = (np.lib.format.read_array_header_1_0 if version == (1, 0)
                            else np.lib.format.read_array_header_2_0)
                    shape, _, _ = read(fh, max_header_size=100_000)
            except (ValueError, OSError, EOFError, zipfile.BadZipFile):
                continue  # unreadable header: np.load reports it
            shapes[key] = tuple(int(x) for x in shape)
    kmax = limits.get("MAX_K")
    for key, shape in shapes.items():
        size = int(np.prod(shape, dtype=object)) if shape else 1
        if size > kmax * kmax:
            limits.check("MAX_K", max(shape) if shape else 1, f"{path}: {key} of shape {shape}")
    def rows(*keys):
        return next((shapes[key][0] for key in keys if shapes.get(key)), 0)

    n, m, p = rows("W", "P"), rows("E", "G"), rows("Aeq", "A")
    limits.check("MAX_K", n + m + p, f"{path}: n = {n}, m = {m}, meq = {p}: k = {n + m + p} neurons")


def load_qp(path) -> QP:
    """Read a :class:`QP` from an ``.npz`` file, in one of three key conventions:

    * this package's (:meth:`QP.to_npz`): ``W, c`` and optionally ``E, b`` (``E u ≤ b``),
      ``lb, ub`` (missing bounds are ±inf), ``Aeq, beq`` and ``constant`` (the objective's
      constant term);
    * qpsolvers' (:meth:`QP.from_qpsolvers`): ``P, q`` and optionally ``G, h`` (``Gx ≤ h``),
      ``A, b`` (``Ax = b``), ``lb, ub``;
    * OSQP's (:meth:`QP.from_osqp`): ``P, q, A, l, u`` (``l ≤ Ax ≤ u``).

    A file with ``W`` is read in the first convention; one with ``P`` and ``l`` or ``u`` in
    OSQP's, any other with ``P`` in qpsolvers'. Other keys are ignored.

    Raises
    ------
    ValueError
        If the file is missing, is not an ``.npz`` archive, lacks ``W, c`` (or ``P, q``),
        mixes the conventions (``W`` with ``P``), or holds an invalid problem (the message
        names the key).
    """
    path = os.fspath(path)
    if not os.path.isfile(path):
        raise ValueError(f"{path}: no such file")
    _check_npz_sizes(path)
    keys = set(_NPZ_KEYS) | set(_QPSOLVERS_KEYS) | set(_OSQP_KEYS)
    try:
        with np.load(path, allow_pickle=False) as z:
            if not hasattr(z, "files"):
                raise ValueError(f"{path}: not an .npz archive")
            data = {key: z[key] for key in keys if key in z.files}
    except ValueError as exc:
        if str(exc).startswith(path):
            raise
        raise ValueError(f"{path}: not an .npz archive ({exc})") from None
    except (OSError, EOFError) as exc:
        raise ValueError(f"{path}: not an .npz archive ({exc})") from None
    except Exception as exc:  # zipfile.BadZipFile and friends
        raise ValueError(f"{path}: not a readable .npz archive ({exc})") from None
    if "W" in data and "P" in data:
        raise ValueError(f"P: {path} holds both W (this package's keys) and P (qpsolvers' or OSQP's); keep one")
    if "P" in data:
        if "q" not in data:
            raise ValueError(f"q: missing from {path} (P is there: qpsolvers' or OSQP's keys)")
        if "l" in data or "u" in data:
            return QP.from_osqp(**{k: data[k] for k in _OSQP_KEYS if k in data})
        return QP.from_qpsolvers(**{k: data[k] for k in _QPSOLVERS_KEYS if k in data})
    for key in ("W", "c"):
        if key not in data:
            raise ValueError(f"{key}: missing from {path} (or P, q in qpsolvers' or OSQP's keys)")
    return QP(**{k: data[k] for k in _NPZ_KEYS if k in data})
