/* PDNN circuit core: the right-hand side of pdnn_circuit.emulator.CircuitModel and an
 * adaptive Dormand-Prince 5(4) integrator with the emulator's quiescence rule.
 *
 * Hand-written and static, and the same for every board: the sizes (k, n) and the
 * structure (multiplier masks, which neurons have Sigma1 / Sigma4, summer input counts)
 * come at run time in a PdnnBoard (an FMU reads it from its binary resource, the ctypes
 * kernel gets it from Python), and every model-sized array lives on the heap.  Every
 * number shared with the Python code (tolerance factors, the integrators' tableaus and
 * step control, the parameter and role enums, the layout of xi, the board file's format)
 * comes from the generated pdnn_constants.h (pdnn_circuit.native.constants).
 * Time inside the integrator is in units of the nominal lambda; voltages are volts; the
 * FMI inputs and outputs are problem units.
 */
#ifndef PDNN_MODEL_H
#define PDNN_MODEL_H

#include <stddef.h>
#include <stdint.h>

#include "pdnn_constants.h"

/* the core indexes the k x k arrays with int */
#define PDNN_K_MAX 46340

#if PDNN_DP_STAGES > PDNN_ARK_STAGES
#error "the stage buffer holds PDNN_ARK_STAGES stages: DOPRI5 needs more"
#endif

/* The unit draws xi in [-1, 1] of one board (realization.realize, the same order and shapes:
 * k x k row-major for the multipliers and their summer inputs, k x PDNN_XI_COLS_G2 / _G3 / _G5
 * for g2, g3, g5; PDNN_XI_FIELDS of pdnn_constants.h lists them). */
#define PDNN_XI_MEMBER(name, count) const double *name;
typedef struct {
    PDNN_XI_FIELDS(PDNN_XI_MEMBER, 0)
} PdnnXi;

/* The board: sizes, structure and (FMU) start values, one heap block (pdnn_board_alloc).
 * maskA, maskB (k x k, row-major, 0/1): the multipliers present; hasMd, hasMTe (k): the
 * neurons with a Sigma1 / Sigma4; n_inputs (PDNN_NROLES x k): summer input counts, rows in
 * role order; maskA_ptr/maskA_col, maskB_ptr/maskB_col: the masks as row lists (CSR,
 * pdnn_board_finish), nnzA, nnzB multipliers per bank.  xi (PDNN_NXI(k)): board 0's unit
 * draws, M0, p0, lo0, hi0, par0: start values (the FMU; the kernel sets them itself). */
typedef struct {
    int k, n, seed, has_start;
    int nnzA, nnzB;
    unsigned char *maskA, *maskB, *hasMd, *hasMTe;
    double *n_inputs, *xi, *M0, *p0, *lo0, *hi0;
    int *maskA_ptr, *maskA_col, *maskB_ptr, *maskB_col;
    double par0[P_NPAR];
    void *block;
} PdnnBoard;

/* Allocate a board of k neurons, n primal variables (zeroed: no multiplier, no input);
 * PDNN_OK or PDNN_ERROR with a message. */
int pdnn_board_alloc(PdnnBoard *b, int k, int n, char *msg, int len);
/* The row lists of the masks (after they are set). */
void pdnn_board_finish(PdnnBoard *b);
void pdnn_board_free(PdnnBoard *b);

/* the FMI 2 (VR_*) and FMI 3 (VR3_*) value references come from pdnn_constants.h
 * (pdnn_circuit.native.constants.FMI_VARIABLES, the layout of modelDescription.xml) */
#define PDNN_NIN(k) VR_D(k) /* number of scalar inputs */

/* states (emulator.CircuitModel): the integrators d (k), then the lags present, in this
 * order: the summers Md, s, e, MTe, r (5k, finite gbw), the integrator op-amp poles ri (k,
 * finite int_gbw), the limiters' overdrive memories q (k, lim_recovery > 0) and the
 * multiplier outputs of banks A and B (finite mul_bandwidth): with a slew limit one per
 * multiplier present (nnzA, nnzB: in the order of the masks' row lists), without one
 * their row sums through the summer's input gains (k each: one tau, a linear lag, so the
 * row sum is exact).  The arrays hold the largest layout, ns_max; |x| >= PDNN_BIG means
 * infinite (thresholds, ideal gains). */
