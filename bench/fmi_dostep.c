/* Cost of fmi2DoStep through the FMI 2.0 C API and of fmi3DoStep
 * through the FMI 3.0 one. dlopens the GearPair shared library,
 * instantiates it at its start values (the paper's operating point: T_in
 * 2340.7 N m, T_load balanced, every random source on) and times DoStep at
 * the communication steps given on the command line.
 *
 * usage: fmi_dostep API LIB GUID VR_H SOLVER_H time T H1 [H2 ...]   wall clock, T s simulated per H
 *        fmi_dostep API LIB GUID VR_H SOLVER_H count N H            N DoSteps of H (for callgrind)
 *        fmi_dostep API LIB GUID VR_H SOLVER_H mem N                resident memory per instance
 * API is 2 (fmi2*, GUID the FMI 2.0 GUID) or 3 (fmi3*, GUID the FMI 3.0
 * instantiation token; no intermediate-update callback, as a plain host).
 * VR_H is the value reference of the parameter solver.h, set to SOLVER_H [s]
 * before initialisation (the core benchmarks run at the paper's 2e-6 s).
 *
 * Prints, per H: ns per DoStep and ns per RK4 step (H/h steps per DoStep).
 * The overhead beyond the integration is worked out by bench/run.sh from
 * the largest H (whose per-step cost is the integration's alone).
 */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef void *fmi2Component;
typedef int fmi2Status;
typedef int fmi2Boolean;
typedef void (*logger_t)(void *, const char *, fmi2Status, const char *, const char *, ...);
typedef struct {
    logger_t logger;
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, fmi2Status);
    void *componentEnvironment;
} fmi2CallbackFunctions;

static void logger(void *env, const char *name, fmi2Status st, const char *cat, const char *msg, ...) {
    (void)env;
    if (st > 1) {
        va_list ap;
        va_start(ap, msg);
        fprintf(stderr, "[%s %d %s] ", name, st, cat);
        vfprintf(stderr, msg, ap);
        fprintf(stderr, "\n");
        va_end(ap);
    }
}

static int api = 2;
/* FMI 3.0 */
static void *(*Instantiate3)(const char *, const char *, const char *, _Bool, _Bool, _Bool, _Bool, const unsigned *, size_t, void *, void *, void *);
static int (*EnterInit3)(void *, _Bool, double, double, _Bool, double);
static int (*DoStep3)(void *, double, double, _Bool, _Bool *, _Bool *, _Bool *, double *);
static int (*SetFloat64)(void *, const unsigned *, size_t, const double *, size_t);
/* FMI 2.0 */
static fmi2Component (*Instantiate)(const char *, int, const char *, const char *, const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
static fmi2Status (*SetupExperiment)(fmi2Component, fmi2Boolean, double, double, fmi2Boolean, double);
static fmi2Status (*EnterInit)(fmi2Component);
static fmi2Status (*ExitInit)(fmi2Component);
static fmi2Status (*DoStep)(fmi2Component, double, double, fmi2Boolean);
static fmi2Status (*SetReal)(fmi2Component, const unsigned *, size_t, const double *);
static unsigned vr_h;
static double solver_h;
static void (*FreeInstance)(fmi2Component);

static void *sym(void *lib, const char *name) {
    void *p = dlsym(lib, name);
    if (!p) { fprintf(stderr, "missing %s\n", name); exit(1); }
    return p;
}

static fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};

static fmi2Component make(const char *guid) {
    int bad;
    fmi2Component c;
    if (api == 3) {
        c = Instantiate3("bench", guid, "/tmp/", 0, 0, 0, 0, NULL, 0, NULL, NULL, NULL);
        bad = !c || SetFloat64(c, &vr_h, 1, &solver_h, 1) || EnterInit3(c, 0, 0.0, 0.0, 0, 0.0) || ExitInit(c);
    } else {
        c = Instantiate("bench", 1, guid, NULL, &cb, 0, 0);
        bad = !c || SetReal(c, &vr_h, 1, &solver_h) || SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) || EnterInit(c) || ExitInit(c);
    }
    if (bad) {
        fprintf(stderr, "instantiation failed\n");
        exit(1);
    }
    return c;
}

