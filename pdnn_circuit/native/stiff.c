/* PDNN circuit core: the stiff integrator, see stiff.h.  The tableau (PDNN_ROS_GAMMA,
 * PDNN_ROS_A, PDNN_ROS_C, PDNN_ROS_M, PDNN_ROS_E) is pdnn_circuit.core.ode's, rendered into
 * pdnn_constants.h; the finite-difference increment, the rank-update limit, the LU's
 * blocking and the size limit too. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PDNN_STIFF_TABLES /* pdnn_constants.h: the RODAS4 tables too */
#include "stiff.h"

struct PdnnStiff {
    int n, k;
    int jac_ok;      /* J is the Jacobian at the present m->y, or of its linear region (pwl) */
    int moved;       /* m->y moved since the last step */
    int here;        /* J was computed at the present m->y */
    int pwl;         /* J's state is in a linear region, named in sig (regions) */
    long njac;       /* Jacobians by finite differences of every state */
    long nupd;       /* Jacobians by a rank update (limiters switched) */
    long rank;       /* the rank added by updates since the last full Jacobian */
    size_t nsig;     /* bytes of a region's name */
    unsigned char *sig, *sig_y; /* the regions of J's state and of the present state */
    unsigned char *sig_t;       /* the region of a finite difference's perturbed state */
    double lu_h;     /* the step size of the factorisation in LU (0: none) */
    long nfact;      /* factorisations */
    double *J;       /* n x n column-major, J[j n + i] = d f_i / d y_j */
    double *S;       /* k x n row-major, S[i n + j] = d s_i / d y_j: the limiters' inputs (s nets) */
    double *s0;      /* k: the limiters' inputs at the state of a finite-difference Jacobian */
    double *LU;      /* the LU factors of I/(h gamma) - J, column-major, unit lower part */
    double *U;       /* their upper part again, packed by rows (n (n + 1) / 2) */
    int *piv;        /* LAPACK-style interchanges: row c was swapped with row piv[c] >= c at step c */
    double *K;       /* PDNN_ROS_STAGES stages of n */
    double *Y, *F, *b;
    double *P, *E;   /* n x PDNN_STIFF_UPDATE_RANK: a rank update's increments and rate differences */
    double *G;       /* PDNN_STIFF_UPDATE_RANK^2: their limiter-input increments */
    int *sw;         /* PDNN_STIFF_UPDATE_RANK: the limiters that switched */
};

int pdnn_stiff_fits(const PdnnModel *m) { return !m->mpp && m->ns <= PDNN_STIFF_MAX_STATES; }

PdnnStiff *pdnn_stiff_new(int n, int k)
{
    PdnnStiff *w = (PdnnStiff *)calloc(1, sizeof(PdnnStiff));
    const size_t nn = (size_t)n * (size_t)n, R = PDNN_STIFF_UPDATE_RANK;
    if (!w) return NULL;
    w->n = n;
    w->k = k;
    w->J = (double *)malloc(sizeof(double) * nn);
    w->S = (double *)malloc(sizeof(double) * (size_t)k * (size_t)n);
    w->s0 = (double *)malloc(sizeof(double) * (size_t)k);
    w->LU = (double *)malloc(sizeof(double) * nn);
    w->U = (double *)malloc(sizeof(double) * (nn + (size_t)n) / 2);
    w->piv = (int *)malloc(sizeof(int) * (size_t)n);
    w->K = (double *)malloc(sizeof(double) * (size_t)n * PDNN_ROS_STAGES);
    w->Y = (double *)malloc(sizeof(double) * (size_t)n * 3);
    w->P = (double *)malloc(sizeof(double) * (size_t)n * R * 2);
    w->G = (double *)malloc(sizeof(double) * R * R);
    w->sw = (int *)malloc(sizeof(int) * R);
    w->nsig = (size_t)(PDNN_NROLES + 3) * (size_t)k;
    w->sig = (unsigned char *)malloc(3 * w->nsig);
    if (!w->J || !w->S || !w->s0 || !w->LU || !w->U || !w->piv || !w->K || !w->Y || !w->P || !w->G || !w->sw || !w->sig) {
        pdnn_stiff_free(w);
        return NULL;
    }
    w->sig_y = w->sig + w->nsig;
    w->sig_t = w->sig_y + w->nsig;
    w->moved = 1;
    w->F = w->Y + n;
    w->b = w->Y + 2 * n;
    w->E = w->P + (size_t)n * R;
    return w;
}