typedef struct {
    /* ---- the arrays: pointers into one heap block (pdnn_model_init), sized by the board.
     * Saved with the FMU state: from M to rate_q (doubles), then the ints; the scratch
     * (stage on) is not part of the meaningful state. */
    double *M, *p, *lo, *hi;      /* inputs (problem units): k x k row-major, k, k, k */
    double *MA, *GA, *gsA, *omA, *cA, *maxMA;  /* k x k (cA, maxMA: k) */
    double *MB, *GB, *gsB, *omB, *cB, *maxMB;
    double *nzA_G, *nzB_G;        /* k x k at most */
    double *o1, *g2, *o2, *g3, *o3, *o4, *g5, *o5; /* k (g2: k x PDNN_XI_COLS_G2, ...) */
    double *p_v, *lo_v, *hi_v, *lam_ratio, *oI;    /* k */
    double *tau;                  /* ns_max - k: the time constant of each lag state (units of lambda,
                                   * 0: none), state K + i at tau[i]: the summers' rows in role order first */
    double *y, *f;                /* ns_max: the state and its rate */
    /* nonzero programmed weights per row (CSR): a multiplier of weight exactly 0 outputs its
     * offset, which the constants cA, cB already hold, so the products skip it */
    int *nzA_ptr, *nzA_col, *nzB_ptr, *nzB_col; /* k + 1, k x k at most */
    /* scratch: every work array of the core lives here, on the heap with the instance */
    double *stage[PDNN_ARK_STAGES]; /* DOPRI5 or ARK5(4)8L[2]SA stages (ns_max each) */
    double *ytmp, *w_Y, *w_ev;    /* ns_max: a trial state, an ARK implicit stage, the ARK error */
    double *w_lag;                /* ns_max - k: the ARK lag weights of a step */
    double *w_nets;               /* PDNN_NROLES k: the nets Md, s, e, MTe, r */
    double *w_tg, *w_xin;         /* k: a multiplier bank's outputs, its inputs after the input clip */
    double *w_pow;                /* 3k: program's power iteration */
    double *w_Mval;               /* k x k: program's nonzero inputs M (CSR, with w_Mptr, w_Mcol) */
    int *w_Mptr, *w_Mcol;         /* k + 1, k x k */
    const PdnnBoard *bd;          /* the board (not owned) */
    void *block;                  /* the heap block of the arrays */
    size_t n_saved_doubles, n_saved_ints, n_doubles, n_ints; /* the block's layout */

    /* ---- the scalars (saved with the FMU state: from k to the end of the struct) */
    int k, n;
    int ns_max;                   /* the largest layout: (1 + PDNN_NROLES + 2) k + 2 max(k, nnz) */
    /* parameters and inputs (problem units) */
    double par[P_NPAR];
    int max_steps;
    int inputs_changed;

    /* component values (volts), set by pdnn_program from par, inputs and xi */
    int bw;               /* summers have poles (finite GBW): 5k lag states */
    int ibw;              /* integrator op-amp poles (finite int_gbw): k lag states ri */
    int rec;              /* limiter overdrive recovery (lim_recovery > 0): k lag states q */
    int mbw;              /* multiplier poles (finite mul_bandwidth): lag states mA, mB ... */
    int mpp;              /* ... one per product (a finite mul_slew_rate: nnzA + nnzB), else row sums (2k) */
    int lags;             /* any of the four: the IMEX integrator (ARK), else DOPRI5 */
    int ns;               /* number of states */
    int off_ri, off_q, off_ma, off_mb; /* offsets of those lag blocks in the state (where present) */
    double rail, A0, sr;  /* rail (inf = none), integrator DC gain, slew per lambda */
    double xr, srm;       /* multiplier input range (V, inf = none), output slew per lambda (inf = none) */
    double knee;
    double stiff;         /* sigma (1 + sigma), sigma ~ ||M||_2: the fastest rate (per lambda), ideal.stiffness */
    double maxomA, maxomB;

    /* state */
    int started;          /* the state has been initialised (first doStep) */
    double t;             /* FMU time, s */
    double h;             /* next ODE step proposal, units of lambda (0: estimate) */
    double t_change;      /* time the inputs last changed, s */
    int settled;
    double settle_time;   /* s; frozen when settled */
    double q_last;        /* quiescence (V) at the last accepted step point (settle-time interpolation) */
    long steps;           /* accepted + rejected ODE steps since instantiation */

    /* convergence record of the present transient: quiescence (V) at accepted step points,
     * circuit seconds since the inputs changed; every rate_stride-th point once the buffer
     * has been thinned (emulator.ModelRun.convergence_rate fits the same points) */
    int rate_n, rate_stride;
    long rate_count;
    double rate_qmax;     /* peak quiescence of the transient (all points, thinned or not) */
    double rate_t[PDNN_RATE_BUF], rate_q[PDNN_RATE_BUF];
} PdnnModel;

