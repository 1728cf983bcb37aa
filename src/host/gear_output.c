/* gear_output.c - see gear_output.h. */
#define _POSIX_C_SOURCE 200809L
#include "gear_output.h"

#include <stdlib.h>
#include <unistd.h>

FILE *gear_output_open(const char *path, char *tmp, size_t len)
{
    FILE *f;
    int fd;
    snprintf(tmp, len, "%s.tmp.XXXXXX", path);
    fd = mkstemp(tmp);
    if (fd < 0) {
        return NULL;
    }
    f = fdopen(fd, "w");
    if (f == NULL) {
        close(fd);
        unlink(tmp);
    }
    return f;
}

int gear_output_finish(FILE *f, const char *tmp, const char *path, int ok)
{
    int bad = ferror(f) || fflush(f) != 0 || fsync(fileno(f)) != 0;
    bad |= fclose(f) != 0;
    if (!ok || bad) {
        unlink(tmp);
        return bad ? -1 : 0;
    }
    if (rename(tmp, path) != 0) {
        unlink(tmp);
        return -1;
    }
    return 0;
}
