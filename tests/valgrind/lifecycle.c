/* FMU life cycles that leave FMU states to fmi2FreeInstance and
 * fmi3FreeInstance, for valgrind's leak check (run by
 * tests/run_all.sh):
 *
 *   gcc -O1 -g -o lifecycle tests/valgrind/lifecycle.c -ldl
 *   valgrind --leak-check=full --errors-for-leak-kinds=definite,indirect \
 *            --error-exitcode=3 ./lifecycle libgearpair.so GUID CYCLES [TOKEN]
 *
 * Each cycle: instantiate, initialize, step, take FMU states (one freed,
 * two not), serialize one and deserialize it (not freed), an error, reset,
 * step again, free the instance. With TOKEN (the FMI 3.0 instantiation
 * token) each cycle does the same through the fmi3 functions too, with an
 * intermediate-update callback that reads an output, sets an input and
 * requests an early return. Exits 1 when a call answers otherwise than
 * expected.
 *
 * With TOKEN and "reload" each of the CYCLES cycles loads the
 * library, makes both life cycles and unloads it, for valgrind to find no
 * block lost (the library keeps no heap memory once the last instance is
 * freed). With "reload-rss" instead, run natively (under valgrind the RSS
 * is valgrind's), the same cycles exit 1 when the RSS after the last cycle
 * exceeds the RSS after the tenth by more than 100 kB (Linux: /proc). The
 * function types and the loader are tests/common/fmi_host.h's. */
#include "../common/fmi_host.h"

#include <string.h>
#include <unistd.h>