/* Allocate the arrays of a model of board b (kept, not copied: it must outlive the model)
 * and set the defaults (pdnn_defaults); PDNN_OK or PDNN_ERROR with a message. */
int pdnn_model_init(PdnnModel *m, const PdnnBoard *b, char *msg, int len);
/* Free the arrays (the struct itself is the caller's). */
void pdnn_model_free(PdnnModel *m);

/* status codes of the core: PDNN_OK, PDNN_ERROR (pdnn_constants.h) */

/* FMU state (fmi2.c, fmi3.c): in memory, a header naming the FMU and its sizes, then the
 * model's scalars (from PdnnModel.k to the end of the struct, padded to 8 bytes), its saved
 * doubles (n_doubles, from M on) and its saved ints (n_ints, from nzA_ptr on), host byte
 * order; state_size bytes in all.  Its serialized form is these bytes followed by the 64-bit
 * FNV-1a hash of them (8 bytes); a state is restored only if every byte checks
 * (pdnn_state_deserialize). */
/* PDNN_STATE_MAGIC, PDNN_STATE_VERSION: pdnn_constants.h (pdnn_circuit.native.formats) */
#define PDNN_TOKEN_MAX 64            /* GUID / instantiationToken, NUL-padded */
typedef struct {
    uint32_t magic, version;
    uint32_t fmi_version;            /* 2 or 3: the API layer that saved it */
    int32_t fmi_state;               /* the API layer's instance state */
    char token[PDNN_TOKEN_MAX];
    uint64_t k, n, nin, npar;        /* the model's k, n, PDNN_NIN(k), P_NPAR */
    uint64_t model_size, state_size; /* bytes of the scalars (padded), of the whole state (no checksum) */
    uint64_t n_doubles, n_ints;      /* the saved arrays */
} PdnnStateHeader;
typedef struct {
    PdnnStateHeader h;               /* then the scalars and the arrays */
} PdnnState;

/* 64-bit FNV-1a of n bytes */
uint64_t pdnn_fnv1a64(const void *p, size_t n);
/* bytes of a state of model m in memory (pdnn_state_save), and serialized (+ its checksum) */
size_t pdnn_state_size(const PdnnModel *m);
size_t pdnn_state_bytes(const PdnnModel *m);
/* Fill s (pdnn_state_size(m) bytes) from the model and the API layer's state. */
void pdnn_state_save(PdnnState *s, const PdnnModel *m, const char *token, int fmi_version, int fmi_state);
/* Check a state in memory: its header is that of this FMU's model m (magic, version, token,
 * API version, sizes, 0 <= fmi_state < n_fmi_states).  PDNN_OK, or PDNN_ERROR with a message. */
int pdnn_state_check_header(const PdnnState *s, const PdnnModel *m, const char *token, int fmi_version,
                            int n_fmi_states, char *msg, int len);
/* Restore the model from a checked state of its own (pdnn_state_check_header). */
void pdnn_state_restore(PdnnModel *m, const PdnnState *s);
/* Write the pdnn_state_bytes(m) = s->h.state_size + 8 bytes of a state. */
void pdnn_state_serialize(const PdnnState *s, unsigned char *bytes);
/* Read size bytes into s (pdnn_state_size(m) bytes): refused (PDNN_ERROR with a message, s
 * unspecified) unless the size is pdnn_state_bytes(m), the checksum matches, the header is
 * this FMU's and the model's sizes, indices and flags are consistent (pdnn_check_model_state). */
