/* A portable FMI test host for GearPair's library: the same
 * source is built for linux64 (gcc), win64 (x86_64-w64-mingw32-gcc, run
 * under wine) and aarch64-linux (aarch64-linux-gnu-gcc, run under
 * qemu-aarch64), and tests/cross/run.sh compares what each prints with
 * linux64's byte for byte. Every output it reads is printed as %.17g and as
 * its 64-bit pattern in hex, every call with its status, every message the
 * FMU logs; so equal printouts mean bitwise equal results.
 *
 *   gcc -O1 -o host tests/cross/host.c -ldl      (mingw, aarch64: the same)
 *   host LIB GUID TOKEN run SEQUENCES   the FMI 2.0 and FMI 3.0 life cycles,
 *                                       the bad inputs of docs/fmi.md and a
 *                                       replay of the recorded sequences
 *   host LIB GUID TOKEN save S2 S3      N steps, FMU states serialized into
 *                                       the files S2 (FMI 2.0) and S3 (FMI
 *                                       3.0), then the run's continuation
 *   host LIB GUID TOKEN restore S2 S3   the states of such files (written on
 *                                       any platform) restored into new
 *                                       instances and the same continuation
 *   host LIB GUID TOKEN record SEED N OPS > tests/cross/sequences.txt
 *                                       N random call sequences of each
 *                                       interface, OPS calls each, with the
 *                                       statuses this library answers
 *
 * LIB is the FMU's binary, GUID the guid= of modelDescription.xml, TOKEN
 * the instantiationToken= of modelDescription-fmi3.xml. Exit 0 when every
 * expectation held, 1 when one did not (each failure is printed with FAIL),
 * 2 on a usage or load error. The expectations are the contract of
 * docs/fmi.md; the replay's are the statuses recorded on linux64. */
#define __USE_MINGW_ANSI_STDIO 1 /* C99 printf in mingw: %.17g as glibc prints it */
#include "../common/fmi_host.h"

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <string.h>
#ifdef _WIN32
#include <fcntl.h>
#include <io.h>
#endif

/* ------------------------------------------------------------------ */
/* Checks and printing                                                */
/* ------------------------------------------------------------------ */

static int checks, failures;
static int quiet; /* record mode: only the sequences go to stdout */

/* printf unless quiet. */
static void say(const char *fmt, ...) {
    va_list ap;
    if (quiet) return;
    va_start(ap, fmt);
    vprintf(fmt, ap);
    va_end(ap);
}

/* Counts a check; a failed one is printed with FAIL (stdout and stderr). */
static void check(int ok, const char *what) {
    checks++;
    if (!ok) {
        failures++;
        printf("FAIL %s\n", what);
        if (failures <= 20) fprintf(stderr, "FAIL %s\n", what);
    }
}

/* Prints a call's status and checks it is want. */
static int expect(const char *call, int st, int want) {
    char what[512];
    printf("%s -> %d\n", call, st);
    snprintf(what, sizeof what, "%s: status %d, expected %d", call, st, want);
    check(st == want, what);
    return st;
}

static uint64_t bits(double v) {
    uint64_t u;
    memcpy(&u, &v, sizeof u);
    return u;
}

static double from_bits(uint64_t u) {
    double v;
    memcpy(&v, &u, sizeof v);
    return v;
}

/* A value as %.17g and its bit pattern (non-finite ones by pattern only:
 * C libraries spell NaN differently). */
static void put(const char *label, double v) {
    if (isfinite(v))
        say("  %s = %.17g 0x%016llx\n", label, v, (unsigned long long)bits(v));
    else
        say("  %s = nonfinite 0x%016llx\n", label, (unsigned long long)bits(v));
}

/* The FMU's messages, both interfaces: printed, and the last one kept. */
static int last_log_status = -1;
static char last_log_cat[64];

static void note_log(const char *inst, int status, const char *cat, const char *msg) {
    say("  log [%s] %d %s: %s\n", inst ? inst : "(null)", status, cat ? cat : "(null)", msg ? msg : "(null)");
    last_log_status = status;
    snprintf(last_log_cat, sizeof last_log_cat, "%s", cat ? cat : "");
}

static void logger2(void *env, const char *inst, int status, const char *cat, const char *msg, ...) {
    (void)env;
    note_log(inst, status, cat, msg);
}

static void logger3(void *env, int status, const char *cat, const char *msg) { note_log((const char *)env, status, cat, msg); }

/* ------------------------------------------------------------------ */
/* The two interfaces                                                 */
/* ------------------------------------------------------------------ */

typedef int (*StringStatusOf)(Comp, int kind, const char **);
typedef int (*GetS)(Comp, const Vr *, size_t, const char **);
typedef int (*DirDer2)(Comp, const Vr *, size_t, const Vr *, size_t, const double *, double *);
typedef Comp (*InstME3)(const char *, const char *, const char *, _Bool, _Bool, void *, Logger3);
typedef int (*SetTime3)(Comp, double);
typedef int (*NDeps3)(Comp, Vr, size_t *);
typedef int (*GetF32)(Comp, const Vr *, size_t, float *, size_t);
typedef int (*GetI64)(Comp, const Vr *, size_t, int64_t *, size_t);
typedef int (*SetU8)(Comp, const Vr *, size_t, const uint8_t *, size_t);

typedef struct {
    Inst inst;
    FreeInst free_inst;
    Setup setup;
    Plain enter, exit_init, terminate, reset, cancel;
    DoStep step;
    Logging logging;
    GetR get_r;
    SetR set_r;
    GetI get_i, get_b;
    SetI set_i, set_b;
    GetS get_s;
    InDer in_der;
    OutDer out_der;
    DirDer2 dir_der;
    StatusOf status, int_status, bool_status;
    RealStatusOf real_status;
    StringStatusOf string_status;
    GetState get_state, free_state;
    SetState set_state;
    Size size;
    Ser ser;
    DeSer deser;
} Api2;

typedef struct {
    Inst3 inst;
    InstME3 inst_me;
    FreeInst free_inst;
    Enter3 enter;
    Plain exit_init, terminate, reset, enter_cfg, exit_cfg, enter_event;
    DoStep3 step;
    Logging3 logging;
    GetF64 get_f;
    SetF64 set_f;
    GetI32 get_i;
    SetI32 set_i;
    GetB3 get_b;
    SetB3 set_b;
    GetF32 get_f32;
    GetI64 get_i64;
    SetU8 set_u8;
    OutDer3 out_der;
    SetTime3 set_time;
    NDeps3 n_deps;
    GetState get_state, free_state;
    SetState set_state;
    Size size;
    Ser ser;
    DeSer deser;
} Api3;

static Api2 A2;
static Api3 A3;
static const char *GUID2, *TOKEN3;

#define LOAD(api, field, name) api.field = (void *)fmi_sym(lib, name)

static void load2(FmiLib lib) {
    LOAD(A2, inst, "fmi2Instantiate");
    LOAD(A2, free_inst, "fmi2FreeInstance");
    LOAD(A2, setup, "fmi2SetupExperiment");
    LOAD(A2, enter, "fmi2EnterInitializationMode");
    LOAD(A2, exit_init, "fmi2ExitInitializationMode");
    LOAD(A2, terminate, "fmi2Terminate");
    LOAD(A2, reset, "fmi2Reset");
    LOAD(A2, cancel, "fmi2CancelStep");
    LOAD(A2, step, "fmi2DoStep");
    LOAD(A2, logging, "fmi2SetDebugLogging");
    LOAD(A2, get_r, "fmi2GetReal");
    LOAD(A2, set_r, "fmi2SetReal");
    LOAD(A2, get_i, "fmi2GetInteger");
    LOAD(A2, set_i, "fmi2SetInteger");
    LOAD(A2, get_b, "fmi2GetBoolean");
    LOAD(A2, set_b, "fmi2SetBoolean");
    LOAD(A2, get_s, "fmi2GetString");
    LOAD(A2, in_der, "fmi2SetRealInputDerivatives");
    LOAD(A2, out_der, "fmi2GetRealOutputDerivatives");
    LOAD(A2, dir_der, "fmi2GetDirectionalDerivative");
    LOAD(A2, status, "fmi2GetStatus");
    LOAD(A2, int_status, "fmi2GetIntegerStatus");
    LOAD(A2, bool_status, "fmi2GetBooleanStatus");
    LOAD(A2, real_status, "fmi2GetRealStatus");
    LOAD(A2, string_status, "fmi2GetStringStatus");
    LOAD(A2, get_state, "fmi2GetFMUstate");
    LOAD(A2, set_state, "fmi2SetFMUstate");
    LOAD(A2, free_state, "fmi2FreeFMUstate");
    LOAD(A2, size, "fmi2SerializedFMUstateSize");
    LOAD(A2, ser, "fmi2SerializeFMUstate");
    LOAD(A2, deser, "fmi2DeSerializeFMUstate");
}

