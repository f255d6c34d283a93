/* Test-only shim of bcryptprimitives.dll for running the FMU's win64 DLL
 * under wine 8.0 (Debian's), which lacks this DLL. Never shipped: the FMU
 * targets Windows 10 and later, which have it.
 *
 * Why: Rust's standard library (1.78 and later) takes its random numbers
 * (the keys of HashMap's RandomState) from bcryptprimitives.dll's
 * ProcessPrng, so the DLL imports it. This shim gives the same bytes'
 * meaning (cryptographically random) through RtlGenRandom, exported by
 * advapi32.dll as SystemFunction036, which wine has.
 *
 * Built by tests/cross/run.sh:
 *   x86_64-w64-mingw32-gcc -shared -o bcryptprimitives.dll \
 *     tests/cross/shims/bcryptprimitives.c tests/cross/shims/bcryptprimitives.def -ladvapi32
 * and put next to the test host's .exe (the DLL search finds it there). */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length); /* RtlGenRandom, advapi32 */

/* Fills data with len random bytes; TRUE (ProcessPrng never fails). */
BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T len) {
    while (len > 0) {
        ULONG chunk = len > 0x10000000 ? 0x10000000 : (ULONG)len;
        if (!SystemFunction036(data, chunk)) return FALSE;
        data += chunk;
        len -= chunk;
    }
    return TRUE;
}
