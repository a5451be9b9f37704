/* PDNN circuit core: the stiff integrator, see stiff.h.  The tableau (PDNN_ROS_GAMMA,
 * PDNN_ROS_A, PDNN_ROS_C, PDNN_ROS_M, PDNN_ROS_E) is pdnn_circuit.core.ode's, rendered into
 * pdnn_constants.h; the finite-difference increment and the size limit too. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PDNN_STIFF_TABLES /* pdnn_constants.h: the RODAS4 tables too */
#include "stiff.h"

struct PdnnStiff {
    int n;
    int jac_ok;      /* J is the Jacobian at the present m->y, or of its linear region (pwl) */
    int moved;       /* m->y moved since the last step */
    int pwl;         /* the board is piecewise linear with its regions in sig (track_regions) */
    long njac;       /* Jacobians */
    unsigned char *sig, *sig_y; /* the regions of J's state and of the present state (5k nets, k limiters) */
    double lu_h;     /* the step size of the factorisation in LU (0: none) */
    long nfact;      /* factorisations */
    double *J;       /* n x n row-major, J[i n + j] = d f_i / d y_j */
    double *LU;      /* the LU factors of I/(h gamma) - J, row-major, unit lower part */
    int *piv;        /* row i of LU is row piv[i] of the matrix */
    double *K;       /* PDNN_ROS_STAGES stages of n */
    double *Y, *F, *b;
};

int pdnn_stiff_fits(const PdnnModel *m) { return !m->mpp && m->ns <= PDNN_STIFF_MAX_STATES; }

PdnnStiff *pdnn_stiff_new(int n)
{
    PdnnStiff *w = (PdnnStiff *)calloc(1, sizeof(PdnnStiff));
    size_t nn = (size_t)n * (size_t)n;
    if (!w) return NULL;
    w->n = n;
    w->J = (double *)malloc(sizeof(double) * nn);
    w->LU = (double *)malloc(sizeof(double) * nn);
    w->piv = (int *)malloc(sizeof(int) * (size_t)n);
    w->K = (double *)malloc(sizeof(double) * (size_t)n * PDNN_ROS_STAGES);
    w->Y = (double *)malloc(sizeof(double) * (size_t)n * 3);
    w->sig = (unsigned char *)malloc(2 * (size_t)PDNN_NROLES * PDNN_K + 2 * (size_t)PDNN_K);
    if (!w->J || !w->LU || !w->piv || !w->K || !w->Y || !w->sig) {
        pdnn_stiff_free(w);
        return NULL;
    }
    w->sig_y = w->sig + PDNN_NROLES * PDNN_K + PDNN_K;
    w->moved = 1;
    w->F = w->Y + n;
    w->b = w->Y + 2 * n;
    return w;
}

void pdnn_stiff_free(PdnnStiff *w)
{
    if (!w) return;
    free(w->J);
    free(w->LU);
    free(w->piv);
    free(w->K);
    free(w->Y);
    free(w->sig);
    free(w);
}

void pdnn_stiff_moved(PdnnStiff *w) { w->moved = 1; }

long pdnn_stiff_factorisations(const PdnnStiff *w) { return w->nfact; }

double pdnn_stiff_hold(const PdnnStiff *w, double h, double h_new)
{
    return (w->lu_h == h && h_new >= h && h_new <= PDNN_STIFF_HOLD * h) ? h : h_new;
}

/* J by forward differences of rhs at m->y (m->f = rhs(m->y)), column by column; the
 * increment PDNN_STIFF_FD_STEP max(|y_j|, kappa) */
static void jacobian(PdnnModel *m, PdnnStiff *w, PdnnRhsFn rhs)
{
    const int n = w->n;
    const double kap = m->par[P_KAPPA];
    double *Y = w->Y, *F = w->F;
    int i, j;
    memcpy(Y, m->y, sizeof(double) * (size_t)n);
    for (j = 0; j < n; j++) {
        const double yj = Y[j], dlt = PDNN_STIFF_FD_STEP * fmax(fabs(yj), kap);
        double inv;
        Y[j] = yj + dlt;
        inv = 1.0 / (Y[j] - yj); /* the increment as represented */
        rhs(m, Y, F);
        for (i = 0; i < n; i++) w->J[(size_t)i * n + j] = (F[i] - m->f[i]) * inv;
        Y[j] = yj;
    }
    w->jac_ok = 1;
    w->lu_h = 0.0;
    w->njac++;
}