static void load3(FmiLib lib) {
    LOAD(A3, inst, "fmi3InstantiateCoSimulation");
    LOAD(A3, inst_me, "fmi3InstantiateModelExchange");
    LOAD(A3, free_inst, "fmi3FreeInstance");
    LOAD(A3, enter, "fmi3EnterInitializationMode");
    LOAD(A3, exit_init, "fmi3ExitInitializationMode");
    LOAD(A3, terminate, "fmi3Terminate");
    LOAD(A3, reset, "fmi3Reset");
    LOAD(A3, enter_cfg, "fmi3EnterConfigurationMode");
    LOAD(A3, exit_cfg, "fmi3ExitConfigurationMode");
    LOAD(A3, enter_event, "fmi3EnterEventMode");
    LOAD(A3, step, "fmi3DoStep");
    LOAD(A3, logging, "fmi3SetDebugLogging");
    LOAD(A3, get_f, "fmi3GetFloat64");
    LOAD(A3, set_f, "fmi3SetFloat64");
    LOAD(A3, get_i, "fmi3GetInt32");
    LOAD(A3, set_i, "fmi3SetInt32");
    LOAD(A3, get_b, "fmi3GetBoolean");
    LOAD(A3, set_b, "fmi3SetBoolean");
    LOAD(A3, get_f32, "fmi3GetFloat32");
    LOAD(A3, get_i64, "fmi3GetInt64");
    LOAD(A3, set_u8, "fmi3SetUInt8");
    LOAD(A3, out_der, "fmi3GetOutputDerivatives");
    LOAD(A3, set_time, "fmi3SetTime");
    LOAD(A3, n_deps, "fmi3GetNumberOfVariableDependencies");
    LOAD(A3, get_state, "fmi3GetFMUState");
    LOAD(A3, set_state, "fmi3SetFMUState");
    LOAD(A3, free_state, "fmi3FreeFMUState");
    LOAD(A3, size, "fmi3SerializedFMUStateSize");
    LOAD(A3, ser, "fmi3SerializeFMUState");
    LOAD(A3, deser, "fmi3DeserializeFMUState");
}

/* ------------------------------------------------------------------ */
/* One instance of either interface                                   */
/* ------------------------------------------------------------------ */

/* An instance: its interface (2 or 3), its handle and the host's time. */
typedef struct {
    int v;
    Comp c;
    double t;
} F;

static const Callbacks CB2 = {logger2, NULL, NULL, NULL, NULL};

enum { T_IN = 1, T_LOAD = 2, TIME = 0 };
/* Every Real output, then the two Integer ones (modelDescription.xml). */
static const Vr REAL_OUT[] = {10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 30, 31, 32, 33, 34, 35, 36,
                              37, 38, 39, 40, 50, 51, 52, 53, 54, 55, 56, 57, 58, 70};
#define N_REAL_OUT (sizeof REAL_OUT / sizeof REAL_OUT[0])
static const Vr INT_OUT[] = {59, 60};
/* The outputs with an exact first derivative (docs/fmi.md, Output derivatives). */
static const Vr DER_OUT[] = {10, 11, 13, 15, 30, 31, 50};
#define N_DER_OUT (sizeof DER_OUT / sizeof DER_OUT[0])
#define N_SNAP (N_REAL_OUT + 2 + N_DER_OUT)

static F make(int v, const char *name) {
    F f = {v, NULL, 0.0};
    if (v == 2)
        f.c = A2.inst(name, 1, GUID2, NULL, &CB2, 0, 0);
    else
        f.c = A3.inst(name, TOKEN3, NULL, 0, 0, 0, 0, NULL, 0, (void *)name, logger3, NULL);
    printf("%s(%s) -> %s\n", v == 2 ? "fmi2Instantiate" : "fmi3InstantiateCoSimulation", name, f.c ? "instance" : "NULL");
    check(f.c != NULL, "instantiation with the right GUID / token makes an instance");
    return f;
}

static int set_r(F *f, Vr vr, double x) { return f->v == 2 ? A2.set_r(f->c, &vr, 1, &x) : A3.set_f(f->c, &vr, 1, &x, 1); }
static int get_r(F *f, Vr vr, double *x) { return f->v == 2 ? A2.get_r(f->c, &vr, 1, x) : A3.get_f(f->c, &vr, 1, x, 1); }
static int set_i(F *f, Vr vr, int x) { return f->v == 2 ? A2.set_i(f->c, &vr, 1, &x) : A3.set_i(f->c, &vr, 1, &x, 1); }
static int set_b(F *f, Vr vr, int x) {
    _Bool b = x != 0;
    return f->v == 2 ? A2.set_b(f->c, &vr, 1, &x) : A3.set_b(f->c, &vr, 1, &b, 1);
}
static int reset(F *f) { return f->v == 2 ? A2.reset(f->c) : A3.reset(f->c); }
static int terminate(F *f) { return f->v == 2 ? A2.terminate(f->c) : A3.terminate(f->c); }
static void free_inst(F *f) { (f->v == 2 ? A2.free_inst : A3.free_inst)(f->c); }
static int get_state(F *f, void **s) { return (f->v == 2 ? A2.get_state : A3.get_state)(f->c, s); }
static int set_state(F *f, void *s) { return (f->v == 2 ? A2.set_state : A3.set_state)(f->c, s); }
static int free_state(F *f, void **s) { return (f->v == 2 ? A2.free_state : A3.free_state)(f->c, s); }
static int state_size(F *f, void *s, size_t *n) { return (f->v == 2 ? A2.size : A3.size)(f->c, s, n); }
static int serialize(F *f, void *s, unsigned char *b, size_t n) { return (f->v == 2 ? A2.ser : A3.ser)(f->c, s, b, n); }
static int deserialize(F *f, const unsigned char *b, size_t n, void **s) {
    return (f->v == 2 ? A2.deser : A3.deser)(f->c, b, n, s);
}

/* The FMI 3.0 spelling of an FMI 2.0 function name's start (SetReal:
 * SetFloat64, ...), or name itself. */
static const char *fmi3_name(const char *name, const char **rest) {
    static const char *const map[][2] = {
        {"GetRealOutputDerivatives", "GetOutputDerivatives"}, {"SetReal", "SetFloat64"}, {"GetReal", "GetFloat64"},
        {"SetInteger", "SetInt32"}, {"GetInteger", "GetInt32"}, {"GetFMUstate", "GetFMUState"},
        {"SetFMUstate", "SetFMUState"}, {"FreeFMUstate", "FreeFMUState"},
        {"SerializedFMUstateSize", "SerializedFMUStateSize"}, {"SerializeFMUstate", "SerializeFMUState"},
        {"DeSerializeFMUstate", "DeserializeFMUState"}};
    for (size_t i = 0; i < sizeof map / sizeof map[0]; i++) {
        size_t n = strlen(map[i][0]);
        if (strncmp(name, map[i][0], n) == 0) {
            *rest = name + n;
            return map[i][1];
        }
    }
    *rest = "";
    return name;
}

/* "fmi2" or "fmi3" and the function name (in FMI 2.0 spelling) of the
 * instance's interface, for printing; the last 8 stay valid. */
static const char *nm(F *f, const char *name) {
    static char buf[8][128];
    static int i;
    const char *rest = "";
    i = (i + 1) % 8;
    if (f->v == 3) name = fmi3_name(name, &rest);
    snprintf(buf[i], sizeof buf[i], "fmi%d%s%s", f->v, name, rest);
    return buf[i];
}

/* Initialization from start, no stop time, T_in set in Initialization
 * Mode: the instance in StepComplete / Step Mode. Prints mesh.zeta. */
static void init(F *f, double start) {
    if (f->v == 2) {
        expect(nm(f, "SetupExperiment"), A2.setup(f->c, 0, 0.0, start, 0, 0.0), 0);
        expect(nm(f, "EnterInitializationMode"), A2.enter(f->c), 0);
    } else {
        expect(nm(f, "EnterInitializationMode"), A3.enter(f->c, 0, 0.0, start, 0, 0.0), 0);
    }
    expect(nm(f, "SetReal(T_in, init mode)"), set_r(f, T_IN, 2300.0), 0);
    expect(nm(f, "ExitInitializationMode"), f->v == 2 ? A2.exit_init(f->c) : A3.exit_init(f->c), 0);
    f->t = start;
    double v = 0;
    expect(nm(f, "GetReal(mesh.zeta)"), get_r(f, 109, &v), 0);
    put("mesh.zeta", v);
}

/* Start values other than the defaults, of every type. */
static void parameters(F *f) {
    expect(nm(f, "SetInteger(seed = 42)"), set_i(f, 117, 42), 0);
    expect(nm(f, "SetReal(mesh.zeta = 0.05)"), set_r(f, 109, 0.05), 0);
    expect(nm(f, "SetReal(friction.mu0 = 0.08)"), set_r(f, 126, 0.08), 0);
    expect(nm(f, "SetReal(te.amplitude = 4e-6)"), set_r(f, 122, 4e-6), 0);
    expect(nm(f, "SetReal(mesh.backlash = 2e-4)"), set_r(f, 111, 2e-4), 0);
    expect(nm(f, "SetBoolean(contact.random = false)"), set_b(f, 120, 0), 0);
}

/* One step of h from the host's time; prints the step's answers. */
static int step(F *f, double h) {
    int st;
    printf("  %s(%.17g, %.17g)\n", nm(f, "DoStep"), f->t, h);
    if (f->v == 2) {
        st = A2.step(f->c, f->t, h, 0); /* 0: states may be set back to earlier points */
        if (st == 0) f->t += h;
    } else {
        _Bool ev = 1, term = 1, early = 1;
        double last = -1.0;
        st = A3.step(f->c, f->t, h, 0, &ev, &term, &early, &last);
        printf("  eventHandlingNeeded %d terminateSimulation %d earlyReturn %d\n", ev, term, early);
        put("lastSuccessfulTime", last);
        if (st == 0) {
            check(!ev && !term && !early, "fmi3DoStep without a callback: no event, no termination, no early return");
            f->t = last;
        }
    }
    return st;
}

/* Reads and prints every output and the exact derivatives; out (when not
 * NULL: N_SNAP values) gets their bit patterns. */