void pdnn_stiff_free(PdnnStiff *w)
{
    if (!w) return;
    free(w->J);
    free(w->S);
    free(w->s0);
    free(w->LU);
    free(w->U);
    free(w->piv);
    free(w->K);
    free(w->Y);
    free(w->P);
    free(w->G);
    free(w->sw);
    free(w->sig);
    free(w);
}

void pdnn_stiff_moved(PdnnStiff *w)
{
    w->moved = 1;
    w->here = 0;
}

long pdnn_stiff_factorisations(const PdnnStiff *w) { return w->nfact; }
long pdnn_stiff_jacobians(const PdnnStiff *w) { return w->njac; }
long pdnn_stiff_updates(const PdnnStiff *w) { return w->nupd; }
const double *pdnn_stiff_jacobian(const PdnnStiff *w) { return w->J; }

double pdnn_stiff_hold(const PdnnStiff *w, double h, double h_new)
{
    return (w->lu_h == h && h_new >= h && h_new <= PDNN_STIFF_HOLD * h) ? h : h_new;
}

static int regions(const PdnnModel *m, const double *y, const double *f, unsigned char *sig);

/* whether the state of the last rhs call (y, rates f) is in the linear region sig */
static int in_region(const PdnnModel *m, PdnnStiff *w, const double *y, const double *f, const unsigned char *sig)
{
    return regions(m, y, f, w->sig_t) && memcmp(w->sig_t, sig, w->nsig) == 0;
}

/* J by forward differences of rhs at m->y (m->f = rhs(m->y), the nets of that call in
 * m->w_nets), column by column; the increment PDNN_STIFF_FD_STEP max(|y_j|, kappa), backward
 * where forward would leave the linear region of m->y (sig, when pwl) and backward does not.
 * The limiters' inputs' differences give S = ds/dy on the way. */
static void jacobian(PdnnModel *m, PdnnStiff *w, PdnnRhsFn rhs)
{
    const int n = w->n, K = w->k;
    const double kap = m->par[P_KAPPA], *sn = m->w_nets + PDNN_ROLE_S * K;
    double *Y = w->Y, *F = w->F;
    int i, j;
    memcpy(w->s0, sn, sizeof(double) * (size_t)K);
    memcpy(Y, m->y, sizeof(double) * (size_t)n);
    for (j = 0; j < n; j++) {
        const double yj = Y[j], dlt = PDNN_STIFF_FD_STEP * fmax(fabs(yj), kap);
        double inv, *restrict Jj = w->J + (size_t)j * n;
        Y[j] = yj + dlt;
        rhs(m, Y, F);
        if (w->pwl && !in_region(m, w, Y, F, w->sig)) { /* across a switching: backward, if that stays */
            Y[j] = yj - dlt;
            rhs(m, Y, F);
            if (!in_region(m, w, Y, F, w->sig)) {
                Y[j] = yj + dlt;
                rhs(m, Y, F);
            }
        }
        inv = 1.0 / (Y[j] - yj); /* the increment as represented */
        for (i = 0; i < n; i++) Jj[i] = (F[i] - m->f[i]) * inv;
        for (i = 0; i < K; i++) w->S[(size_t)i * n + j] = (sn[i] - w->s0[i]) * inv;
        Y[j] = yj;
    }
    w->jac_ok = 1;
    w->here = 1;
    w->lu_h = 0.0;
    w->rank = 0;
    w->njac++;
}

