/* The FMU's board, read at instantiation from its binary resource resources/board.bin.
 * The format (magic, version, header fields, arrays in order, CRC-32) is that of
 * pdnn_circuit.native.formats, rendered into pdnn_constants.h; every value is little-endian.
 * A missing, truncated, corrupted or mismatching file is refused with a message. */
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "board.h"
#include "build.h"

/* one little-endian unsigned integer of n bytes (n <= sizeof(uint64_t)) at p */
static uint64_t rd_u(const unsigned char *p, size_t n)
{
    uint64_t u = 0;
    size_t i;
    for (i = n; i-- > 0;) u = (u << CHAR_BIT) | p[i];
    return u;
}

/* store the little-endian value of sizeof(*out) bytes at p into out (integers, doubles) */
#define RD_U32(out, p) { uint32_t v_ = (uint32_t)rd_u((p), sizeof(uint32_t)); memcpy(&(out), &v_, sizeof(out)); }
#define RD_U64(out, p) { uint64_t v_ = rd_u((p), sizeof(uint64_t)); memcpy(&(out), &v_, sizeof(out)); }

static int little_endian(void)
{
    const uint32_t one = 1;
    return *(const unsigned char *)&one == 1;
}

/* n values of size sz at p into out: doubles (sz = sizeof(double)) or bytes */
static void rd_array(void *out, const unsigned char *p, size_t n, size_t sz)
{
    size_t i;
    if (sz == 1 || little_endian()) {
        memcpy(out, p, n * sz);
        return;
    }
    for (i = 0; i < n; i++) RD_U64(((double *)out)[i], p + i * sz)
}

/* CRC-32 of zlib (reflected polynomial PDNN_CRC32_POLY) */
static uint32_t crc32_of(const unsigned char *p, size_t n)
{
    uint32_t table[UCHAR_MAX + 1], c = ~(uint32_t)0;
    unsigned i, j;
    size_t q;
    for (i = 0; i <= UCHAR_MAX; i++) {
        uint32_t r = i;
        for (j = 0; j < CHAR_BIT; j++) r = (r & 1u) ? ((uint32_t)PDNN_CRC32_POLY ^ (r >> 1)) : (r >> 1);
        table[i] = r;
    }
    for (q = 0; q < n; q++) c = table[(c ^ p[q]) & UCHAR_MAX] ^ (c >> CHAR_BIT);
    return ~c;
}

/* the value of a hexadecimal digit, -1 if c is not one */
static int hexval(char c)
{
    static const char digits[] = "0123456789abcdef", upper[] = "0123456789ABCDEF";
    const char *p = c ? strchr(digits, c) : NULL;
    if (!p && c) p = strchr(upper, c) ? digits + (strchr(upper, c) - upper) : NULL;
    return p ? (int)(p - digits) : -1;
}

/* the file name of the resource: location (a file:// URI when is_uri, with %XX escapes, or a
 * path) + "/" + PDNN_BOARD_NAME; NULL when out of memory or not a local file URI */
static char *resource_file(const char *location, int is_uri, char *msg, int len)
{
    size_t n = strlen(location), i, j = 0;
    char *out = (char *)malloc(n + sizeof(PDNN_BOARD_NAME) + 1);
    const char *s = location;
    if (!out) {
        snprintf(msg, (size_t)len, "out of memory");
        return NULL;
    }
#define PREFIX(lit) (strncmp(s, lit, sizeof(lit) - 1) == 0)
    if (is_uri) {
        if (PREFIX("file://")) {
            s += sizeof("file://") - 1;
            if (PREFIX("localhost/")) s += sizeof("localhost") - 1;
            else if (*s != '/') { /* file://host/...: not a local file */
                snprintf(msg, (size_t)len, "fmuResourceLocation %s is not a local file URI", location);
                free(out);
                return NULL;
            }
        } else if (PREFIX("file:")) {
            s += sizeof("file:") - 1;
        } else {
            snprintf(msg, (size_t)len, "fmuResourceLocation %s is not a file: URI", location);
            free(out);
            return NULL;
        }
    }
#undef PREFIX
    for (i = 0; s[i]; i++) {
        int h, l;
        if (is_uri && s[i] == '%' && (h = hexval(s[i + 1])) >= 0 && (l = hexval(s[i + 2])) >= 0) {
            out[j++] = (char)(h * (int)(sizeof("0123456789abcdef") - 1) + l);
            i += 2;
        } else {
            out[j++] = s[i];
        }
    }
    if (j == 0 || out[j - 1] != '/') out[j++] = '/';
    memcpy(out + j, PDNN_BOARD_NAME, sizeof(PDNN_BOARD_NAME));
    return out;
}