static void outputs(F *f, uint64_t *out) {
    double r[N_REAL_OUT], d[N_DER_OUT];
    int n[2] = {0, 0}, order[N_DER_OUT];
    for (size_t i = 0; i < N_DER_OUT; i++) order[i] = 1;
    int st_r, st_i, st_d;
    if (f->v == 2) {
        st_r = A2.get_r(f->c, REAL_OUT, N_REAL_OUT, r);
        st_i = A2.get_i(f->c, INT_OUT, 2, n);
        st_d = A2.out_der(f->c, DER_OUT, N_DER_OUT, order, d);
    } else {
        st_r = A3.get_f(f->c, REAL_OUT, N_REAL_OUT, r, N_REAL_OUT);
        st_i = A3.get_i(f->c, INT_OUT, 2, n, 2);
        st_d = A3.out_der(f->c, DER_OUT, N_DER_OUT, order, d, N_DER_OUT);
    }
    expect(nm(f, "GetReal(outputs)"), st_r, 0);
    expect(nm(f, "GetInteger(outputs)"), st_i, 0);
    expect(nm(f, "GetRealOutputDerivatives"), st_d, 0);
    char label[32];
    for (size_t i = 0; i < N_REAL_OUT; i++) {
        snprintf(label, sizeof label, "vr %u", REAL_OUT[i]);
        put(label, r[i]);
        if (out) out[i] = bits(r[i]);
    }
    printf("  vr 59 = %d\n  vr 60 = %d\n", n[0], n[1]);
    for (size_t i = 0; i < N_DER_OUT; i++) {
        snprintf(label, sizeof label, "d/dt vr %u", DER_OUT[i]);
        put(label, d[i]);
        if (out) out[N_REAL_OUT + 2 + i] = bits(d[i]);
    }
    if (out) out[N_REAL_OUT] = (uint64_t)n[0], out[N_REAL_OUT + 1] = (uint64_t)n[1];
}

/* Step sizes: on the 10 us grid, off it, below it, several grid steps. */
static const double H[] = {1e-4, 1e-5, 3.7e-5, 2.5e-4, 1.3e-6, 1e-3, 4.2e-5, 7.77e-5};
#define N_H (sizeof H / sizeof H[0])

/* Steps k = from .. to-1 of the schedule: inputs set between steps, step
 * k of H[k % N_H], the outputs printed; snap gets (to - from) snapshots. */
static void run_steps(F *f, int from, int to, uint64_t *snap) {
    for (int k = from; k < to; k++) {
        printf("step %d\n", k);
        expect(nm(f, "SetReal(T_in)"), set_r(f, T_IN, 2340.7 + 25.0 * (k % 5)), 0);
        expect(nm(f, "SetReal(T_load)"), set_r(f, T_LOAD, 1814.879928 - 10.0 * (k % 3)), 0);
        if (f->v == 2 && k % 4 == 2) {
            int order = 1;
            double slope = 4.0e5;
            const Vr vr = T_IN;
            expect("fmi2SetRealInputDerivatives(T_in, 1, 4e5)", A2.in_der(f->c, &vr, 1, &order, &slope), 0);
        }
        expect(nm(f, "DoStep"), step(f, H[k % N_H]), 0);
        outputs(f, snap ? snap + (size_t)(k - from) * N_SNAP : NULL);
    }
}

static int same(const uint64_t *a, const uint64_t *b, int steps) {
    return memcmp(a, b, (size_t)steps * N_SNAP * sizeof *a) == 0;
}

/* ------------------------------------------------------------------ */
/* Life cycles                                                        */
/* ------------------------------------------------------------------ */

enum { K0 = 3, K1 = 9 };

/* Restores s, reruns steps K0..K1 and checks they equal ref bitwise. */
static void replay_from(F *f, void *s, double t, const uint64_t *ref, const char *what) {
    uint64_t again[(K1 - K0) * N_SNAP];
    expect(nm(f, "SetFMUstate"), set_state(f, s), 0);
    f->t = t;
    run_steps(f, K0, K1, again);
    check(same(ref, again, K1 - K0), what);
}

/* Get, set, serialize, deserialize and free FMU states; ref is the run
 * K0..K1 after the state's point. */
static void states(F *f, void *s, double t, const uint64_t *ref) {
    replay_from(f, s, t, ref, "a restored FMU state replays the run bitwise");
    size_t n = 0;
    expect(nm(f, "SerializedFMUstateSize"), state_size(f, s, &n), 0);
    printf("  serialized size %u\n", (unsigned)n);
    unsigned char *buf = malloc(n);
    void *copy = NULL;
    expect(nm(f, "SerializeFMUstate"), serialize(f, s, buf, n), 0);
    expect(nm(f, "DeSerializeFMUstate"), deserialize(f, buf, n, &copy), 0);
    free(buf);
    expect(nm(f, "FreeFMUstate(original)"), free_state(f, &s), 0);
    check(s == NULL, "FreeFMUstate sets the pointer to NULL");
    replay_from(f, copy, t, ref, "a deserialized FMU state replays the run bitwise");
    expect(nm(f, "FreeFMUstate(copy)"), free_state(f, &copy), 0);
}

/* Parameters, inputs, steps of several sizes, FMU states, Reset and a
 * rerun that equals the first run bitwise. */
static void life_cycle(int v) {
    printf("\n== FMI %d.0 life cycle\n", v);
    F f = make(v, v == 2 ? "life2" : "life3");
    if (!f.c) return;
    uint64_t first[K1 * N_SNAP], again[K1 * N_SNAP];
    parameters(&f);
    init(&f, 0.0);
    double zeta = 0;
    get_r(&f, 109, &zeta);
    check(zeta == 0.05, "a parameter reads back as set");
    run_steps(&f, 0, K0, first);
    void *s = NULL;
    expect(nm(&f, "GetFMUstate"), get_state(&f, &s), 0);
    double t = f.t;
    run_steps(&f, K0, K1, first + K0 * N_SNAP);
    states(&f, s, t, first + K0 * N_SNAP);
    expect(nm(&f, "Reset"), reset(&f), 0);
    parameters(&f);
    init(&f, 0.0);
    run_steps(&f, 0, K1, again);
    check(same(first, again, K1), "after Reset the same run gives bitwise the same outputs");
    expect(nm(&f, "Terminate"), terminate(&f), 0);
    free_inst(&f);
}

/* The intermediate-update callback: prints pinion.omega at every grid
 * point, sets T_in on a ramp when asked, asks once to stop at 5e-5 s. */
static Comp upd_inst;
static int upd_calls, upd_asked;
static void on_update(void *env, double t, _Bool set, _Bool get, _Bool fin, _Bool can, _Bool *req, double *t_r) {
    const Vr omega = 11, t_in = T_IN;
    double v = 0.0, u = 2340.7 + 1e6 * t;
    (void)env;
    upd_calls++;
    printf("  update t %.17g set %d get %d finished %d canReturnEarly %d\n", t, set, get, fin, can);
    if (get) {
        expect("  fmi3GetFloat64(pinion.omega) in the callback", A3.get_f(upd_inst, &omega, 1, &v, 1), 0);
        put("pinion.omega", v);
    }
    if (set) expect("  fmi3SetFloat64(T_in) in the callback", A3.set_f(upd_inst, &t_in, 1, &u, 1), 0);
    if (can && t > 2e-5 && !upd_asked) {
        *req = 1;
        *t_r = 5e-5;
        upd_asked = 1;
    }
}

/* Steps with the callback: an early return at 5e-5 s, then on. */
static void intermediate_update(void) {
    printf("\n== FMI 3.0 intermediate update and early return\n");
    const Vr required[2] = {T_IN, 11};
    upd_inst = A3.inst("update3", TOKEN3, NULL, 0, 0, 0, 1, required, 2, (void *)"update3", logger3, on_update);
    check(upd_inst != NULL, "an instance with an intermediate-update callback is made");
    if (!upd_inst) return;
    F f = {3, upd_inst, 0.0};
    init(&f, 0.0);
    _Bool ev, term, early;
    double last = -1;
    expect("fmi3DoStep(0, 1e-4) with the callback", A3.step(upd_inst, 0.0, 1e-4, 0, &ev, &term, &early, &last), 0);
    put("lastSuccessfulTime", last);
    check(early && last == 5e-5, "the step returns early at the time the callback asked for");
    printf("  %d callbacks\n", upd_calls);
    outputs(&f, NULL);
    expect("fmi3DoStep(5e-5, 3.7e-5) with the callback", A3.step(upd_inst, last, 3.7e-5, 0, &ev, &term, &early, &last), 0);
    put("lastSuccessfulTime", last);
    check(!early, "no early return when the callback asks for none");
    outputs(&f, NULL);
    A3.free_inst(upd_inst);
}

/* ------------------------------------------------------------------ */
/* FMU states across platforms                                        */
/* ------------------------------------------------------------------ */

enum { N_SAVE = 6, N_CONT = 12 };

static void write_file(const char *path, const unsigned char *b, size_t n) {
    FILE *fp = fopen(path, "wb");
    check(fp && fwrite(b, 1, n, fp) == n && fclose(fp) == 0, "the serialized state is written to its file");
}

static unsigned char *read_file(const char *path, size_t *n) {
    FILE *fp = fopen(path, "rb");
    unsigned char *b = NULL;
    *n = 0;
    if (!fp) return NULL;
    fseek(fp, 0, SEEK_END);
    long len = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    b = malloc(len > 0 ? (size_t)len : 1);
    *n = fread(b, 1, (size_t)len, fp);
    fclose(fp);
    return b;
}