/* One DoStep of the interface under test. */
static int do_step(fmi2Component c, double t, double H) {
    if (api == 3) {
        _Bool ev, term, early;
        double last;
        return DoStep3(c, t, H, 1, &ev, &term, &early, &last);
    }
    return DoStep(c, t, H, 1);
}

static long rss_kb(void) {
    long pages = 0, rss = 0;
    FILE *f = fopen("/proc/self/statm", "r");
    if (f && fscanf(f, "%ld %ld", &pages, &rss) != 2) rss = 0;
    if (f) fclose(f);
    return rss * 4;
}

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* n DoSteps of H from t = 0; the host's time is i * H (no accumulated round-off). */
static double run(const char *guid, long n, double H) {
    fmi2Component c = make(guid);
    double t0 = now();
    for (long i = 0; i < n; i++) {
        if (do_step(c, i * H, H)) { fprintf(stderr, "DoStep failed\n"); exit(1); }
    }
    double dt = now() - t0;
    FreeInstance(c);
    return dt;
}

int main(int argc, char **argv) {
    if (argc < 8) { fprintf(stderr, "usage: fmi_dostep API LIB GUID VR_H SOLVER_H time T H... | count N H | mem N\n"); return 2; }
    api = atoi(argv[1]);
    argv++;
    argc--;
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { fprintf(stderr, "%s\n", dlerror()); return 1; }
    if (api == 3) {
        Instantiate3 = sym(lib, "fmi3InstantiateCoSimulation");
        EnterInit3 = sym(lib, "fmi3EnterInitializationMode");
        ExitInit = sym(lib, "fmi3ExitInitializationMode");
        DoStep3 = sym(lib, "fmi3DoStep");
        SetFloat64 = sym(lib, "fmi3SetFloat64");
        FreeInstance = sym(lib, "fmi3FreeInstance");
    } else {
        Instantiate = sym(lib, "fmi2Instantiate");
        SetupExperiment = sym(lib, "fmi2SetupExperiment");
        EnterInit = sym(lib, "fmi2EnterInitializationMode");
        ExitInit = sym(lib, "fmi2ExitInitializationMode");
        DoStep = sym(lib, "fmi2DoStep");
        SetReal = sym(lib, "fmi2SetReal");
        FreeInstance = sym(lib, "fmi2FreeInstance");
    }
    const char *guid = argv[2];
    vr_h = (unsigned)atol(argv[3]);
    solver_h = atof(argv[4]);
    argv += 2;
    argc -= 2;
    if (!strcmp(argv[3], "mem")) {
        long n = atol(argv[4]);
        fmi2Component *cs = calloc(n, sizeof *cs);
        cs[0] = make(guid);  /* first instance: lazy library set-up */
        long before = rss_kb();
        for (long i = 1; i < n; i++) cs[i] = make(guid);
        long after = rss_kb();
        printf("fmu_instance_bytes %.0f\n", 1024.0 * (after - before) / (n - 1));
        for (long i = 0; i < n; i++) FreeInstance(cs[i]);
        return 0;
    }
    if (!strcmp(argv[3], "count")) {
        run(guid, atol(argv[4]), atof(argv[5]));
        return 0;
    }
    double T = atof(argv[4]);
    int nh = argc - 5;
    /* Interleave the communication steps over repetitions, keep the best. */
    double best[16];
    for (int j = 0; j < nh && j < 16; j++) best[j] = 1e30;
    for (int rep = 0; rep < 5; rep++) {
        for (int j = 0; j < nh && j < 16; j++) {
            double H = atof(argv[5 + j]);
            long n = (long)(T / H + 0.5);
            double dt = run(guid, n, H) / n;
            if (dt < best[j]) best[j] = dt;
        }
    }
    for (int j = 0; j < nh && j < 16; j++) printf("dostep_ns %s %.1f\n", argv[5 + j], 1e9 * best[j]);
    return 0;
}