/* The Jacobian of the present state m->y (m->f = rhs(m->y)) from J's, when only the r
 * limiters sw[0, r) switched between their linear regions: the limiter i's slope enters J as
 * u_i S_i (S_i = ds_i/dy, unchanged: the limiters' inputs are upstream of them), so
 * J_new = J + U S_sw with U (n x r) from r forward differences of rhs at m->y along the
 * rows S_i (increments P, n x r):  (J_new - J) P = U S_sw P, i.e. U = (rhs differences - J P) G^-1
 * with G = S_sw P (r x r).  Exact to rounding like a fresh Jacobian, for r rhs evaluations
 * and O(r n^2) arithmetic instead of n evaluations.  Returns 0 when G is singular or both
 * differences along some S_i leave the present region sig_y (the caller then computes a
 * fresh Jacobian). */
static int rank_update(PdnnModel *m, PdnnStiff *w, PdnnRhsFn rhs, int r)
{
    const int n = w->n;
    const double kap = m->par[P_KAPPA], *y0 = m->y;
    double *Y = w->Y, *F = w->F, *G = w->G;
    int a, c, i, j, gp[PDNN_STIFF_UPDATE_RANK];
    for (c = 0; c < r; c++) {
        const double *restrict Si = w->S + (size_t)w->sw[c] * n;
        double *restrict Pc = w->P + (size_t)c * n, *restrict Ec = w->E + (size_t)c * n;
        double smax = 0.0, ymax = 0.0, t;
        for (j = 0; j < n; j++)
            if (Si[j] != 0.0) {
                smax = fmax(smax, fabs(Si[j]));
                ymax = fmax(ymax, fabs(y0[j]));
            }
        if (!(smax > 0.0) || !isfinite(smax)) return 0;
        t = PDNN_STIFF_FD_STEP * fmax(ymax, kap) / smax;
        for (;;) { /* forward, else backward; neither leaving the region */
            for (j = 0; j < n; j++) {
                Y[j] = y0[j] + t * Si[j];
                Pc[j] = Y[j] - y0[j]; /* the increment as represented */
            }
            rhs(m, Y, F);
            if (in_region(m, w, Y, F, w->sig_y)) break;
            if (t < 0) return 0;
            t = -t;
        }
        for (i = 0; i < n; i++) Ec[i] = F[i] - m->f[i];
        for (j = 0; j < n; j++) { /* Ec -= J Pc, column by column */
            const double pj = Pc[j], *restrict Jj = w->J + (size_t)j * n;
            if (pj != 0.0)
                for (i = 0; i < n; i++) Ec[i] -= Jj[i] * pj;
        }
    }
    /* G^T, r x r row-major: G[c r + a] = S_a . P_c */
    for (c = 0; c < r; c++)
        for (a = 0; a < r; a++) {
            const double *restrict Sa = w->S + (size_t)w->sw[a] * n, *restrict Pc = w->P + (size_t)c * n;
            double g = 0.0;
            for (j = 0; j < n; j++) g += Sa[j] * Pc[j];
            G[c * r + a] = g; /* row c of G^T */
        }
    /* LU with partial pivoting of G^T; then per state i: G^T u_i = e_i (u_i, e_i: rows of U, E) */
    for (c = 0; c < r; c++) {
        int p = c;
        for (a = c + 1; a < r; a++)
            if (fabs(G[a * r + c]) > fabs(G[p * r + c])) p = a;
        gp[c] = p;
        if (p != c)
            for (j = 0; j < r; j++) {
                const double tmp = G[c * r + j];
                G[c * r + j] = G[p * r + j];
                G[p * r + j] = tmp;
            }
        if (G[c * r + c] == 0.0 || !isfinite(G[c * r + c])) return 0;
        for (a = c + 1; a < r; a++) {
            const double l = G[a * r + c] / G[c * r + c];
            G[a * r + c] = l;
            for (j = c + 1; j < r; j++) G[a * r + j] -= l * G[c * r + j];
        }
    }
    for (i = 0; i < n; i++) {
        double u[PDNN_STIFF_UPDATE_RANK];
        for (c = 0; c < r; c++) u[c] = w->E[(size_t)c * n + i];
        for (c = 0; c < r; c++)
            if (gp[c] != c) {
                const double tmp = u[c];
                u[c] = u[gp[c]];
                u[gp[c]] = tmp;
            }
        for (c = 0; c < r; c++)
            for (a = 0; a < c; a++) u[c] -= G[c * r + a] * u[a];
        for (c = r - 1; c >= 0; c--) {
            for (a = c + 1; a < r; a++) u[c] -= G[c * r + a] * u[a];
            u[c] /= G[c * r + c];
        }
        for (c = 0; c < r; c++) w->E[(size_t)c * n + i] = u[c]; /* E now holds U */
    }
    for (j = 0; j < n; j++) { /* J += U S_sw, column by column */
        double *restrict Jj = w->J + (size_t)j * n;
        for (c = 0; c < r; c++) {
            const double sj = w->S[(size_t)w->sw[c] * n + j], *restrict Uc = w->E + (size_t)c * n;
            if (sj != 0.0)
                for (i = 0; i < n; i++) Jj[i] += Uc[i] * sj;
        }
    }
    w->jac_ok = 1;
    w->here = 0; /* as a reused Jacobian: renewed on a retry where the region's name may miss a switching */
    w->lu_h = 0.0;
    w->rank += r;
    w->nupd++;
    return 1;
}

