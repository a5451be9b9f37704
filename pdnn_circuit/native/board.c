/* The FMU's board from the tables of model_data.h. */
#include <string.h>

#include "board.h"
#define PDNN_BOARD_TABLES
#include "model_data.h"

int pdnn_board_load(PdnnBoard *b, const char *location, int is_uri, char *msg, int len)
{
    const size_t k = PDNN_BOARD_K, kk = k * k;
    (void)location;
    (void)is_uri;
    if (pdnn_board_alloc(b, PDNN_BOARD_K, PDNN_BOARD_N, msg, len) != PDNN_OK) return PDNN_ERROR;
    memcpy(b->maskA, pdnn_maskA, kk);
    memcpy(b->maskB, pdnn_maskB, kk);
    memcpy(b->hasMd, pdnn_hasMd, k);
    memcpy(b->hasMTe, pdnn_hasMTe, k);
    memcpy(b->n_inputs, pdnn_n_inputs, sizeof(pdnn_n_inputs));
    memcpy(b->xi, pdnn_xi0, sizeof(pdnn_xi0));
    memcpy(b->M0, pdnn_M0, sizeof(pdnn_M0));
    memcpy(b->p0, pdnn_p0, sizeof(pdnn_p0));
    memcpy(b->lo0, pdnn_lo0, sizeof(pdnn_lo0));
    memcpy(b->hi0, pdnn_hi0, sizeof(pdnn_hi0));
    memcpy(b->par0, pdnn_par0, sizeof(pdnn_par0));
    b->seed = PDNN_SEED;
    b->has_start = 1;
    pdnn_board_finish(b);
    return PDNN_OK;
}
