/* The loader keeps no global state: several threads loading good and bad sets at once get
 * exactly what one thread gets alone (entry values, parameter structs, error messages). */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include "testutil.h"
#include "coeffs/coeffset.h"

#define NTHREADS 4
#define ROUNDS 4

static const char *const files[] = {
    AUV_RESOURCES_DIR "/remus100.xml", AUV_RESOURCES_DIR "/npsauv2.xml",
    AUV_RESOURCES_DIR "/remus100_liftdrag.xml", AUV_TEST_DATA_DIR "/bad_not_wellformed.xml",
    AUV_TEST_DATA_DIR "/bad_number_syntax.xml", AUV_TEST_DATA_DIR "/bad_wrong_unit.xml",
};
#define NFILES (sizeof files / sizeof files[0])

typedef struct {
    char err[NFILES][512];
    double sum[NFILES];     /* sum of all entry values */
    double msum[NFILES];    /* sum of the mass matrix after prepare */
    int failed;
} result;

static void load_all(result *r)
{
    vehicle_params *p = malloc(sizeof *p);
    if (!p) { r->failed = 1; return; }
    for (size_t i = 0; i < NFILES; i++) {
        char err[512] = "";
        coeffset *cs = coeffset_load(files[i], AUV_RESOURCES_DIR "/coeffset.xsd", err, sizeof err);
        strcpy(r->err[i], cs ? "" : err);
        r->sum[i] = r->msum[i] = 0.0;
        if (!cs) continue;
        for (size_t k = 0; k < coeffset_count(cs); k++) r->sum[i] += coeffset_value(cs, k);
        if (coeffset_to_params(cs, p, err, sizeof err) || vehicle_prepare(p, err, sizeof err)) r->failed = 1;
        for (int a = 0; a < 6; a++)
            for (int b = 0; b < 6; b++) r->msum[i] += p->M[a][b];
        coeffset_free(cs);
    }
    free(p);
}

static result ref, got[NTHREADS][ROUNDS];

static void *worker(void *arg)
{
    result *mine = arg;
    for (int k = 0; k < ROUNDS; k++) load_all(&mine[k]);
    return NULL;
}

int main(void)
{
    load_all(&ref);
    CHECK(!ref.failed, "reference loads");
    CHECK(ref.err[0][0] == 0 && ref.err[1][0] == 0 && ref.err[2][0] == 0, "good sets load");
    CHECK(ref.err[3][0] && ref.err[4][0] && ref.err[5][0], "bad sets fail");
    pthread_t th[NTHREADS];
    for (int t = 0; t < NTHREADS; t++) CHECK(pthread_create(&th[t], NULL, worker, got[t]) == 0, "thread");
    for (int t = 0; t < NTHREADS; t++) pthread_join(th[t], NULL);
    for (int t = 0; t < NTHREADS; t++)
        for (int k = 0; k < ROUNDS; k++)
            for (size_t i = 0; i < NFILES; i++) {
                const result *g = &got[t][k];
                CHECK(!g->failed, "thread %d round %d", t, k);
                CHECK(strcmp(g->err[i], ref.err[i]) == 0, "message differs: %s vs %s", g->err[i], ref.err[i]);
                CHECK(g->sum[i] == ref.sum[i] && g->msum[i] == ref.msum[i], "values differ (file %zu)", i);
            }
    return tu_finish("test_coeffset_threads");
}
