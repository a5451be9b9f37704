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
    int here;        /* J was computed at the present m->y */
    int pwl;         /* J's state is in a linear region, named in sig (regions) */
    long njac;       /* Jacobians */
    size_t nsig;     /* bytes of a region's name */
    unsigned char *sig, *sig_y; /* the regions of J's state and of the present state */
    double lu_h;     /* the step size of the factorisation in LU (0: none) */
    long nfact;      /* factorisations */
    double *J;       /* n x n row-major, J[i n + j] = d f_i / d y_j */
    double *LU;      /* the LU factors of I/(h gamma) - J, row-major, unit lower part */
    int *piv;        /* row i of LU is row piv[i] of the matrix */
    double *K;       /* PDNN_ROS_STAGES stages of n */
    double *Y, *F, *b;
};

int pdnn_stiff_fits(const PdnnModel *m) { return !m->mpp && m->ns <= PDNN_STIFF_MAX_STATES; }

PdnnStiff *pdnn_stiff_new(int n, int k)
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
    w->nsig = (size_t)(PDNN_NROLES + 3) * (size_t)k;
    w->sig = (unsigned char *)malloc(2 * w->nsig);
    if (!w->J || !w->LU || !w->piv || !w->K || !w->Y || !w->sig) {
        pdnn_stiff_free(w);
        return NULL;
    }
    w->sig_y = w->sig + w->nsig;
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

void pdnn_stiff_moved(PdnnStiff *w)
{
    w->moved = 1;
    w->here = 0;
}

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
    w->here = 1;
    w->lu_h = 0.0;
    w->njac++;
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
    const int n = w->n, K = m->k;
    const double *restrict y0 = m->y;
    double *restrict Y = w->Y, *restrict F = w->F, *restrict b = w->b, *restrict yn = m->ytmp, err = 0.0;
    int s, q, i;
    if (w->moved) { /* a new state: a new Jacobian, unless in the same linear region */
        w->moved = 0;
        if (w->jac_ok && w->pwl) {
            rhs(m, y0, F); /* its nets */
            if (!regions(m, y0, F, w->sig_y) || memcmp(w->sig_y, w->sig, w->nsig) != 0) w->jac_ok = 0;
        } else {
            w->jac_ok = 0;
        }
    } else if (!w->here && (isfinite(m->rail) || isfinite(m->sr))) {
        /* a retry after a rejected step with the Jacobian of another state: renewed where the
         * region's name may miss a switching (a lag's saturated target is not a net) */
        w->jac_ok = 0;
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