/* N_SAVE steps, the state into path, then the continuation to N_CONT. */
static void save(int v, const char *path) {
    printf("\n== FMI %d.0 state saved after %d steps\n", v, N_SAVE);
    F f = make(v, v == 2 ? "save2" : "save3");
    if (!f.c) return;
    parameters(&f);
    init(&f, 0.0);
    run_steps(&f, 0, N_SAVE, NULL);
    void *s = NULL;
    size_t n = 0;
    expect(nm(&f, "GetFMUstate"), get_state(&f, &s), 0);
    expect(nm(&f, "SerializedFMUstateSize"), state_size(&f, s, &n), 0);
    unsigned char *b = malloc(n);
    expect(nm(&f, "SerializeFMUstate"), serialize(&f, s, b, n), 0);
    write_file(path, b, n);
    free(b);
    printf("== FMI %d.0 continuation\n", v);
    run_steps(&f, N_SAVE, N_CONT, NULL);
    free_inst(&f);
}

/* The host's time of a restored instance: the FMU's time. */
static double fmu_time(F *f) {
    double t = -1.0;
    if (f->v == 2)
        expect("fmi2GetRealStatus(fmi2LastSuccessfulTime)", A2.real_status(f->c, 2, &t), 0);
    else
        expect("fmi3GetFloat64(time)", get_r(f, TIME, &t), 0);
    put("time", t);
    return t;
}

/* A new instance restores the state in path and continues to N_CONT. */
static void restore(int v, const char *path) {
    printf("\n== FMI %d.0 state restored\n", v);
    size_t n = 0;
    unsigned char *b = read_file(path, &n);
    check(b != NULL, "the serialized state's file is read");
    F f = make(v, v == 2 ? "save2" : "save3");
    if (!b || !f.c) return;
    void *s = NULL;
    expect(nm(&f, "DeSerializeFMUstate"), deserialize(&f, b, n, &s), 0);
    free(b);
    expect(nm(&f, "SetFMUstate"), set_state(&f, s), 0);
    f.t = fmu_time(&f);
    printf("== FMI %d.0 continuation\n", v);
    run_steps(&f, N_SAVE, N_CONT, NULL);
    free_inst(&f);
}

/* ------------------------------------------------------------------ */
/* The bad inputs of docs/fmi.md                                      */
/* ------------------------------------------------------------------ */

/* Reset must bring an instance in Error back (docs/fmi.md). */
static void recovers(F *f) {
    expect(nm(f, "Reset"), reset(f), 0);
    f->t = 0.0;
}

/* Calls in states where the state machine forbids them: fmi?Error, then
 * Error is a state of its own (DoStep refused, FMU states allowed). */
static void out_of_sequence(F *f) {
    void *s = NULL;
    double x = 0;
    printf("-- calls out of sequence\n");
    expect(nm(f, "DoStep in Instantiated"), step(f, 1e-4), 3);
    expect(nm(f, "DoStep in Error"), step(f, 1e-4), 3);
    expect(nm(f, "GetFMUstate in Error"), get_state(f, &s), 0);
    expect(nm(f, "FreeFMUstate in Error"), free_state(f, &s), 0);
    recovers(f);
    expect(nm(f, "ExitInitializationMode in Instantiated"), f->v == 2 ? A2.exit_init(f->c) : A3.exit_init(f->c), 3);
    recovers(f);
    expect(nm(f, "Terminate in Instantiated"), terminate(f), 3);
    recovers(f);
    expect(nm(f, "GetReal(pinion.omega) in Instantiated"), get_r(f, 11, &x), 3);
    recovers(f);
    init(f, 0.0);
    if (f->v == 2) {
        expect("fmi2SetupExperiment in StepComplete", A2.setup(f->c, 0, 0.0, 0.0, 0, 0.0), 3);
        recovers(f);
        init(f, 0.0);
        expect("fmi2EnterInitializationMode in StepComplete", A2.enter(f->c), 3);
    } else {
        expect("fmi3EnterInitializationMode in StepMode", A3.enter(f->c, 0, 0.0, 0.0, 0, 0.0), 3);
        recovers(f);
        init(f, 0.0);
        expect("fmi3EnterConfigurationMode in StepMode", A3.enter_cfg(f->c), 3);
        recovers(f);
        init(f, 0.0);
        expect("fmi3EnterEventMode in StepMode (hasEventMode = false)", A3.enter_event(f->c), 3);
    }
    recovers(f);
    init(f, 0.0);
    expect(nm(f, "Terminate"), terminate(f), 0);
    expect(nm(f, "DoStep in Terminated"), step(f, 1e-4), 3);
    recovers(f);
    init(f, 0.0);
    expect(nm(f, "Terminate"), terminate(f), 0);
    expect(nm(f, "SetReal(T_in) in Terminated"), set_r(f, T_IN, 100.0), 3);
    recovers(f);
}

/* A refused value changes nothing: the instance goes on. */
static void refused(F *f, const char *what, int st) {
    expect(what, st, 3);
    recovers(f);
    init(f, 0.0);
}

/* Bad values during a run (Step Mode / StepComplete). */
static void bad_values(F *f) {
    const Vr t_in = T_IN, unknown = 9999, seed = 117, out12[] = {11, 12};
    double x[2] = {0, 0}, nan = NAN;
    int one = 1, two = 2;
    printf("-- bad values during a run\n");
    init(f, 0.0);
    refused(f, nm(f, "SetReal(T_in = NaN)"), set_r(f, T_IN, nan));
    refused(f, nm(f, "SetReal(T_load = inf)"), set_r(f, T_LOAD, INFINITY));
    refused(f, nm(f, "DoStep(h = -1e-4)"), step(f, -1e-4));
    refused(f, nm(f, "DoStep(h = 0)"), step(f, 0.0));
    refused(f, nm(f, "DoStep(h = NaN)"), step(f, nan));
    refused(f, nm(f, "DoStep(h = 1e300): too much work for one call"), step(f, 1e300));
    f->t = 1e-3;
    refused(f, nm(f, "DoStep(t = 1e-3, the FMU at 0)"), step(f, 1e-4));
    refused(f, nm(f, "SetReal(unknown vr 9999)"), set_r(f, unknown, 1.0));
    refused(f, nm(f, "GetReal(unknown vr 9999)"), get_r(f, unknown, x));
    refused(f, nm(f, "GetReal(seed, an Integer)"), get_r(f, seed, x));
    refused(f, nm(f, "SetReal(geometry.module) after initialization"), set_r(f, 100, 8e-3));
    refused(f, nm(f, "SetInteger(seed) after initialization"), set_i(f, 117, 3));
    refused(f, nm(f, "SetBoolean(te.random) after initialization"), set_b(f, 118, 0));
    refused(f, nm(f, "SetReal(mesh.force, an output)"), set_r(f, 51, 1.0));
    if (f->v == 2) {
        const char *s = NULL;
        refused(f, "fmi2GetReal(vr = NULL)", A2.get_r(f->c, NULL, 1, x));
        refused(f, "fmi2SetReal(value = NULL)", A2.set_r(f->c, &t_in, 1, NULL));
        refused(f, "fmi2GetString(T_in, a Real)", A2.get_s(f->c, &t_in, 1, &s));
        refused(f, "fmi2SetRealInputDerivatives(T_in, NaN)", A2.in_der(f->c, &t_in, 1, &one, &nan));
        refused(f, "fmi2SetRealInputDerivatives(T_in, order 2)", A2.in_der(f->c, &t_in, 1, &two, x));
        refused(f, "fmi2GetDirectionalDerivative: not supported", A2.dir_der(f->c, out12, 1, &t_in, 1, x, x + 1));
        refused(f, "fmi2GetRealOutputDerivatives(pinion.alpha): no exact derivative", A2.out_der(f->c, out12, 2, (int[]){1, 1}, x));
        refused(f, "fmi2GetRealOutputDerivatives(pinion.omega, order 2)", A2.out_der(f->c, out12, 1, &two, x));
        refused(f, "fmi2GetRealOutputDerivatives(T_in, not an output)", A2.out_der(f->c, &t_in, 1, &one, x));
        refused(f, "fmi2CancelStep: never a step in progress", A2.cancel(f->c));
    } else {
        const Vr time = TIME, te_random = 118;
        float x32 = 0;
        int64_t i64 = 0;
        uint8_t u8 = 1;
        _Bool e = 0, t = 0, early = 0;
        refused(f, "fmi3GetFloat64(nValues = 2 for 1 scalar)", A3.get_f(f->c, out12, 1, x, 2));
        refused(f, "fmi3SetFloat64(values = NULL, nValues = 0)", A3.set_f(f->c, &t_in, 1, NULL, 0));
        refused(f, "fmi3GetFloat64(valueReferences = NULL)", A3.get_f(f->c, NULL, 1, x, 1));
        refused(f, "fmi3SetInt32(T_in, a Float64)", A3.set_i(f->c, &t_in, 1, &one, 1));
        refused(f, "fmi3GetInt64(time): no Int64 variables", A3.get_i64(f->c, &time, 1, &i64, 1));
        refused(f, "fmi3GetFloat32(pinion.omega): no Float32 variables", A3.get_f32(f->c, out12, 1, &x32, 1));
        refused(f, "fmi3SetUInt8(te.random): no UInt8 variables", A3.set_u8(f->c, &te_random, 1, &u8, 1));
        refused(f, "fmi3SetFloat64(time): the independent variable", set_r(f, TIME, 1.0));
        refused(f, "fmi3DoStep(earlyReturn = NULL)", A3.step(f->c, 0.0, 1e-4, 0, &e, &t, NULL, x));
        refused(f, "fmi3DoStep(lastSuccessfulTime = NULL)", A3.step(f->c, 0.0, 1e-4, 0, &e, &t, &early, NULL));
        refused(f, "fmi3GetOutputDerivatives(pinion.alpha): no exact derivative", A3.out_der(f->c, out12, 2, (int[]){1, 1}, x, 2));
        refused(f, "fmi3GetOutputDerivatives(pinion.omega, order 0)", A3.out_der(f->c, out12, 1, (int[]){0}, x, 1));
        refused(f, "fmi3GetOutputDerivatives(time, not an output)", A3.out_der(f->c, &time, 1, &one, x, 1));
        refused(f, "fmi3SetDebugLogging(categories = NULL, n = 2)", A3.logging(f->c, 1, 2, NULL));
        refused(f, "fmi3SetTime: a Model Exchange function", A3.set_time(f->c, 1.0));
        size_t nd = 0;
        refused(f, "fmi3GetNumberOfVariableDependencies: none declared", A3.n_deps(f->c, 11, &nd));
    }
    recovers(f);
}

