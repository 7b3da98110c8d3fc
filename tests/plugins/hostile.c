/* Plugins that misbehave, one kind per library (HOSTILE_* defined by tests/plugins/CMakeLists.txt),
 * for test_plugin: each must end in a clear error before anything flies, or in a run status with
 * its message, never a crash (HOSTILE_SENSORS: one on the raw sensors, for a scenario without them). The controller itself holds a hover: thrust m g, no torque (or, at
 * the attitude level, HOSTILE_ATTITUDE, thrust m g and a level attitude). */
#ifdef HOSTILE_SLEEP
#define _POSIX_C_SOURCE 199309L /* nanosleep */
#include <time.h>
#endif
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <mambosim/plugin.h>

typedef struct hover {
  double weight; /* N */
  double gain;
  int slept;
} hover;

static const mambosim_param kParams[] = {{"gain", 1.0, 0.0, 100.0}};

static void* create(const mambosim_create_args* a, char* error, size_t error_size) {
  hover* h;
#ifdef HOSTILE_CREATE
  if (a->params[0] > 50.0) { /* not UTF-8, and a terminal escape sequence */
    snprintf(error, error_size, "gain \xff\xfe \x1b[31mred\x1b[0m");
    return NULL;
  }
  if (a->params[0] > 10.0) {
    snprintf(error, error_size, "gain %g is above 10: the loop would be unstable", a->params[0]);
    return NULL;
  }
#endif
  h = (hover*)calloc(1, sizeof *h);
  if (!h) {
    snprintf(error, error_size, "out of memory");
    return NULL;
  }
  h->weight = a->model->mass * a->model->gravity;
  h->gain = a->params[0];
  return h;
}

static void reset(void* self) {
  (void)kParams; /* referenced in every variant (HOSTILE_NULL_PARAMS does not declare it) */
  ((hover*)self)->slept = 0;
}

static int step(void* self, const mambosim_step_input* in, mambosim_command* out, char* error, size_t error_size) {
  hover* h = (hover*)self;
  (void)error;
  (void)error_size;
  out->u[0] = h->weight;
#ifdef HOSTILE_NAN
  if (in->t >= 0.5) out->u[0] = NAN;
#endif
#ifdef HOSTILE_SLEEP
  if (in->t >= 0.5 && !h->slept) { /* one step of 0.3 s wall time: past a 0.1 s --controller-timeout */
    const struct timespec nap = {0, 300000000L};
    nanosleep(&nap, NULL);
    h->slept = 1;
  }
#endif
#ifdef HOSTILE_ERROR
  if (in->t >= 0.5) {
    snprintf(error, error_size, "attitude estimate diverged at t = %.3f s", in->t);
    return 1;
  }
#endif
#ifdef HOSTILE_BYTES
  if (in->t >= 0.5) { /* not UTF-8, and a terminal escape sequence */
    snprintf(error, error_size, "bad \xff\xfe bytes \x1b[31mred\x1b[0m");
    return 1;
  }
#endif
  (void)in;
  return 0;
}

static void destroy(void* self) { free(self); }

#if defined(HOSTILE_LEVEL)
#define LEVEL 9 /* no such level */
#elif defined(HOSTILE_ATTITUDE)
#define LEVEL MAMBOSIM_COMMAND_ATTITUDE /* u = (thrust m g, roll 0, pitch 0, yaw 0): a level hover */
#else
#define LEVEL MAMBOSIM_COMMAND_WRENCH
#endif

#ifdef HOSTILE_SENSORS
#define INPUT MAMBOSIM_INPUT_SENSORS /* a flight code on the raw sensors (hovering on nothing) */
#else
#define INPUT MAMBOSIM_INPUT_ESTIMATE
#endif

#ifdef HOSTILE_NULL_PARAMS
#define PARAMS NULL /* one parameter counted, no array of them: refused, never read */
#else
#define PARAMS kParams
#endif

static const mambosim_controller kControllers[] = {
    {"hostile", INPUT, LEVEL, PARAMS, 1, 0, create, reset, step, NULL, destroy}};

#if defined(HOSTILE_ABI)
static const mambosim_plugin_table kTable = {999, 1, kControllers};
#elif defined(HOSTILE_ABI1)
static const mambosim_plugin_table kTable = {1, 1, kControllers}; /* built before the sensor suite */
#else
static const mambosim_plugin_table kTable = {MAMBOSIM_PLUGIN_ABI_VERSION, 1, kControllers};
#endif

#ifdef HOSTILE_NO_SYMBOL
/* The entry point under another name: the loader must say which symbol it missed. */
MAMBOSIM_PLUGIN_EXPORT const mambosim_plugin_table* mambosim_plugin_v0(uint32_t host_abi_version) {
  (void)host_abi_version;
  return &kTable;
}
#else
MAMBOSIM_PLUGIN_EXPORT const mambosim_plugin_table* mambosim_plugin(uint32_t host_abi_version) {
  (void)host_abi_version;
  return &kTable;
}
#endif
