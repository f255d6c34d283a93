/* What the C test hosts share: the FMI 2.0 and FMI 3.0 function types a
 * host calls through, and the loader of the FMU's library (dlopen/dlsym,
 * LoadLibraryA/GetProcAddress under _WIN32). Header-only, included by
 * tests/valgrind/lifecycle.c and tests/cross/host.c; no build of its own.
 *
 * The types are written out here (not the standard's headers, which the
 * repository does not carry) with the ABI of fmi2TypesPlatform.h and
 * fmi3PlatformTypes.h: fmi2Boolean and fmi2Integer are int, fmi3Boolean is
 * bool (_Bool), value references are unsigned int (fmi3: uint32_t), sizes
 * are size_t. Statuses are returned as int: fmi2OK/fmi3OK 0, Warning 1,
 * Discard 2, Error 3, Fatal 4, fmi2Pending 5. */
#ifndef GEARPAIR_FMI_HOST_H
#define GEARPAIR_FMI_HOST_H

#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>

#ifdef _WIN32
#define WIN32_LEAN_AND_MEAN
#include <windows.h>
#else
#include <dlfcn.h>
#endif

typedef void *Comp;
typedef unsigned Vr;

/* ---- FMI 2.0 ---- */

typedef void (*Logger2)(void *env, const char *instance, int status, const char *category, const char *message, ...);
typedef struct {
    Logger2 logger;
    void *alloc, *free, *step_finished, *env;
} Callbacks;
typedef Comp (*Inst)(const char *name, int fmu_type, const char *guid, const char *resources, const Callbacks *cb,
                     int visible, int logging_on);
typedef int (*Setup)(Comp, int tol_defined, double tol, double start, int stop_defined, double stop);
typedef int (*Plain)(Comp);
typedef void (*FreeInst)(Comp);
typedef int (*DoStep)(Comp, double current, double h, int no_prior_state);
typedef int (*Logging)(Comp, int on, size_t n, const char *const categories[]);
typedef int (*GetR)(Comp, const Vr *, size_t, double *);
typedef int (*SetR)(Comp, const Vr *, size_t, const double *);
typedef int (*GetI)(Comp, const Vr *, size_t, int *);
typedef int (*SetI)(Comp, const Vr *, size_t, const int *);
typedef int (*InDer)(Comp, const Vr *, size_t, const int *order, const double *);
typedef int (*OutDer)(Comp, const Vr *, size_t, const int *order, double *);
typedef int (*StatusOf)(Comp, int kind, int *);
typedef int (*RealStatusOf)(Comp, int kind, double *);

/* ---- FMU states (both interfaces: fmi2Byte is char, fmi3Byte uint8_t,
 * byte pointers of the same ABI) ---- */

typedef int (*GetState)(Comp, void **);
typedef int (*SetState)(Comp, void *);
typedef int (*Size)(Comp, void *, size_t *);
typedef int (*Ser)(Comp, void *, void *, size_t);
typedef int (*DeSer)(Comp, const void *, size_t, void **);

/* ---- FMI 3.0 ---- */

typedef void (*Logger3)(void *env, int status, const char *category, const char *message);
typedef void (*Update3)(void *env, double t, _Bool set_requested, _Bool get_allowed, _Bool step_finished,
                        _Bool can_return_early, _Bool *early_requested, double *early_time);
typedef Comp (*Inst3)(const char *name, const char *token, const char *resources, _Bool visible, _Bool logging_on,
                      _Bool event_mode_used, _Bool early_return_allowed, const Vr *required, size_t n_required,
                      void *env, Logger3 log, Update3 update);
typedef int (*Enter3)(Comp, _Bool tol_defined, double tol, double start, _Bool stop_defined, double stop);
typedef int (*DoStep3)(Comp, double current, double h, _Bool no_set_prior, _Bool *event_needed, _Bool *terminate,
                       _Bool *early, double *last);
typedef int (*Logging3)(Comp, _Bool on, size_t n, const char *const categories[]);
typedef int (*GetF64)(Comp, const Vr *, size_t, double *, size_t);
typedef int (*SetF64)(Comp, const Vr *, size_t, const double *, size_t);
typedef int (*GetI32)(Comp, const Vr *, size_t, int *, size_t);
typedef int (*SetI32)(Comp, const Vr *, size_t, const int *, size_t);
typedef int (*GetB3)(Comp, const Vr *, size_t, _Bool *, size_t);
typedef int (*SetB3)(Comp, const Vr *, size_t, const _Bool *, size_t);
typedef int (*OutDer3)(Comp, const Vr *, size_t, const int *order, double *, size_t);

/* ---- the loader ---- */

#ifdef _WIN32
typedef HMODULE FmiLib;
#else
typedef void *FmiLib;
#endif

/* Loads the library at path; exits 2 with the reason when it cannot. */
static FmiLib fmi_open(const char *path) {
#ifdef _WIN32
    /* LoadLibraryA wants backslashes; the DLL's own imports (the test
     * shims of tests/cross/shims) are found next to the host's .exe. */
    char buf[4096];
    size_t i = 0;
    for (; path[i] && i + 1 < sizeof buf; i++) buf[i] = path[i] == '/' ? '\\' : path[i];
    buf[i] = 0;
    FmiLib h = LoadLibraryA(buf);
    if (!h) {
        fprintf(stderr, "LoadLibraryA(%s): error %lu\n", buf, (unsigned long)GetLastError());
        exit(2);
    }
#else
    FmiLib h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        fprintf(stderr, "dlopen: %s\n", dlerror());
        exit(2);
    }
#endif
    return h;
}

/* Unloads a library fmi_open loaded; 0 when it could. */
static inline int fmi_close(FmiLib h) {
#ifdef _WIN32
    return FreeLibrary(h) ? 0 : 1;
#else
    return dlclose(h) ? 1 : 0;
#endif
}

/* The exported function name of h; exits 2 when it is missing. */
static void *fmi_sym(FmiLib h, const char *name) {
#ifdef _WIN32
    void *p = (void *)GetProcAddress(h, name);
#else
    void *p = dlsym(h, name);
#endif
    if (!p) {
        fprintf(stderr, "missing %s\n", name);
        exit(2);
    }
    return p;
}

#endif