/* A board whose right-hand side is linear between the limiters' hard thresholds: no soft
 * knee, no rails, slew limits or input clips.  Its Jacobian is that of the present linear
 * region, named by which side of its thresholds each limiter input is (and, with lags, by
 * nothing else: lags, gains, offsets and leaks are linear). */
static int piecewise_linear(const PdnnModel *m)
{
    return m->knee <= 0 && !isfinite(m->rail) && !isfinite(m->sr) && !isfinite(m->srm) && !isfinite(m->xr);
}

/* the limiters' regions at the nets of the last rhs (m->w_nets): 0 inside, 1 below, 2 above */
static void regions(const PdnnModel *m, unsigned char *sig)
{
    const int K = PDNN_K;
    const double *s = m->w_nets + PDNN_ROLE_S * K;
    int i;
    for (i = 0; i < K; i++) sig[i] = s[i] < m->lo_v[i] ? 1 : (s[i] > m->hi_v[i] ? 2 : 0);
}

/* LU with partial pivoting of I/(h gamma) - J (row operations skip zero multipliers: the
 * board's Jacobian is sparse) */
static void factorise(PdnnStiff *w, double h)
{
    const int n = w->n;
    const double sig = 1.0 / (h * PDNN_ROS_GAMMA);
    double *A = w->LU;
    int i, j, c;
    for (i = 0; i < n; i++) {
        for (j = 0; j < n; j++) A[(size_t)i * n + j] = -w->J[(size_t)i * n + j];
        A[(size_t)i * n + i] += sig;
        w->piv[i] = i;
    }
    for (c = 0; c < n; c++) {
        int p = c;
        double mx = fabs(A[(size_t)c * n + c]), *restrict rc;
        for (i = c + 1; i < n; i++)
            if (fabs(A[(size_t)i * n + c]) > mx) {
                mx = fabs(A[(size_t)i * n + c]);
                p = i;
            }
        if (p != c) {
            double *rp = A + (size_t)p * n, *rq = A + (size_t)c * n, t;
            int ti = w->piv[p];
            for (j = 0; j < n; j++) {
                t = rp[j];
                rp[j] = rq[j];
                rq[j] = t;
            }
            w->piv[p] = w->piv[c];
            w->piv[c] = ti;
        }
        rc = A + (size_t)c * n;
        if (rc[c] == 0.0) continue; /* singular: the solve gives inf/NaN, the step is rejected */
        for (i = c + 1; i < n; i++) {
            double *restrict ri = A + (size_t)i * n, l = ri[c];
            if (l == 0.0) continue;
            l /= rc[c];
            ri[c] = l;
            for (j = c + 1; j < n; j++) ri[j] -= l * rc[j];
        }
    }
    w->lu_h = h;
    w->nfact++;
}

/* x = (I/(h gamma) - J)^-1 b (x and b distinct) */
static void solve(const PdnnStiff *w, const double *restrict b, double *restrict x)
{
    const int n = w->n;
    const double *A = w->LU;
    int i, j;
    for (i = 0; i < n; i++) {
        const double *restrict ri = A + (size_t)i * n;
        double s = b[w->piv[i]];
        for (j = 0; j < i; j++) s -= ri[j] * x[j];
        x[i] = s;
    }
    for (i = n - 1; i >= 0; i--) {
        const double *restrict ri = A + (size_t)i * n;
        double s = x[i];
        for (j = i + 1; j < n; j++) s -= ri[j] * x[j];
        x[i] = s / ri[i];
    }
}

double pdnn_stiff_step(PdnnModel *m, PdnnStiff *w, PdnnRhsFn rhs, double h, double rtol, double atol,
                       double lag_sc)
{
    const int n = w->n, K = PDNN_K;
    const double *restrict y0 = m->y;
    double *restrict Y = w->Y, *restrict F = w->F, *restrict b = w->b, *restrict yn = m->ytmp, err = 0.0;
    int s, q, i;
    if (w->moved) { /* a new state: a new Jacobian, unless in the same linear region */
        w->moved = 0;
        w->pwl = piecewise_linear(m);
        if (w->pwl && w->jac_ok) {
            rhs(m, y0, F); /* its nets */
            regions(m, w->sig_y);
            if (memcmp(w->sig_y, w->sig, PDNN_K) != 0) w->jac_ok = 0;
        } else {
            w->jac_ok = 0;
        }
        if (!w->jac_ok && w->pwl) {
            rhs(m, y0, F);
            regions(m, w->sig);
        }
    }
    if (!w->jac_ok) jacobian(m, w, rhs);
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