/* Whether the linear regions of the board can be told from its nets (regions): its
 * right-hand side is then linear between its switchings (limiter thresholds, rails, slew
 * limits) and smooth enough near a soft knee's thresholds only.  Not with limiter recovery
 * (the limiter's input is s + q, not a net) or multiplier input clips. */
static int tracked(const PdnnModel *m) { return !m->rec && !isfinite(m->xr) && !isfinite(m->srm); }

/* The region of the state whose rhs was the last one computed (nets in m->w_nets, rates
 * f): per limiter 0 inside, 1 below, 2 above its thresholds (3: within PDNN_STIFF_KNEE_BAND
 * knees of one, where a soft knee bends: no linear region); per net and integrator output
 * whether it is at a rail, per integrator whether its rate is at the slew limit.  Returns
 * 0 when some limiter is in a knee's band (the Jacobian then changes with the state). */
static int regions(const PdnnModel *m, const double *y, const double *f, unsigned char *sig)
{
    const int K = m->k;
    const double *sn = m->w_nets + PDNN_ROLE_S * K, band = PDNN_STIFF_KNEE_BAND * m->knee, rail = m->rail;
    int i, linear = 1;
    for (i = 0; i < K; i++) {
        const double si = sn[i], lo = m->lo_v[i], hi = m->hi_v[i];
        unsigned char r = si < lo ? 1 : (si > hi ? 2 : 0);
        if (band > 0 && (fabs(si - lo) < band || fabs(si - hi) < band)) {
            r = 3;
            linear = 0;
        }
        sig[i] = r;
    }
    sig += K;
    if (isfinite(rail)) {
        for (i = 0; i < PDNN_NROLES * K; i++) sig[i] = fabs(m->w_nets[i]) >= rail;
        for (i = 0; i < K; i++) sig[PDNN_NROLES * K + i] = fabs(y[i]) >= rail;
    } else {
        memset(sig, 0, (size_t)(PDNN_NROLES + 1) * K);
    }
    sig += (PDNN_NROLES + 1) * K;
    for (i = 0; i < K; i++) sig[i] = isfinite(m->sr) && fabs(f[i]) >= m->sr;
    return linear;
}

