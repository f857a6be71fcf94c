/* Two instances with different parameters, run concurrently in two threads, give exactly
 * the results each gives alone (no shared mutable state in the FMU), for both vehicles
 * loaded at once. */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>

#include "fmu_driver.h"
#include "testutil.h"

typedef struct {
    const fmud_fmu *f;
    double rudder, speed;
    double out[12];
    int ok;
} job;

static void *run(void *arg)
{
    job *j = arg;
    fmud_log log = {0};
    fmi2CallbackFunctions cb = FMUD_CALLBACKS(&log);
    const char *n[] = {"trim_speed"};
    const double v[] = {j->speed};
    fmi2Component c = fmud_start(j->f, "thread", &cb, 1e-7, n, v, 1);
    j->ok = c != NULL;
    if (!c)
        return NULL;
    const char *names[] = {"x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r"};
    fmi2ValueReference vr[12];
    for (int i = 0; i < 12; i++)
        vr[i] = fmud_vr(j->f, names[i]);
    for (int k = 0; k < 300; k++) {
        if (k == 20)
            j->ok &= fmud_set(j->f, c, "delta_r", j->rudder) == fmi2OK;
        j->ok &= j->f->DoStep(c, k * 0.05, 0.05, fmi2True) == fmi2OK;
    }
    j->ok &= j->f->GetReal(c, vr, 12, j->out) == fmi2OK;
    j->f->Terminate(c);
    j->f->FreeInstance(c);
    return NULL;
}

int main(void)
{
    fmud_fmu remus, nps;
    char err[512];
    if (fmud_open(&remus, AUV_FMU_ROOT "/REMUS100", err, sizeof err) ||
        fmud_open(&nps, AUV_FMU_ROOT "/NPSAUV2", err, sizeof err)) {
        CHECK(0, "%s", err);
        return tu_finish("fmu.threads");
    }
    job alone[3] = {{&remus, 0.1, 1.5, {0}, 0}, {&remus, -0.05, 1.54, {0}, 0}, {&nps, 0.08, 1.8, {0}, 0}};
    job both[3];
    for (int i = 0; i < 3; i++) {
        run(&alone[i]);
        CHECK(alone[i].ok, "job %d alone", i);
        both[i] = alone[i];
        memset(both[i].out, 0, sizeof both[i].out);
    }
    CHECK(memcmp(alone[0].out, alone[1].out, sizeof alone[0].out) != 0, "different parameters differ");
    for (int rep = 0; rep < 2; rep++) {
        pthread_t th[3];
        for (int i = 0; i < 3; i++)
            CHECK(pthread_create(&th[i], NULL, run, &both[i]) == 0, "thread %d", i);
        for (int i = 0; i < 3; i++)
            pthread_join(th[i], NULL);
        for (int i = 0; i < 3; i++) {
            CHECK(both[i].ok, "job %d in a thread", i);
            CHECK(memcmp(both[i].out, alone[i].out, sizeof both[i].out) == 0,
                  "job %d: concurrent result identical to the lone run", i);
        }
    }
    fmud_close(&remus);
    fmud_close(&nps);
    return tu_finish("fmu.threads");
}
