/* The FMU's board: read at instantiation (board.c).  See model.h (PdnnBoard). */
#ifndef PDNN_BOARD_H
#define PDNN_BOARD_H

#include "model.h"

/* Fill b with the FMU's board: sizes, structure, board 0's unit draws and the start values.
 * location: the FMU's resources folder (FMI 2: a file:// URI, is_uri = 1; FMI 3: a path);
 * crc: the CRC-32 of the resource this FMU was exported with (from its token, see
 * pdnn_token_check), so that another FMU's board is refused too.  PDNN_OK, or PDNN_ERROR with a message (b then holds nothing
 * to free). */
int pdnn_board_load(PdnnBoard *b, const char *location, int is_uri, uint32_t crc, char *msg, int len);

/* Check an FMU's token (FMI 2 GUID, FMI 3 instantiationToken) against this binary and give the
 * CRC-32 of the board resource it was exported with.  The token is
 * "{CCCCCCCC-BBBB-BBBB-HHHH-HHHHHHHHHHHH}" in lowercase hexadecimal: C the board resource's
 * CRC-32, B this build's PDNN_BUILD_ID (build.h: the content hash of the sources and flags, so
 * one binary serves every board of its size), H the content hash of the whole FMU.
 * PDNN_OK, or PDNN_ERROR with a message (a malformed token, or one of another build). */
int pdnn_token_check(const char *token, uint32_t *crc, char *msg, int len);

#endif