/* The LU factorisation below: blocked by panels of PDNN_STIFF_LU_PANEL columns; the trailing
 * matrix's update by tiles of TR x TC elements held in registers (GNU C vector types where
 * the compiler has them: 4 doubles with AVX, else 2).  Every element sees the same
 * operations in the same order as in plain row-by-row elimination, so the factors are the
 * same doubles whatever the blocking or the vector width. */
#define TR PDNN_STIFF_LU_TILE_ROWS
#define TC PDNN_STIFF_LU_TILE_COLS
#if defined(__GNUC__)
#if defined(__AVX__)
#define NV 2 /* vectors per tile column */
#else
#define NV (TR / 2)
#endif
#define VW (TR / NV) /* doubles per vector */
typedef double pdnn_vd __attribute__((vector_size(sizeof(double) * VW)));
static inline pdnn_vd vload(const double *p)
{
    pdnn_vd v;
    memcpy(&v, p, sizeof v);
    return v;
}
static inline void vstore(double *p, pdnn_vd v) { memcpy(p, &v, sizeof v); }
#endif

/* A[i0, i0 + TR) x [j0, j0 + TC) -= L[., c0..c1) U[c0..c1, .] (column-major, leading
 * dimension n; rows c0..c1 above i0), the products subtracted one by one in the order of c */
static void tile_update(int n, double *A, int i0, int j0, int c0, int c1)
{
    double *a = A + (size_t)j0 * n + i0;
    int c, q;
#if defined(__GNUC__)
    pdnn_vd t[TC][NV];
    int v;
    for (q = 0; q < TC; q++)
        for (v = 0; v < NV; v++) t[q][v] = vload(a + (size_t)q * n + VW * v);
    for (c = c0; c < c1; c++) {
        const double *l = A + (size_t)c * n + i0;
        pdnn_vd lv[NV];
        for (v = 0; v < NV; v++) lv[v] = vload(l + VW * v);
        for (q = 0; q < TC; q++) {
            const double u = a[(size_t)q * n + c - i0];
            for (v = 0; v < NV; v++) t[q][v] -= lv[v] * u;
        }
    }
    for (q = 0; q < TC; q++)
        for (v = 0; v < NV; v++) vstore(a + (size_t)q * n + VW * v, t[q][v]);
#else
    int r;
    for (c = c0; c < c1; c++) {
        const double *l = A + (size_t)c * n + i0;
        for (q = 0; q < TC; q++) {
            double *aq = a + (size_t)q * n;
            const double u = aq[c - i0];
            for (r = 0; r < TR; r++) aq[r] -= l[r] * u;
        }
    }
#endif
}

/* where row i of the upper triangle starts in U (packed by rows) */
static size_t upper_row(int n, int i) { return (size_t)i * (size_t)n - (size_t)i * (size_t)(i - 1) / 2; }

/* rows a and b of the columns [j0, j1) */
static void swap_rows(int n, double *A, int j0, int j1, int a, int b)
{
    int c;
    for (c = j0; c < j1; c++) {
        double *ac = A + (size_t)c * n, t = ac[a];
        ac[a] = ac[b];
        ac[b] = t;
    }
}

/* LU with partial pivoting of I/(h gamma) - J, column-major, by panels: each panel's columns
 * reduced one by one (left-looking), then the rows of the trailing columns in the panel
 * (U12 = L11^-1 A12) and the trailing matrix (A22 -= L21 U12, by tiles) */
