/* A C host that uses the FMU the way a Simulink-like tool does: dlopen the binary, look up the
 * functions, instantiate, initialise with parameters and inputs, step, read outputs, free.
 * Built by tests/python/test_fmu.py against the FMI 2 headers that fmpy ships.
 * usage: host LIBRARY GUID RESOURCE_URI STEPS */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include "fmi2Functions.h"

static int errors = 0;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
    va_list ap;
    (void)env;
    va_start(ap, message);
    fprintf(stderr, "[%s %s %d] ", name, category, (int)status);
    vfprintf(stderr, message, ap);
    fprintf(stderr, "\n");
    va_end(ap);
    if (status >= fmi2Error) errors++;
}

#define LOAD(f)                                               \
    f##TYPE *p_##f = (f##TYPE *)dlsym(lib, #f);               \
    if (!p_##f) {                                             \
        fprintf(stderr, "missing symbol %s\n", #f);           \
        return 2;                                             \
    }
#define CHECK(call)                                           \
    if ((call) != fmi2OK) {                                   \
        fprintf(stderr, "%s failed\n", #call);                \
        return 3;                                             \
    }

int main(int argc, char **argv) {
    if (argc != 5) {
        fprintf(stderr, "usage: host LIBRARY GUID RESOURCE_URI STEPS\n");
        return 1;
    }
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "dlopen: %s\n", dlerror());
        return 2;
    }
    LOAD(fmi2GetVersion) LOAD(fmi2Instantiate) LOAD(fmi2SetupExperiment) LOAD(fmi2EnterInitializationMode)
    LOAD(fmi2ExitInitializationMode) LOAD(fmi2SetReal) LOAD(fmi2SetInteger) LOAD(fmi2GetReal) LOAD(fmi2GetInteger)
    LOAD(fmi2DoStep) LOAD(fmi2Terminate) LOAD(fmi2FreeInstance)

    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    fmi2Component c = p_fmi2Instantiate("chost", fmi2CoSimulation, argv[2], argv[3], &cb, fmi2False, fmi2False);
    if (!c) {
        fprintf(stderr, "instantiate failed\n");
        return 3;
    }
    /* value references from modelDescription.xml, passed by the test in the environment */
    fmi2ValueReference kind = (fmi2ValueReference)atoi(getenv("VR_KIND"));
    fmi2ValueReference offset_z = (fmi2ValueReference)atoi(getenv("VR_OFFSET_Z"));
    fmi2ValueReference load_z = (fmi2ValueReference)atoi(getenv("VR_LOAD_Z"));
    fmi2ValueReference quad_z = (fmi2ValueReference)atoi(getenv("VR_QUAD_Z"));
    fmi2ValueReference thrust = (fmi2ValueReference)atoi(getenv("VR_THRUST"));
    fmi2ValueReference samples = (fmi2ValueReference)atoi(getenv("VR_SAMPLES"));
    fmi2Integer hover = 0;
    fmi2Real zs[3] = {-1.0, -1.0, -1.6}; /* hover point, load z, quadrotor z (e3 down) */
    fmi2ValueReference zvr[3] = {offset_z, load_z, quad_z};

    CHECK(p_fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0));
    CHECK(p_fmi2EnterInitializationMode(c));
    CHECK(p_fmi2SetInteger(c, &kind, 1, &hover));
    CHECK(p_fmi2SetReal(c, zvr, 3, zs));
    CHECK(p_fmi2ExitInitializationMode(c));
    int steps = atoi(argv[4]);
    double h = 0.001, t = 0.0, T = 0.0;
    for (int i = 0; i < steps; i++) {
        CHECK(p_fmi2SetReal(c, &zvr[1], 2, &zs[1]));
        CHECK(p_fmi2DoStep(c, t, h, fmi2True));
        t += h;
        CHECK(p_fmi2GetReal(c, &thrust, 1, &T));
    }
    fmi2Integer n = 0;
    CHECK(p_fmi2GetInteger(c, &samples, 1, &n));
    CHECK(p_fmi2Terminate(c));
    p_fmi2FreeInstance(c);
    printf("version=%s thrust=%.17g samples=%d errors=%d\n", p_fmi2GetVersion(), T, (int)n, errors);
    dlclose(lib);
    return errors ? 4 : 0;
}