int pdnn_state_deserialize(const unsigned char *bytes, size_t size, PdnnState *s, const PdnnModel *m,
                           const char *token, int fmi_version, int n_fmi_states, char *msg, int len);
/* The invariants of a model that memory safety rests on (state sizes, the nonzero-weight
 * index lists, the rate buffer) and its parameters and inputs are not NaN / in range. */
int pdnn_check_model_state(const PdnnModel *m, char *msg, int len);

void pdnn_defaults(PdnnModel *m);
/* Check parameters, and the inputs M against mul_range; returns PDNN_OK or PDNN_ERROR with a
 * message in msg. */
int pdnn_check_parameters(const PdnnModel *m, char *msg, int len);
/* Check one input value (flat input index of M, p, lo, hi); returns PDNN_OK or PDNN_ERROR. */
int pdnn_check_input(int k, unsigned idx, double value, char *msg, int len);
/* Check an input value against the parameters too: |M[i,j]| <= mul_range. */
int pdnn_check_input_range(const PdnnModel *m, unsigned idx, double value, char *msg, int len);
/* Set one input (flat index < PDNN_NIN(k)) after checking it (pdnn_check_input_range); a new
 * value takes effect at the start of the next step.  Returns PDNN_OK or PDNN_ERROR with a
 * message (nothing is set). */
int pdnn_set_input(PdnnModel *m, unsigned idx, double value, char *msg, int len);
double pdnn_get_input(const PdnnModel *m, unsigned idx);
/* Set parameter i (< P_NPAR); NaN is refused at once, the range at pdnn_check_parameters. */
int pdnn_set_parameter(PdnnModel *m, int i, double value, char *msg, int len);
/* Check the arguments of a doStep (finite, step >= 0, the communication point matches the
 * FMU time); returns PDNN_OK or PDNN_ERROR with a message. */
int pdnn_check_step(const PdnnModel *m, double t_comm, double H, char *msg, int len);
/* Integrate over H seconds from the current time (inputs applied at its start), on the
 * board's own draws (PdnnBoard.xi, the FMU) or on the board xi. */
int pdnn_do_step(PdnnModel *m, double H, char *msg, int len);
int pdnn_do_step_board(PdnnModel *m, const PdnnXi *xi, double H, char *msg, int len);
/* pdnn_do_step_board with options (flags): PDNN_ADVANCE_RUN_ON integrates the whole H
 * although the circuit became quiescent (its settle time is still the first crossing);
 * without it the step stops at quiescence as an FMU's does.  *t_state (if not NULL): the
 * time (s) of the state y afterwards (a step that stopped at quiescence: that step point). */
/* (PDNN_ADVANCE_EVEN: end H with two equal steps rather than a step and a sliver;
 * PDNN_ADVANCE_ONE_STEP: return after one accepted step within H, the time advancing by
 * that step; the flags are generated into pdnn_constants.h) */
int pdnn_advance(PdnnModel *m, const PdnnXi *xi, double H, int flags, double *t_state, char *msg, int len);
/* Program the board xi and start a transient at the present time from y0 (ns states, the
 * layout above), or from d = 0 with every lag at its target (y0 NULL). */
int pdnn_start(PdnnModel *m, const PdnnXi *xi, const double *y0, char *msg, int len);
/* the PdnnXi of a flat array of PDNN_NXI(k) draws (the order of PdnnXi) */
void pdnn_xi_from_flat(PdnnXi *xi, const double *flat, int k);
/* Outputs */
double pdnn_output_d(const PdnnModel *m, int i);
double pdnn_residual(const PdnnModel *m);
double pdnn_settle_time(const PdnnModel *m);
/* fitted exponential decay rate (1/s) of the quiescence over the present transient; NaN
 * with fewer than PDNN_RATE_FIT_MIN_POINTS points between PDNN_RATE_FIT_TOP of its peak
 * and the floor tol */
double pdnn_convergence_rate(const PdnnModel *m);

#endif