static void factorise(PdnnStiff *w, double h)
{
    const int n = w->n;
    const double sig = 1.0 / (h * PDNN_ROS_GAMMA);
    double *A = w->LU;
    int i, j, c, k0;
    for (j = 0; j < n; j++) {
        double *restrict aj = A + (size_t)j * n;
        const double *restrict Jj = w->J + (size_t)j * n;
        for (i = 0; i < n; i++) aj[i] = -Jj[i];
        aj[j] += sig;
    }
    for (k0 = 0; k0 < n; k0 += PDNN_STIFF_LU_PANEL) {
        const int k1 = k0 + PDNN_STIFF_LU_PANEL < n ? k0 + PDNN_STIFF_LU_PANEL : n;
        int i0, j0;
        for (j = k0; j < k1; j++) {
            double *restrict aj = A + (size_t)j * n, mx;
            int p;
            for (c = k0; c < j; c++) {
                const double u = aj[c], *restrict lc = A + (size_t)c * n;
                if (u == 0.0) continue; /* the board's Jacobian is sparse */
                for (i = c + 1; i < n; i++) aj[i] -= lc[i] * u;
            }
            p = j;
            mx = fabs(aj[j]);
            for (i = j + 1; i < n; i++)
                if (fabs(aj[i]) > mx) {
                    mx = fabs(aj[i]);
                    p = i;
                }
            w->piv[j] = p;
            if (p != j) swap_rows(n, A, k0, k1, j, p);
            if (aj[j] == 0.0) continue; /* singular: the solve gives inf/NaN, the step is rejected */
            for (i = j + 1; i < n; i++)
                if (aj[i] != 0.0) aj[i] /= aj[j];
        }
        for (j = k0; j < k1; j++)
            if (w->piv[j] != j) { /* the panel's interchanges in the columns left and right of it */
                swap_rows(n, A, 0, k0, j, w->piv[j]);
                swap_rows(n, A, k1, n, j, w->piv[j]);
            }
        for (j = k1; j < n; j++) { /* U12 */
            double *restrict aj = A + (size_t)j * n;
            for (c = k0; c < k1; c++) {
                const double u = aj[c], *restrict lc = A + (size_t)c * n;
                for (i = c + 1; i < k1; i++) aj[i] -= lc[i] * u;
            }
        }
        for (j0 = k1; j0 + TC <= n; j0 += TC) { /* A22 */
            for (i0 = k1; i0 + TR <= n; i0 += TR) tile_update(n, A, i0, j0, k0, k1);
            for (j = j0; j < j0 + TC; j++) {
                double *restrict aj = A + (size_t)j * n;
                for (i = i0; i < n; i++)
                    for (c = k0; c < k1; c++) aj[i] -= A[(size_t)c * n + i] * aj[c];
            }
        }
        for (j = j0; j < n; j++) {
            double *restrict aj = A + (size_t)j * n;
            for (c = k0; c < k1; c++) {
                const double u = aj[c], *restrict lc = A + (size_t)c * n;
                for (i = k1; i < n; i++) aj[i] -= lc[i] * u;
            }
        }
    }
    for (j = 0; j < n; j++) { /* U by rows */
        const double *restrict aj = A + (size_t)j * n;
        for (i = 0; i <= j; i++) w->U[upper_row(n, i) + (size_t)(j - i)] = aj[i];
    }
    w->lu_h = h;
    w->nfact++;
}

/* x = (I/(h gamma) - J)^-1 b (x and b distinct): forward by columns of L, back by rows of U */
static void solve(const PdnnStiff *w, const double *restrict b, double *restrict x)
{
    const int n = w->n;
    const double *A = w->LU;
    int i, c;
    memcpy(x, b, sizeof(double) * (size_t)n);
    for (c = 0; c < n; c++) {
        const int q = w->piv[c];
        if (q != c) {
            const double t = x[c];
            x[c] = x[q];
            x[q] = t;
        }
    }
    for (c = 0; c < n; c++) {
        const double xc = x[c], *restrict lc = A + (size_t)c * n;
        if (xc != 0.0)
            for (i = c + 1; i < n; i++) x[i] -= lc[i] * xc;
    }
    for (i = n - 1; i >= 0; i--) { /* by rows of U, each sum in the order of the columns */
        const double *restrict ri = w->U + upper_row(n, i);
        double s = x[i];
        for (c = 1; c < n - i; c++) s -= ri[c] * x[i + c];
        x[i] = s / ri[0];
    }
}