/* Parameters out of bounds, not finite, not a gear pair; bad times. */
static void bad_parameters(F *f) {
    printf("-- bad parameters and times\n");
    expect(nm(f, "SetReal(geometry.module = 1, max 0.1)"), set_r(f, 100, 1.0), 3);
    recovers(f);
    expect(nm(f, "SetInteger(pinion.z = 5, min 12)"), set_i(f, 132, 5), 3);
    recovers(f);
    expect(nm(f, "SetReal(mesh.backlash = NaN)"), set_r(f, 111, NAN), 3);
    recovers(f);
    expect(nm(f, "SetReal(geometry.ha = 0.5, in bounds)"), set_r(f, 103, 0.5), 0);
    if (f->v == 2) expect("fmi2SetupExperiment", A2.setup(f->c, 0, 0, 0, 0, 0), 0);
    int st = f->v == 2 ? A2.enter(f->c) : A3.enter(f->c, 0, 0, 0, 0, 0);
    expect(nm(f, "EnterInitializationMode: geometry.ha = 0.5 makes no gear pair"), st, 3);
    recovers(f);
    st = f->v == 2 ? A2.setup(f->c, 0, 0, 1.0, 1, 0.5) : A3.enter(f->c, 0, 0, 1.0, 1, 0.5);
    expect(f->v == 2 ? "fmi2SetupExperiment(start 1, stop 0.5)" : "fmi3EnterInitializationMode(start 1, stop 0.5)", st, 3);
    recovers(f);
    st = f->v == 2 ? A2.setup(f->c, 0, 0, 1e12, 0, 0) : A3.enter(f->c, 0, 0, 1e12, 0, 0);
    expect(f->v == 2 ? "fmi2SetupExperiment(start 1e12 s: doubles too far apart)"
                     : "fmi3EnterInitializationMode(start 1e12 s: doubles too far apart)",
           st, 3);
    recovers(f);
    st = f->v == 2 ? A2.setup(f->c, 0, 0, 0, 1, 1e-3) : A3.enter(f->c, 0, 0, 0, 1, 1e-3);
    expect(f->v == 2 ? "fmi2SetupExperiment(stop 1e-3)" : "fmi3EnterInitializationMode(stop 1e-3)", st, 0);
    if (f->v == 2) expect("fmi2EnterInitializationMode", A2.enter(f->c), 0);
    expect(nm(f, "ExitInitializationMode"), f->v == 2 ? A2.exit_init(f->c) : A3.exit_init(f->c), 0);
    expect(nm(f, "DoStep(0, 2e-3) past the stop time"), step(f, 2e-3), 3);
    recovers(f);
    f->t = 0.0;
}

/* A state that blows up: fmi?Error, the outputs of the last good point. */
static void divergence(F *f) {
    uint64_t before[N_SNAP], after[N_SNAP];
    printf("-- a diverging state\n");
    expect(nm(f, "SetReal(solver.h = 1e-3)"), set_r(f, 116, 1e-3), 0);
    expect(nm(f, "SetReal(noise.dt = 1)"), set_r(f, 129, 1.0), 0);
    init(f, 0.0);
    outputs(f, before);
    expect(nm(f, "DoStep(0, 0.05): the state diverges"), step(f, 0.05), 3);
    outputs(f, after);
    check(same(before, after, 1), "a diverged step keeps the outputs of the last good point");
    recovers(f);
}

/* FMU states that are not the instance's own; damaged serialized bytes. */
static void bad_states(F *f, F *other, F *x) {
    void *s = NULL, *mine = NULL, *theirs = NULL, *copy = NULL;
    int not_a_state = 0;
    size_t n = 0;
    printf("-- bad FMU states\n");
    init(f, 0.0);
    init(other, 0.0);
    expect(nm(f, "GetFMUstate"), get_state(f, &mine), 0);
    expect(nm(other, "GetFMUstate(other instance)"), get_state(other, &theirs), 0);
    refused(f, nm(f, "SetFMUstate(another instance's state)"), set_state(f, theirs));
    refused(f, nm(f, "SetFMUstate(not a state)"), set_state(f, &not_a_state));
    refused(f, nm(f, "SetFMUstate(NULL)"), set_state(f, NULL));
    expect(nm(f, "GetFMUstate"), get_state(f, &s), 0);
    void *freed = s;
    expect(nm(f, "FreeFMUstate"), free_state(f, &s), 0);
    refused(f, nm(f, "FreeFMUstate(freed twice)"), free_state(f, &freed));
    expect(nm(f, "SerializedFMUstateSize"), state_size(f, mine, &n), 0);
    unsigned char *b = malloc(n + 1);
    expect(nm(f, "SerializeFMUstate"), serialize(f, mine, b, n), 0);
    refused(f, nm(f, "SerializeFMUstate(size - 1)"), serialize(f, mine, b, n - 1));
    refused(f, nm(f, "DeSerializeFMUstate(truncated)"), deserialize(f, b, n - 1, &copy));
    b[n / 2] ^= 4;
    refused(f, nm(f, "DeSerializeFMUstate(one bit flipped)"), deserialize(f, b, n, &copy));
    b[n / 2] ^= 4;
    refused(x, nm(x, "DeSerializeFMUstate(the other interface's state)"), deserialize(x, b, n, &copy));
    expect(nm(f, "DeSerializeFMUstate(intact)"), deserialize(f, b, n, &copy), 0);
    expect(nm(f, "SetFMUstate(deserialized)"), set_state(f, copy), 0);
    free(b);
    recovers(f);
}

/* Instantiation: what gives NULL, what only a warning. */
static void bad_instantiation2(void) {
    printf("-- fmi2Instantiate\n");
    const char *bad_guid = "{00000000-0000-0000-0000-000000000000}";
    Comp c;
    c = A2.inst(NULL, 1, GUID2, NULL, &CB2, 0, 0);
    check(c == NULL, "fmi2Instantiate(name NULL) is NULL");
    c = A2.inst("", 1, GUID2, NULL, &CB2, 0, 0);
    check(c == NULL, "fmi2Instantiate(name \"\") is NULL");
    c = A2.inst("me", 0, GUID2, NULL, &CB2, 0, 0);
    check(c == NULL, "fmi2Instantiate(fmi2ModelExchange) is NULL");
    c = A2.inst("g", 1, NULL, NULL, &CB2, 0, 0);
    check(c == NULL, "fmi2Instantiate(GUID NULL) is NULL");
    c = A2.inst("g", 1, bad_guid, NULL, &CB2, 0, 0);
    check(c == NULL, "fmi2Instantiate(wrong GUID) is NULL");
    c = A2.inst("g", 1, TOKEN3, NULL, &CB2, 0, 0);
    check(c == NULL, "fmi2Instantiate(the FMI 3.0 token) is NULL");
    const char *where[] = {NULL, "", "http://example.com/resources", "file:resources"};
    for (int i = 0; i < 4; i++) {
        last_log_status = -1;
        c = A2.inst("r", 1, GUID2, where[i], &CB2, 0, 0);
        printf("fmi2Instantiate(resources %s) -> %s\n", where[i] ? where[i] : "NULL", c ? "instance" : "NULL");
        check(c != NULL && last_log_status == 1 && strcmp(last_log_cat, "logStatusWarning") == 0,
              "an unreadable resource location is an fmi2Warning and the instance is made");
        if (c) A2.free_inst(c);
    }
}

/* An instance, or NULL, from the arguments fmi3 checks; req: one required
 * intermediate variable or none. */
static Comp inst3(const char *name, const char *token, _Bool event_mode, const Vr *req) {
    return A3.inst(name, token, NULL, 0, 0, event_mode, 0, req, req ? 1 : 0, (void *)"bad3", logger3, NULL);
}

static void bad_instantiation3(void) {
    printf("-- fmi3InstantiateCoSimulation\n");
    const Vr param = 100, unknown = 9999;
    Comp c;
    check(inst3(NULL, TOKEN3, 0, NULL) == NULL, "fmi3InstantiateCoSimulation(name NULL) is NULL");
    check(inst3("", TOKEN3, 0, NULL) == NULL, "fmi3InstantiateCoSimulation(name \"\") is NULL");
    check(inst3("t", NULL, 0, NULL) == NULL, "fmi3InstantiateCoSimulation(token NULL) is NULL");
    check(inst3("t", "{wrong}", 0, NULL) == NULL, "fmi3InstantiateCoSimulation(wrong token) is NULL");
    check(inst3("t", GUID2, 0, NULL) == NULL, "fmi3InstantiateCoSimulation(the FMI 2.0 GUID) is NULL");
    check(inst3("t", TOKEN3, 1, NULL) == NULL, "fmi3InstantiateCoSimulation(eventModeUsed) is NULL");
    check(inst3("t", TOKEN3, 0, &param) == NULL, "fmi3InstantiateCoSimulation(a parameter required) is NULL");
    check(inst3("t", TOKEN3, 0, &unknown) == NULL, "fmi3InstantiateCoSimulation(unknown vr required) is NULL");
    c = A3.inst_me("me", TOKEN3, NULL, 0, 0, (void *)"bad3", logger3);
    check(c == NULL, "fmi3InstantiateModelExchange is NULL");
    const char *where[] = {NULL, "", "relative/resources"};
    for (int i = 0; i < 3; i++) {
        last_log_status = -1;
        c = A3.inst("r", TOKEN3, where[i], 0, 0, 0, 0, NULL, 0, (void *)"r", logger3, NULL);
        printf("fmi3InstantiateCoSimulation(resources %s) -> %s\n", where[i] ? where[i] : "NULL", c ? "instance" : "NULL");
        check(c != NULL && last_log_status == 1 && strcmp(last_log_cat, "logStatusWarning") == 0,
              "an unusable resource path is an fmi3Warning and the instance is made");
        if (c) A3.free_inst(c);
    }
}

