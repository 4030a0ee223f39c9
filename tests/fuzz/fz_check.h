/* FZ_CHECK: an invariant of the code under test. A broken one prints the condition and aborts, so
 * that libFuzzer keeps the input as a crash (and a CMocka test using the same checks fails). */
#ifndef FZ_CHECK_H
#define FZ_CHECK_H

#ifdef __cplusplus
extern "C" {
#endif

void fz_fail(const char *what, const char *file, int line);
#define FZ_CHECK(cond) ((cond) ? (void)0 : fz_fail(#cond, __FILE__, __LINE__))

#ifdef __cplusplus
}
#endif

#endif