/* When the region of the present state (sig_y) differs from J's (sig) in the limiters only,
 * r <= PDNN_STIFF_UPDATE_RANK of them, and the updates since the last full Jacobian add up
 * to rank <= n: r, the switched limiters in sw; else 0 (a full Jacobian) */
static int switched(PdnnStiff *w)
{
    const int K = w->k;
    int i, r = 0;
    if (memcmp(w->sig_y + K, w->sig + K, w->nsig - (size_t)K) != 0) return 0;
    for (i = 0; i < K; i++)
        if (w->sig_y[i] != w->sig[i]) {
            if (r == PDNN_STIFF_UPDATE_RANK) return 0;
            w->sw[r++] = i;
        }
    return w->rank + r <= w->n ? r : 0;
}

double pdnn_stiff_step(PdnnModel *m, PdnnStiff *w, PdnnRhsFn rhs, double h, double rtol, double atol,
                       double lag_sc)
{
    const int n = w->n, K = m->k;
    const double *restrict y0 = m->y;
    double *restrict Y = w->Y, *restrict F = w->F, *restrict b = w->b, *restrict yn = m->ytmp, err = 0.0;
    int s, q, i, r = 0;
    if (w->moved) { /* a new state: a new Jacobian, unless in the same linear region */
        w->moved = 0;
        if (w->jac_ok && w->pwl) {
            rhs(m, y0, F); /* its nets */
            if (!regions(m, y0, F, w->sig_y)) w->jac_ok = 0;
            else if (memcmp(w->sig_y, w->sig, w->nsig) != 0) {
                w->jac_ok = 0;
                r = switched(w);
            }
        } else {
            w->jac_ok = 0;
        }
    } else if (!w->here && (isfinite(m->rail) || isfinite(m->sr))) {
        /* a retry after a rejected step with the Jacobian of another state: renewed where the
         * region's name may miss a switching (a lag's saturated target is not a net) */
        w->jac_ok = 0;
    }
    if (r > 0) { /* only limiters switched: a rank-r update */
        if (rank_update(m, w, rhs, r)) memcpy(w->sig, w->sig_y, w->nsig);
    }
    if (!w->jac_ok) {
        rhs(m, y0, F); /* the region of the new Jacobian */
        w->pwl = tracked(m) && regions(m, y0, F, w->sig);
        jacobian(m, w, rhs);
    }
    if (w->lu_h != h) factorise(w, h);
    for (s = 0; s < PDNN_ROS_STAGES; s++) {
        const double *Fs = m->f;
        if (s > 0) {
            for (i = 0; i < n; i++) Y[i] = y0[i];
            for (q = 0; q < s; q++) {
                const double a = PDNN_ROS_A[s][q], *restrict kq = w->K + (size_t)q * n;
                if (a != 0.0)
                    for (i = 0; i < n; i++) Y[i] += a * kq[i];
            }
            rhs(m, Y, F);
            Fs = F;
        }
        for (i = 0; i < n; i++) b[i] = Fs[i];
        for (q = 0; q < s; q++) {
            const double c = PDNN_ROS_C[s][q] / h, *restrict kq = w->K + (size_t)q * n;
            if (c != 0.0)
                for (i = 0; i < n; i++) b[i] += c * kq[i];
        }
        solve(w, b, w->K + (size_t)s * n);
    }
    for (i = 0; i < n; i++) {
        double ynew = y0[i], ev = 0.0, sc;
        for (s = 0; s < PDNN_ROS_STAGES; s++) {
            const double k = w->K[(size_t)s * n + i];
            ynew += PDNN_ROS_M[s] * k;
            ev += PDNN_ROS_E[s] * k;
        }
        yn[i] = ynew;
        sc = i < K ? atol + rtol * fmax(fabs(y0[i]), fabs(ynew)) : lag_sc;
        err += (ev / sc) * (ev / sc);
    }
    return sqrt(err / n);
}