/* Status queries, logging categories, the NULL instance. */
static void status_and_logging2(F *f) {
    int s = 9, b = 7;
    double t = -1;
    const char *str = NULL, *unknown_cat[] = {"logNothing"};
    printf("-- fmi2 status functions, logging, NULL instance\n");
    init(f, 0.0);
    expect("fmi2DoStep", step(f, 1e-4), 0);
    expect("fmi2GetStatus(fmi2DoStepStatus): no value", A2.status(f->c, 0, &s), 2);
    expect("fmi2GetIntegerStatus: no value", A2.int_status(f->c, 0, &s), 2);
    expect("fmi2GetStringStatus: no value", A2.string_status(f->c, 1, &str), 2);
    expect("fmi2GetRealStatus(fmi2LastSuccessfulTime)", A2.real_status(f->c, 2, &t), 0);
    put("lastSuccessfulTime", t);
    check(t == 1e-4, "fmi2LastSuccessfulTime is the FMU's time");
    expect("fmi2GetBooleanStatus(fmi2Terminated)", A2.bool_status(f->c, 3, &b), 0);
    check(b == 0, "fmi2Terminated is false");
    expect("fmi2SetDebugLogging(unknown category)", A2.logging(f->c, 1, 1, unknown_cat), 1);
    expect("fmi2DoStep after a Discard and a Warning", step(f, 1e-4), 0);
    expect("fmi2DoStep(NULL instance)", A2.step(NULL, 0.0, 1e-4, 0), 3);
    expect("fmi2Reset(NULL instance)", A2.reset(NULL), 3);
    A2.free_inst(NULL);
    recovers(f);
}

static void status_and_logging3(F *f) {
    const char *unknown_cat[] = {"logNothing"};
    _Bool a, b, c;
    double t;
    printf("-- fmi3 logging, NULL instance\n");
    init(f, 0.0);
    expect("fmi3SetDebugLogging(unknown category)", A3.logging(f->c, 1, 1, unknown_cat), 1);
    expect("fmi3DoStep after a Warning", step(f, 1e-4), 0);
    expect("fmi3DoStep(NULL instance)", A3.step(NULL, 0.0, 1e-4, 0, &a, &b, &c, &t), 3);
    expect("fmi3Reset(NULL instance)", A3.reset(NULL), 3);
    A3.free_inst(NULL);
    recovers(f);
}

/* An instance of one interface refuses the other's functions. */
static void cross_interface(F *f2, F *f3) {
    _Bool a, b, c;
    double t;
    printf("-- the other interface's functions\n");
    recovers(f2);
    recovers(f3);
    init(f2, 0.0);
    init(f3, 0.0);
    refused(f2, "fmi3DoStep on an FMI 2.0 instance", A3.step(f2->c, 0.0, 1e-4, 0, &a, &b, &c, &t));
    refused(f3, "fmi2DoStep on an FMI 3.0 instance", A2.step(f3->c, 0.0, 1e-4, 0));
    A2.free_inst(f3->c); /* refused (Error), frees nothing: the instance is FMI 3.0's */
    expect("fmi3Reset after fmi2FreeInstance of the FMI 3.0 instance", reset(f3), 0);
    init(f3, 0.0);
    expect("fmi3DoStep: the instance lives on", step(f3, 1e-4), 0);
    recovers(f2);
    recovers(f3);
}

/* The intermediate-update callback reads a variable it did not list. */
static Comp cb_inst;
static void reads_unlisted(void *env, double t, _Bool set, _Bool get, _Bool fin, _Bool can, _Bool *req, double *t_r) {
    (void)env, (void)t, (void)set, (void)fin, (void)can, (void)req, (void)t_r;
    const Vr alpha = 12;
    double v;
    if (get) A3.get_f(cb_inst, &alpha, 1, &v, 1);
}

static void bad_callback(void) {
    const Vr omega = 11;
    _Bool a, b, c;
    double t;
    printf("-- a call in the intermediate-update callback that fails\n");
    cb_inst = A3.inst("cb", TOKEN3, NULL, 0, 0, 0, 0, &omega, 1, (void *)"cb", logger3, reads_unlisted);
    check(cb_inst != NULL, "an instance with a callback is made");
    if (!cb_inst) return;
    expect("fmi3EnterInitializationMode", A3.enter(cb_inst, 0, 0, 0, 0, 0), 0);
    expect("fmi3ExitInitializationMode", A3.exit_init(cb_inst), 0);
    expect("fmi3DoStep: the callback read pinion.alpha, not listed", A3.step(cb_inst, 0.0, 1e-4, 0, &a, &b, &c, &t), 3);
    put("lastSuccessfulTime", t);
    check(t == 0.0, "the failed step's lastSuccessfulTime is the time before it");
    A3.free_inst(cb_inst);
}

static void bad_inputs(int v) {
    printf("\n== FMI %d.0 bad inputs (docs/fmi.md)\n", v);
    F f = make(v, v == 2 ? "bad2" : "bad3");
    F other = make(v, v == 2 ? "other2" : "other3");
    F x = make(v == 2 ? 3 : 2, v == 2 ? "cross3" : "cross2"); /* of the other interface */
    if (!f.c || !other.c || !x.c) return;
    out_of_sequence(&f);
    bad_values(&f);
    bad_parameters(&f);
    divergence(&f);
    bad_states(&f, &other, &x);
    if (v == 2) {
        status_and_logging2(&f);
        cross_interface(&f, &x);
        bad_instantiation2();
    } else {
        status_and_logging3(&f);
        cross_interface(&x, &f);
        bad_callback();
        bad_instantiation3();
    }
    free_inst(&f);
    free_inst(&other);
    free_inst(&x);
}

/* ------------------------------------------------------------------ */
/* Random call sequences: record and replay                           */
/* ------------------------------------------------------------------ */

