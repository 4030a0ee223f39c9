/* The image has no heap (no malloc, by rule): newlib's printf family links malloc for the cases
 * that grow a buffer (asprintf), which the firmware never uses. Any attempt fails here. */
#include <errno.h>
#include <stdint.h>

void *_sbrk(intptr_t increment);
void *_sbrk(intptr_t increment)
{
    (void)increment;
    errno = ENOMEM;
    return (void *)-1;
}
