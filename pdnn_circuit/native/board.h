/* The FMU's board: read at instantiation (board.c).  See model.h (PdnnBoard). */
#ifndef PDNN_BOARD_H
#define PDNN_BOARD_H

#include "model.h"

/* Fill b with the FMU's board: sizes, structure, board 0's unit draws and the start values.
 * location: the FMU's resources folder (FMI 2: a file:// URI, is_uri = 1; FMI 3: a path);
 * crc: the CRC-32 of the resource this FMU was exported with (guid.h), so that another
 * FMU's board is refused too.  PDNN_OK, or PDNN_ERROR with a message (b then holds nothing
 * to free). */
int pdnn_board_load(PdnnBoard *b, const char *location, int is_uri, uint32_t crc, char *msg, int len);

#endif