/* SplitMix64 (Steele, Lea & Flood 2014): the same numbers on every platform. */
static uint64_t rng_state;
static uint64_t rnd(void) {
    uint64_t z = (rng_state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}
static int below(int n) { return (int)(rnd() % (uint64_t)n); }

/* The calls of a sequence. Arguments: 'i' an int, 'd' a double (written
 * as its 64-bit pattern). Instantiate's status: 0 an instance, 3 NULL. */
enum Op {
    INST, FREE, SETUP, ENTER, EXIT, TERM, RESET, CFG, XCFG, EVENT, CANCEL, SETR, SETI, SETB, GETR, GETI,
    STEP, INDER, OUTDER, STATUS, LOG, GETST, SETST, SETST_BAD, FREEST, SER, DESER, XSTEP, N_OP
};
static const struct {
    const char *name, *sig;
} OPS[N_OP] = {
    [INST] = {"inst", "i"},       [FREE] = {"free", ""},       [SETUP] = {"setup", "did"},   [ENTER] = {"enter", ""},
    [EXIT] = {"exit", ""},        [TERM] = {"terminate", ""},  [RESET] = {"reset", ""},      [CFG] = {"configure", ""},
    [XCFG] = {"exitconfigure", ""}, [EVENT] = {"eventmode", ""}, [CANCEL] = {"cancel", ""},  [SETR] = {"setreal", "id"},
    [SETI] = {"setint", "ii"},    [SETB] = {"setbool", "ii"},  [GETR] = {"getreal", "i"},    [GETI] = {"getint", "i"},
    [STEP] = {"step", "dd"},      [INDER] = {"inputder", "iid"}, [OUTDER] = {"outputder", "ii"}, [STATUS] = {"status", "i"},
    [LOG] = {"logging", "ii"},    [GETST] = {"getstate", "i"}, [SETST] = {"setstate", "i"},  [SETST_BAD] = {"setbadstate", ""},
    [FREEST] = {"freestate", "i"}, [SER] = {"serialize", "i"}, [DESER] = {"deserialize", "iii"}, [XSTEP] = {"otherstep", "dd"},
};

typedef struct {
    int op, n_i, n_d;
    int i[3];
    double d[3];
} Call;

enum { SLOTS = 3 };
/* A sequence's instance, its FMU-state slots and its serialized bytes. */
typedef struct {
    F f;
    void *slot[SLOTS];
    double slot_t[SLOTS];
    unsigned char *buf;
    size_t len;
    double buf_t;
} Seq;

static const char *CATS[] = {"logEvents", "logStatusError", "logAll", "logNothing"};

static int exec_inst(Seq *q, int kind) {
    const char *name = kind == 2 ? "" : "seq";
    Comp c;
    if (q->f.v == 2) {
        const char *guid[] = {GUID2, "{wrong}", GUID2, GUID2, TOKEN3};
        c = A2.inst(name, kind == 3 ? 0 : 1, guid[kind], NULL, &CB2, 0, 0);
    } else {
        const char *token[] = {TOKEN3, "{wrong}", TOKEN3, TOKEN3, GUID2};
        c = A3.inst(name, token[kind], NULL, 0, 0, kind == 3, 0, NULL, 0, (void *)"seq", logger3, NULL);
    }
    if (c && q->f.c) {
        (q->f.v == 2 ? A2.free_inst : A3.free_inst)(c); /* a second instance: only the first is used */
        return 0;
    }
    if (c) q->f.c = c;
    return c ? 0 : 3;
}

static int exec_step(Seq *q, int other, double tc, double h) {
    _Bool a = 0, b = 0, e = 0;
    double last = -1;
    int st;
    if ((q->f.v == 2) != other) {
        st = A2.step(q->f.c, tc, h, 0);
    } else {
        st = A3.step(q->f.c, tc, h, 0, &a, &b, &e, &last);
        say("  flags %d %d %d\n", a, b, e);
        put("lastSuccessfulTime", last);
    }
    return st;
}

static int exec_deser(Seq *q, int k, int damage, int pos) {
    if (!q->buf) return deserialize(&q->f, NULL, 0, &q->slot[k]);
    size_t n = q->len;
    unsigned char *b = malloc(n ? n : 1);
    memcpy(b, q->buf, n);
    if (damage == 1 && n) b[(size_t)pos % n] ^= (unsigned char)(1u << (pos % 8));
    if (damage == 2 && n) n = (size_t)pos % n;
    int st = deserialize(&q->f, b, n, &q->slot[k]);
    free(b);
    return st;
}

static int exec_ser(Seq *q, int k) {
    size_t n = 0;
    int st = state_size(&q->f, q->slot[k], &n);
    if (st != 0) return st;
    free(q->buf);
    q->buf = malloc(n ? n : 1);
    q->len = n;
    st = serialize(&q->f, q->slot[k], q->buf, n);
    if (st != 0) q->len = 0;
    return st;
}

static int exec_get(Seq *q, const Call *c) {
    double x = 0;
    int n = 0, st;
    const Vr vr = (Vr)c->i[0];
    if (c->op == GETR) {
        st = get_r(&q->f, vr, &x);
        if (st == 0) put("value", x);
    } else {
        st = q->f.v == 2 ? A2.get_i(q->f.c, &vr, 1, &n) : A3.get_i(q->f.c, &vr, 1, &n, 1);
        if (st == 0) say("  value = %d\n", n);
    }
    return st;
}

static int exec_misc(Seq *q, const Call *c) {
    F *f = &q->f;
    const Vr vr = (Vr)c->i[0];
    double x = 0;
    int n = 0, order = c->i[1];
    switch (c->op) {
    case INDER: return A2.in_der(f->c, &vr, 1, &order, &c->d[0]);
    case OUTDER:
        n = f->v == 2 ? A2.out_der(f->c, &vr, 1, &order, &x) : A3.out_der(f->c, &vr, 1, &order, &x, 1);
        if (n == 0) put("derivative", x);
        return n;
    case STATUS:
        n = A2.real_status(f->c, c->i[0], &x);
        if (n == 0) put("status value", x);
        return n;
    case LOG: {
        const char *cat[] = {CATS[c->i[1] % 4]};
        return f->v == 2 ? A2.logging(f->c, c->i[0], 1, cat) : A3.logging(f->c, c->i[0] != 0, 1, cat);
    }
    default: return -1;
    }
}

/* Runs one call; its status. */
static int exec(Seq *q, const Call *c) {
    F *f = &q->f;
    int k = c->i[0] % SLOTS, st, not_a_state = 0;
    if (c->op != INST && !f->c) return -1; /* no instance: the sequence is broken */
    switch (c->op) {
    case INST: return exec_inst(q, c->i[0]);
    case FREE:
        free_inst(f);
        f->c = NULL;
        return 0;
    case SETUP:
        return f->v == 2 ? A2.setup(f->c, 0, 0, c->d[0], c->i[0], c->d[1]) : A3.enter(f->c, 0, 0, c->d[0], c->i[0] != 0, c->d[1]);
    case ENTER: return f->v == 2 ? A2.enter(f->c) : -1;
    case EXIT: return f->v == 2 ? A2.exit_init(f->c) : A3.exit_init(f->c);
    case TERM: return terminate(f);
    case RESET: return reset(f);
    case CFG: return A3.enter_cfg(f->c);
    case XCFG: return A3.exit_cfg(f->c);
    case EVENT: return A3.enter_event(f->c);
    case CANCEL: return A2.cancel(f->c);
    case SETR: return set_r(f, (Vr)c->i[0], c->d[0]);
    case SETI: return set_i(f, (Vr)c->i[0], c->i[1]);
    case SETB: return set_b(f, (Vr)c->i[0], c->i[1]);
    case GETR: case GETI: return exec_get(q, c);
    case STEP: return exec_step(q, 0, c->d[0], c->d[1]);
    case XSTEP: return exec_step(q, 1, c->d[0], c->d[1]);
    case GETST: return get_state(f, &q->slot[k]);
    case SETST: return set_state(f, q->slot[k]);
    case SETST_BAD: return set_state(f, &not_a_state);
    case FREEST:
        st = free_state(f, &q->slot[k]);
        if (st == 0) q->slot[k] = NULL; /* never a freed address again: it may be reused */
        return st;
    case SER: return exec_ser(q, k);
    case DESER: return exec_deser(q, k, c->i[1], c->i[2]);
    default: return exec_misc(q, c);
    }
}

/* One line: "op args -> status", doubles as bit patterns, their values in
 * a comment. */
static void write_call(FILE *out, const Call *c, int st, int comment) {
    int ii = 0, di = 0;
    fprintf(out, "%s", OPS[c->op].name);
    for (const char *s = OPS[c->op].sig; *s; s++) {
        if (*s == 'i')
            fprintf(out, " %d", c->i[ii++]);
        else
            fprintf(out, " %016llx", (unsigned long long)bits(c->d[di++]));
    }
    fprintf(out, " -> %d", st);
    if (di && comment) { /* C libraries spell NaN and inf differently: linux64's only */
        fprintf(out, " #");
        for (int j = 0; j < di; j++) fprintf(out, " %.17g", c->d[j]);
    }
    fprintf(out, "\n");
}

/* ---- the generator ---- */

static const double GEN_H[] = {1e-5, 1e-4, 3.7e-5, 2.5e-4, 1e-3, 1.3e-6, 5e-8, 0.0, -1e-4, NAN, 1e300};
static const Vr GEN_REAL[] = {T_IN, T_LOAD, 3, 100, 111, 124, 116, 51, 11, 9999, 117, 0};
static const Vr GEN_INT[] = {117, 132, 108, 59, 1, 9999};

static double gen_value(Vr vr) {
    switch (below(16)) {
    case 0: return NAN;
    case 1: return below(2) ? INFINITY : -INFINITY;
    case 2: return 1.0; /* out of bounds for most parameters */
    default:
        if (vr == T_IN || vr == T_LOAD) return 1500.0 + below(1500);
        if (vr == 3) return 150.0 + below(100);
        return from_bits(0x3f50624dd2f1a9fcULL + (uint64_t)below(1000)); /* near 1e-3 */
    }
}

/* A slot, mostly one that holds a state. */
static int gen_slot(const Seq *q) {
    int k = below(SLOTS);
    for (int j = 0; j < SLOTS && below(4) && !q->slot[k]; j++) k = (k + 1) % SLOTS;
    return k;
}

/* A random call (steps weigh most) for the sequence q; t is the host's
 * estimate of the FMU's time. */
static Call gen_call(const Seq *q, double t) {
    int v = q->f.v;
    /* Each call by its weight: steps most often. */
    static const int ops2[] = {SETUP, ENTER, EXIT, TERM, RESET, CANCEL, SETR, SETR, SETR, SETI, SETB, GETR, GETI,
                               STEP, STEP, STEP, STEP, STEP, STEP, STEP, STEP, STEP, INDER, OUTDER, STATUS, LOG,
                               GETST, GETST, SETST, SETST_BAD, FREEST, SER, DESER, DESER, XSTEP};
    static const int ops3[] = {SETUP, EXIT, TERM, RESET, CFG, XCFG, EVENT, SETR, SETR, SETR, SETI, SETB, GETR, GETI,
                               STEP, STEP, STEP, STEP, STEP, STEP, STEP, STEP, STEP, OUTDER, LOG,
                               GETST, GETST, SETST, SETST_BAD, FREEST, SER, DESER, DESER, XSTEP};
    Call c = {0, 0, 0, {0, 0, 0}, {0, 0, 0}};
    c.op = v == 2 ? ops2[below(sizeof ops2 / sizeof ops2[0])] : ops3[below(sizeof ops3 / sizeof ops3[0])];
    if (c.op == DESER && !q->len) c.op = SER; /* nothing serialized yet */
    int r = below(10);
    switch (c.op) {
    case SETUP: /* start 0, 1.5 or 1e12 (too large); stop defined or not, after the start or before it */
        c.d[0] = r < 7 ? 0.0 : (r < 9 ? 1.5 : 1e12);
        c.i[0] = below(2);
        c.d[1] = c.d[0] + (below(4) ? 0.01 : -1.0);
        break;
    case SETR: c.i[0] = (int)GEN_REAL[below(sizeof GEN_REAL / sizeof GEN_REAL[0])]; c.d[0] = gen_value((Vr)c.i[0]); break;
    case SETI: c.i[0] = (int)GEN_INT[below(sizeof GEN_INT / sizeof GEN_INT[0])]; c.i[1] = below(50); break;
    case SETB: c.i[0] = below(4) ? 118 + below(3) : 1; c.i[1] = below(2); break;
    case GETR:
        c.i[0] = (int)(below(4) ? REAL_OUT[below(N_REAL_OUT)] : GEN_REAL[below(sizeof GEN_REAL / sizeof GEN_REAL[0])]);
        break;
    case GETI: c.i[0] = (int)GEN_INT[below(sizeof GEN_INT / sizeof GEN_INT[0])]; break;
    case STEP: case XSTEP:
        c.d[0] = r < 8 ? t : (r == 8 ? t + 1e-3 : t + 1e-9); /* right, wrong, within tolerance */
        c.d[1] = GEN_H[below(8) ? below(5) : below(sizeof GEN_H / sizeof GEN_H[0])];
        break;
    case INDER: c.i[0] = below(4) ? T_IN : 11; c.i[1] = below(4) ? 1 : 2; c.d[0] = r ? 1e4 * below(10) : NAN; break;
    case OUTDER: /* mostly an output with a derivative, of order 1; else pinion.alpha, order 0 or 2 */
        c.i[0] = r == 7 ? 12 : (int)DER_OUT[below(N_DER_OUT)];
        c.i[1] = r < 8 ? 1 : (r == 8 ? 0 : 2);
        break;
    case STATUS: c.i[0] = below(4); break;
    case LOG: c.i[0] = below(2); c.i[1] = below(4); break;
    case GETST: c.i[0] = below(SLOTS); break;
    case SETST: case FREEST: case SER: c.i[0] = gen_slot(q); break;
    case DESER: c.i[0] = below(SLOTS); c.i[1] = r < 6 ? 0 : 1 + r % 2; c.i[2] = below(400); break;
    default: break;
    }
    return c;
}

/* The host's estimate of the FMU's time after call c answered st. */
static double track_time(Seq *q, const Call *c, int st, double t) {
    int k = c->i[0] % SLOTS;
    if (st != 0) return t;
    switch (c->op) {
    case SETUP: return c->d[0];
    case RESET: return 0.0;
    case STEP: return c->d[0] + c->d[1];
    case GETST: q->slot_t[k] = t; return t;
    case SER: q->buf_t = q->slot_t[k]; return t;
    case DESER: q->slot_t[k] = q->buf_t; return t;
    case SETST: return q->slot_t[k];
    default: return t;
    }
}

static void seq_end(Seq *q) {
    if (q->f.c) free_inst(&q->f);
    free(q->buf);
    memset(q, 0, sizeof *q);
}

/* Records the calls that initialize an instance (start time 0 or 1.5); how many. */
static int gen_init(FILE *out, Seq *q, int v, double *t) {
    Call c[3] = {{SETUP, 0, 0, {0, 0, 0}, {below(2) ? 0.0 : 1.5, 0, 0}}, {ENTER, 0, 0, {0}, {0}}, {EXIT, 0, 0, {0}, {0}}};
    int n = 0;
    for (int k = 0; k < 3; k++) {
        if (v == 3 && c[k].op == ENTER) continue; /* fmi3EnterInitializationMode is "setup" */
        int st = exec(q, &c[k]);
        write_call(out, &c[k], st, 1);
        *t = track_time(q, &c[k], st, *t);
        n++;
    }
    return n;
}

/* Records one sequence: instantiate (first, sometimes, a refused one),
 * ops random calls, free. */
static void record_sequence(FILE *out, int v, int n, int ops) {
    Seq q;
    memset(&q, 0, sizeof q);
    q.f.v = v;
    double t = 0.0;
    fprintf(out, "seq %d fmi%d\n", n, v);
    Call c = {INST, 0, 0, {below(3) ? 0 : 1 + below(4), 0, 0}, {0, 0, 0}};
    write_call(out, &c, exec(&q, &c), 1);
    c.i[0] = 0;
    if (!q.f.c) write_call(out, &c, exec(&q, &c), 1);
    int st = 0, fresh = 1; /* the last status; just instantiated or reset */
    for (int j = 0; j < ops && q.f.c; j++) {
        if (fresh && below(4)) {
            j += gen_init(out, &q, v, &t) - 1;
            fresh = 0;
            continue;
        }
        c = gen_call(&q, t);
        if (st == 3 && below(4)) c.op = RESET; /* mostly: back from Error at once */
        st = exec(&q, &c);
        write_call(out, &c, st, 1);
        t = track_time(&q, &c, st, t);
        fresh = c.op == RESET && st == 0;
    }
    c.op = FREE;
    write_call(out, &c, exec(&q, &c), 1);
    seq_end(&q);
}

static void record(uint64_t seed, int n, int ops) {
    FILE *out = stdout;
    rng_state = seed;
    quiet = 1;
    fprintf(out, "# Random FMI call sequences with the statuses GearPair answers, replayed by\n"
                 "# tests/cross/host.c (run mode) on every platform. Recorded on linux64 with\n"
                 "#   host LIB GUID TOKEN record %llu %d %d > tests/cross/sequences.txt\n"
                 "# Lines: seq N fmiV | op args -> status; doubles as 64-bit patterns (their\n"
                 "# values after '#'); instantiate answers 0 for an instance, 3 for NULL.\n",
            (unsigned long long)seed, n, ops);
    for (int k = 0; k < n; k++) {
        record_sequence(out, 2, k, ops);
        record_sequence(out, 3, k, ops);
    }
}

/* ---- the replay ---- */

/* Parses "op args -> status"; 0 when the line is not such a call. */
static int parse_call(char *line, Call *c, int *want) {
    char *hash = strchr(line, '#');
    if (hash) *hash = 0;
    char *tok = strtok(line, " \t\r\n");
    if (!tok) return 0;
    memset(c, 0, sizeof *c);
    for (c->op = 0; c->op < N_OP && strcmp(OPS[c->op].name, tok) != 0; c->op++) {}
    if (c->op == N_OP) return 0;
    for (const char *s = OPS[c->op].sig; *s; s++) {
        if (!(tok = strtok(NULL, " \t\r\n"))) return 0;
        if (*s == 'i')
            c->i[c->n_i++] = atoi(tok);
        else
            c->d[c->n_d++] = from_bits(strtoull(tok, NULL, 16));
    }
    tok = strtok(NULL, " \t\r\n");
    if (!tok || strcmp(tok, "->") != 0 || !(tok = strtok(NULL, " \t\r\n"))) return 0;
    *want = atoi(tok);
    return 1;
}

/* Replays every sequence of path; a status other than the recorded one
 * fails, naming the line, and the rest of that sequence is skipped. */
static void replay(const char *path) {
    printf("\n== replay of %s\n", path);
    FILE *fp = fopen(path, "r");
    check(fp != NULL, "the sequences file opens");
    if (!fp) return;
    char line[512], copy[512];
    int lineno = 0, calls = 0, skip = 0, v;
    Seq q;
    memset(&q, 0, sizeof q);
    while (fgets(line, sizeof line, fp)) {
        lineno++;
        Call c;
        int want, n;
        if (sscanf(line, "seq %d fmi%d", &n, &v) == 2) {
            seq_end(&q);
            q.f.v = v;
            skip = 0;
            printf("seq %d fmi%d\n", n, v);
            continue;
        }
        if (line[0] == '#' || line[0] == '\n' || skip) continue;
        line[strcspn(line, "\r\n")] = 0;
        snprintf(copy, sizeof copy, "%s", line);
        if (!parse_call(copy, &c, &want)) {
            printf("FAIL %s:%d: not a call: %s\n", path, lineno, line);
            checks++, failures++;
            continue;
        }
        int st = exec(&q, &c);
        calls++;
        write_call(stdout, &c, st, 0);
        if (st != want) {
            char what[700];
            snprintf(what, sizeof what, "%s:%d: status %d, recorded %d: %.500s", path, lineno, st, want, line);
            check(0, what);
            skip = 1;
        } else {
            checks++;
        }
    }
    seq_end(&q);
    fclose(fp);
    printf("replayed %d calls\n", calls);
    check(calls > 1000, "the sequences file has more than 1000 calls");
}

/* ------------------------------------------------------------------ */

static int usage(void) {
    fprintf(stderr, "usage: host LIB GUID TOKEN run SEQUENCES | save S2 S3 | restore S2 S3 | record SEED N OPS\n");
    return 2;
}

int main(int argc, char **argv) {
#ifdef _WIN32
    _setmode(_fileno(stdout), _O_BINARY); /* no \r before \n: the printouts compare bytewise */
#endif
    if (argc < 6) return usage();
    FmiLib lib = fmi_open(argv[1]);
    GUID2 = argv[2];
    TOKEN3 = argv[3];
    load2(lib);
    load3(lib);
    const char *mode = argv[4];
    if (strcmp(mode, "run") == 0) {
        life_cycle(2);
        life_cycle(3);
        intermediate_update();
        bad_inputs(2);
        bad_inputs(3);
        replay(argv[5]);
    } else if (strcmp(mode, "save") == 0 && argc == 7) {
        save(2, argv[5]);
        save(3, argv[6]);
    } else if (strcmp(mode, "restore") == 0 && argc == 7) {
        restore(2, argv[5]);
        restore(3, argv[6]);
    } else if (strcmp(mode, "record") == 0 && argc == 8) {
        record(strtoull(argv[5], NULL, 10), atoi(argv[6]), atoi(argv[7]));
        return 0;
    } else {
        return usage();
    }
    printf("\n%s: %d checks, %d failed\n", mode, checks, failures);
    fflush(stdout);
    return failures ? 1 : 0;
}