#define EXPECT(call, want)                                                      \
    do {                                                                        \
        int st_ = (call);                                                       \
        if (st_ != (want)) {                                                    \
            fprintf(stderr, "%s: status %d, expected %d\n", #call, st_, want); \
            return 1;                                                           \
        }                                                                       \
    } while (0)

/* The FMU-state functions of one interface. */
typedef struct {
    GetState get, free;
    Size size;
    Ser ser;
    DeSer deser;
} States;

/* The functions get, free, size, serialize and deserialize by their names. */
static States states_of(FmiLib h, const char *get, const char *free_, const char *size, const char *ser, const char *deser) {
    States s = {(GetState)fmi_sym(h, get), (GetState)fmi_sym(h, free_), (Size)fmi_sym(h, size), (Ser)fmi_sym(h, ser),
                (DeSer)fmi_sym(h, deser)};
    return s;
}

/* Takes three FMU states and frees one; serializes one and deserializes it
 * into a fourth: three are left to the instance's FreeInstance. */
static int leave_states(const States *s, Comp c) {
    void *kept = NULL, *also = NULL, *freed = NULL, *copy = NULL;
    EXPECT(s->get(c, &kept), 0);
    EXPECT(s->get(c, &also), 0);
    EXPECT(s->get(c, &freed), 0);
    EXPECT(s->free(c, &freed), 0);
    size_t n = 0;
    EXPECT(s->size(c, kept, &n), 0);
    unsigned char *buf = malloc(n);
    EXPECT(s->ser(c, kept, buf, n), 0);
    EXPECT(s->deser(c, buf, n, &copy), 0);
    free(buf);
    return 0;
}

/* ---- FMI 3.0 ---- */

static Comp inst3_c;
static GetF64 get_f64;
static SetF64 set_f64;

/* Reads pinion.omega (vr 11), sets T_in (vr 1), asks to stop at 5e-5 s. */
static void on_update(void *env, double t, _Bool set, _Bool get, _Bool fin, _Bool can, _Bool *req, double *t_r) {
    (void)env;
    (void)fin;
    double v = 0.0, u = 2340.7;
    const unsigned w = 11, t_in = 1;
    if (get) get_f64(inst3_c, &w, 1, &v, 1);
    if (set) set_f64(inst3_c, &t_in, 1, &u, 1);
    if (can && t > 2e-5) {
        *req = 1;
        *t_r = 5e-5;
    }
}

static int fmi3_cycle(FmiLib h, const char *token) {
    Inst3 inst = (Inst3)fmi_sym(h, "fmi3InstantiateCoSimulation");
    FreeInst free_inst = (FreeInst)fmi_sym(h, "fmi3FreeInstance");
    Enter3 enter = (Enter3)fmi_sym(h, "fmi3EnterInitializationMode");
    Plain exit_init = (Plain)fmi_sym(h, "fmi3ExitInitializationMode");
    Plain reset = (Plain)fmi_sym(h, "fmi3Reset");
    DoStep3 step = (DoStep3)fmi_sym(h, "fmi3DoStep");
    States states = states_of(h, "fmi3GetFMUState", "fmi3FreeFMUState", "fmi3SerializedFMUStateSize", "fmi3SerializeFMUState",
                              "fmi3DeserializeFMUState");
    get_f64 = (GetF64)fmi_sym(h, "fmi3GetFloat64");
    set_f64 = (SetF64)fmi_sym(h, "fmi3SetFloat64");
    const unsigned required[2] = {1, 11};
    Comp c = inst("valgrind3", token, "/tmp/", 0, 0, 0, 1, required, 2, NULL, NULL, on_update);
    if (!c) {
        fprintf(stderr, "fmi3InstantiateCoSimulation returned NULL\n");
        return 1;
    }
    inst3_c = c;
    _Bool ev, term, early;
    double last;
    EXPECT(enter(c, 0, 0.0, 0.0, 0, 0.0), 0);
    EXPECT(exit_init(c), 0);
    EXPECT(step(c, 0.0, 1e-4, 1, &ev, &term, &early, &last), 0);
    if (!early || last != 5e-5) {
        fprintf(stderr, "fmi3DoStep: earlyReturn %d, lastSuccessfulTime %g, expected 1 and 5e-5\n", early, last);
        return 1;
    }
    if (leave_states(&states, c)) return 1;
    EXPECT(step(c, last, -1.0, 1, &ev, &term, &early, &last), 3);
    EXPECT(reset(c), 0);
    EXPECT(enter(c, 0, 0.0, 0.0, 0, 0.0), 0);
    EXPECT(exit_init(c), 0);
    EXPECT(step(c, 0.0, 4e-5, 1, &ev, &term, &early, &last), 0);
    free_inst(c); /* kept, also and copy go with it */
    return 0;
}

/* One fmi2 life cycle, with its symbols from h. */
static int fmi2_cycle(FmiLib h, const char *guid) {
    Inst inst = (Inst)fmi_sym(h, "fmi2Instantiate");
    FreeInst free_inst = (FreeInst)fmi_sym(h, "fmi2FreeInstance");
    Setup setup = (Setup)fmi_sym(h, "fmi2SetupExperiment");
    Plain enter = (Plain)fmi_sym(h, "fmi2EnterInitializationMode");
    Plain exit_init = (Plain)fmi_sym(h, "fmi2ExitInitializationMode");
    Plain reset = (Plain)fmi_sym(h, "fmi2Reset");
    DoStep step = (DoStep)fmi_sym(h, "fmi2DoStep");
    States states = states_of(h, "fmi2GetFMUstate", "fmi2FreeFMUstate", "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate",
                              "fmi2DeSerializeFMUstate");
    Callbacks cb = {0};
    Comp c = inst("valgrind", 1, guid, NULL, &cb, 0, 0);
    if (!c) {
        fprintf(stderr, "fmi2Instantiate returned NULL\n");
        return 1;
    }
    EXPECT(setup(c, 0, 0.0, 0.0, 0, 0.0), 0);
    EXPECT(enter(c), 0);
    EXPECT(exit_init(c), 0);
    EXPECT(step(c, 0.0, 1e-4, 0), 0);
    if (leave_states(&states, c)) return 1;
    EXPECT(step(c, 0.0, -1.0, 0), 3); /* an error: the instance goes to Error */
    EXPECT(reset(c), 0);
    EXPECT(enter(c), 0);
    EXPECT(exit_init(c), 0);
    EXPECT(step(c, 0.0, 1e-3, 0), 0);
    free_inst(c); /* kept, also and copy go with it */
    return 0;
}

/* The resident set size of this process [kB] (/proc/self/statm). */
static long rss_kb(void) {
    long pages = 0, resident = 0;
    FILE *f = fopen("/proc/self/statm", "r");
    if (!f || fscanf(f, "%ld %ld", &pages, &resident) != 2) {
        if (f) fclose(f);
        return -1;
    }
    fclose(f);
    return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

/* One load of the library: its fmi2 and fmi3 life cycles, then dlclose. */
static int load_cycle(const char *lib, const char *guid, const char *token) {
    FmiLib h = fmi_open(lib);
    if (fmi2_cycle(h, guid) || fmi3_cycle(h, token)) return 1;
    if (fmi_close(h)) {
        fprintf(stderr, "cannot unload %s\n", lib);
        return 1;
    }
    return 0;
}

/* CYCLES loads and unloads of the library: the RSS after them
 * stays within MAX_GROWTH_KB of the RSS after the first WARM_UP. */
#define WARM_UP 10
#define MAX_GROWTH_KB 100
static int reload(const char *lib, const char *guid, const char *token, int cycles, int check_rss) {
    long rss0 = -1;
    for (int i = 0; i < cycles; i++) {
        if (load_cycle(lib, guid, token)) return 1;
        if (i + 1 == WARM_UP) rss0 = rss_kb();
    }
    long rss1 = rss_kb();
    printf("%d loads and unloads: RSS %ld kB after %d, %ld kB after %d%s\n", cycles, rss0, WARM_UP, rss1, cycles,
           check_rss ? "" : " (not checked: under valgrind it is valgrind's)");
    if (check_rss && (rss0 < 0 || rss1 < 0 || rss1 - rss0 > MAX_GROWTH_KB)) {
        fprintf(stderr, "RSS grew by %ld kB over %d loads (at most %d kB)\n", rss1 - rss0, cycles - WARM_UP, MAX_GROWTH_KB);
        return 1;
    }
    return 0;
}

int main(int argc, char **argv) {
    if (argc < 4) {
        fprintf(stderr, "usage: lifecycle LIB GUID CYCLES [TOKEN [reload | reload-rss]]\n");
        return 2;
    }
    int cycles = atoi(argv[3]);
    if (argc > 5) {
        int check_rss = !strcmp(argv[5], "reload-rss");
        if (!check_rss && strcmp(argv[5], "reload")) {
            fprintf(stderr, "unknown mode %s (reload or reload-rss)\n", argv[5]);
            return 2;
        }
        if (cycles <= WARM_UP) {
            fprintf(stderr, "%s needs more than %d cycles\n", argv[5], WARM_UP);
            return 2;
        }
        return reload(argv[1], argv[2], argv[4], cycles, check_rss);
    }
    FmiLib h = fmi_open(argv[1]);
    for (int i = 0; i < cycles; i++) {
        if (fmi2_cycle(h, argv[2])) return 1;
    }
    if (argc > 4) {
        for (int i = 0; i < cycles; i++) {
            if (fmi3_cycle(h, argv[4])) return 1;
        }
    }
    printf("%d life cycles, each leaving 3 FMU states to fmi2FreeInstance%s\n", cycles,
           argc > 4 ? " and 3 to fmi3FreeInstance" : "");
    return 0;
}