/* the bytes of a whole file; NULL with a message */
static unsigned char *read_file(const char *path, size_t *size, char *msg, int len)
{
    FILE *fh = fopen(path, "rb");
    unsigned char *buf;
    long n;
    if (!fh) {
        snprintf(msg, (size_t)len, "the board resource %s cannot be opened (missing?)", path);
        return NULL;
    }
    if (fseek(fh, 0, SEEK_END) != 0 || (n = ftell(fh)) < 0 || fseek(fh, 0, SEEK_SET) != 0) {
        snprintf(msg, (size_t)len, "the board resource %s cannot be read", path);
        fclose(fh);
        return NULL;
    }
    buf = (unsigned char *)malloc(n > 0 ? (size_t)n : 1u);
    if (!buf) {
        snprintf(msg, (size_t)len, "out of memory reading the board resource %s (%ld bytes)", path, n);
        fclose(fh);
        return NULL;
    }
    if (fread(buf, 1, (size_t)n, fh) != (size_t)n) {
        snprintf(msg, (size_t)len, "the board resource %s cannot be read", path);
        free(buf);
        fclose(fh);
        return NULL;
    }
    fclose(fh);
    *size = (size_t)n;
    return buf;
}

/* the header's fields (pdnn_constants.h: PDNN_BOARD_HEADER_FIELDS) */
#define PDNN_HEADER_MEMBER(name, ctype) ctype name;
typedef struct {
    PDNN_BOARD_HEADER_FIELDS(PDNN_HEADER_MEMBER)
} BoardHeader;
#undef PDNN_HEADER_MEMBER

/* Check the bytes of a board resource and fill b; PDNN_OK or PDNN_ERROR with a message. */
static int parse(PdnnBoard *b, const unsigned char *p, size_t size, const char *path, uint32_t want, char *msg,
                 int len)
{
    BoardHeader h;
    size_t at = 0, body, i;
    uint32_t crc;
    if (size < (size_t)PDNN_BOARD_HEADER_BYTES + sizeof(uint64_t)) {
        snprintf(msg, (size_t)len, "the board resource %s is truncated (%lu bytes, shorter than its header)", path,
                 (unsigned long)size);
        return PDNN_ERROR;
    }
#define PDNN_HEADER_READ(name, ctype)                                                        \
    if (sizeof(ctype) == sizeof(uint64_t)) RD_U64(h.name, p + at) else RD_U32(h.name, p + at) \
    at += sizeof(ctype);
    PDNN_BOARD_HEADER_FIELDS(PDNN_HEADER_READ)
#undef PDNN_HEADER_READ
    if (h.magic != (uint32_t)PDNN_BOARD_MAGIC || h.version != (uint32_t)PDNN_BOARD_VERSION
        || h.header_bytes != (uint32_t)PDNN_BOARD_HEADER_BYTES || at != (size_t)PDNN_BOARD_HEADER_BYTES) {
        snprintf(msg, (size_t)len, "%s is not a board resource of this version (magic %#lx, version %lu; "
                 "expected %#lx, %lu)", path, (unsigned long)h.magic, (unsigned long)h.version,
                 (unsigned long)PDNN_BOARD_MAGIC, (unsigned long)PDNN_BOARD_VERSION);
        return PDNN_ERROR;
    }
    if (h.k < 1 || h.k > PDNN_K_MAX || h.n > h.k || h.npar != (uint32_t)P_NPAR || h.nroles != (uint32_t)PDNN_NROLES
        || h.nxi != (uint64_t)PDNN_NXI((uint64_t)h.k) || h.has_start > 1) {
        snprintf(msg, (size_t)len, "the board resource %s does not match this FMU (k = %lu, n = %lu, %lu parameters, "
                 "%lu summer roles, %llu draws; expected %d parameters, %d roles, %lu draws)", path,
                 (unsigned long)h.k, (unsigned long)h.n, (unsigned long)h.npar, (unsigned long)h.nroles,
                 (unsigned long long)h.nxi, P_NPAR, PDNN_NROLES,
                 (unsigned long)(h.k <= PDNN_K_MAX ? PDNN_NXI((unsigned long)h.k) : 0));
        return PDNN_ERROR;
    }
    body = at;
#define PDNN_FIELD_SIZE(name, ctype, count) body += (count) * sizeof(ctype);
    PDNN_BOARD_FIELDS(PDNN_FIELD_SIZE, h.k, h.nroles, h.npar, h.nxi)
#undef PDNN_FIELD_SIZE
    if (h.total_bytes != body + sizeof(uint64_t) || size != body + sizeof(uint64_t)) {
        snprintf(msg, (size_t)len, "the board resource %s is %s (%lu bytes; its header says %llu, its sizes %lu)",
                 path, size < body + sizeof(uint64_t) ? "truncated" : "of the wrong size", (unsigned long)size,
                 (unsigned long long)h.total_bytes, (unsigned long)(body + sizeof(uint64_t)));
        return PDNN_ERROR;
    }
    RD_U32(crc, p + body)
    if (crc != crc32_of(p, body)) {
        snprintf(msg, (size_t)len, "the board resource %s is corrupted (its CRC-32 does not match)", path);
        return PDNN_ERROR;
    }
    if (crc != want) {
        snprintf(msg, (size_t)len, "the board resource %s is not this FMU's (CRC-32 %#lx; exported with %#lx)", path,
                 (unsigned long)crc, (unsigned long)want);
        return PDNN_ERROR;
    }
    if (pdnn_board_alloc(b, (int)h.k, (int)h.n, msg, len) != PDNN_OK) return PDNN_ERROR;
#define PDNN_FIELD_READ(name, ctype, count) \
    rd_array(b->name, p + at, (count), sizeof(ctype)); \
    at += (count) * sizeof(ctype);
    PDNN_BOARD_FIELDS(PDNN_FIELD_READ, h.k, h.nroles, h.npar, h.nxi)
#undef PDNN_FIELD_READ
    for (i = 0; i < (size_t)h.k * h.k; i++)
        if (b->maskA[i] > 1 || b->maskB[i] > 1 || (i < h.k && (b->hasMd[i] > 1 || b->hasMTe[i] > 1))) {
            snprintf(msg, (size_t)len, "the board resource %s is invalid (a mask entry is neither 0 nor 1)", path);
            pdnn_board_free(b);
            return PDNN_ERROR;
        }
    b->seed = h.seed;
    b->has_start = (int)h.has_start;
    pdnn_board_finish(b);
    return PDNN_OK;
}

