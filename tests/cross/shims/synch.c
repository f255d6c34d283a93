/* Test-only shim of api-ms-win-core-synch-l1-2-0.dll for running the FMU's
 * win64 DLL under wine 8.0 (Debian's), which lacks this API set. Never
 * shipped: Windows 8 and later resolve the API set themselves.
 *
 * Why: Rust's standard library parks threads and implements its Mutex,
 * RwLock, Once and Condvar with WaitOnAddress, WakeByAddressSingle and
 * WakeByAddressAll, which it imports from this API-set DLL. Wine implements
 * the three functions in kernelbase.dll; this DLL only forwards to them
 * (synch.def); the code here is the empty DLL entry point the forwarders
 * need to form a DLL.
 *
 * Measured with Debian's wine 8.0~repack-4 (WINEDEBUG=+loaddll): that wine
 * resolves the API set through its own API-set schema and never loads this
 * file; the host runs without it. It is kept for wines without the schema
 * entry (on such a wine the import was found unresolved), where it is needed, and it
 * is harmless where it is not: it forwards to the same functions.
 *
 * Built by tests/cross/run.sh:
 *   x86_64-w64-mingw32-gcc -shared -o api-ms-win-core-synch-l1-2-0.dll \
 *     tests/cross/shims/synch.c tests/cross/shims/synch.def
 * and put next to the test host's .exe. */
#include <windows.h>

BOOL WINAPI DllMain(HINSTANCE dll, DWORD reason, LPVOID reserved) {
    (void)dll, (void)reason, (void)reserved;
    return TRUE;
}