int pdnn_board_load(PdnnBoard *b, const char *location, int is_uri, uint32_t crc, char *msg, int len)
{
    char *path;
    unsigned char *bytes;
    size_t size = 0;
    int st;
    memset(b, 0, sizeof(*b));
    if (!location || !*location) {
        snprintf(msg, (size_t)len, "no resource location: the board resource %s is needed", PDNN_BOARD_NAME);
        return PDNN_ERROR;
    }
    path = resource_file(location, is_uri, msg, len);
    if (!path) return PDNN_ERROR;
    bytes = read_file(path, &size, msg, len);
    if (!bytes) {
        free(path);
        return PDNN_ERROR;
    }
    st = parse(b, bytes, size, path, crc, msg, len);
    free(bytes);
    free(path);
    return st;
}

int pdnn_token_check(const char *token, uint32_t *crc, char *msg, int len)
{
    static const char build[] = PDNN_BUILD_ID; /* the build id's hexadecimal digits */
    static const int digits[PDNN_TOKEN_NGROUPS] = PDNN_TOKEN_GROUP_DIGITS;
    const char *at[PDNN_TOKEN_NGROUPS]; /* where each group starts in the token */
    const char *p = token;
    size_t used = 0;
    uint32_t c = 0;
    int g, i, ok = token && *p++ == '{';
    for (g = 0; ok && g < PDNN_TOKEN_NGROUPS; g++) {
        at[g] = p;
        for (i = 0; ok && i < digits[g]; i++, p++) ok = hexval(*p) >= 0 && !(*p >= 'A' && *p <= 'F');
        if (ok) ok = *p++ == (g + 1 < PDNN_TOKEN_NGROUPS ? '-' : '}');
    }
    if (ok) ok = *p == '\0';
    if (!ok) {
        snprintf(msg, (size_t)len, "token %s is not one of a pdnn-circuit FMU ({8-4-4-4-12 lowercase hex digits})",
                 token ? token : "(null)");
        return PDNN_ERROR;
    }
    for (g = PDNN_TOKEN_BUILD_GROUP; ok && g < PDNN_TOKEN_BUILD_GROUP + PDNN_TOKEN_BUILD_GROUPS; g++) {
        ok = used + (size_t)digits[g] < sizeof(build) && strncmp(at[g], build + used, (size_t)digits[g]) == 0;
        used += (size_t)digits[g];
    }
    if (!ok || used + 1 != sizeof(build)) {
        snprintf(msg, (size_t)len, "token %s does not match this binary (build %s)", token, build);
        return PDNN_ERROR;
    }
    for (i = 0; i < digits[PDNN_TOKEN_CRC_GROUP]; i++) /* base sixteen, as hexval */
        c = c * (uint32_t)(sizeof("0123456789abcdef") - 1) + (uint32_t)hexval(at[PDNN_TOKEN_CRC_GROUP][i]);
    *crc = c;
    return PDNN_OK;
}
