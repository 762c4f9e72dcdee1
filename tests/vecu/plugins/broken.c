/* Deliberately broken plug-ins: one source, one defect per build (BROKEN_*), each of which
 * the host must refuse with a message naming the file and the defect. Without a BROKEN_*
 * definition this is a valid (if useless) plug-in: one input port, one task, no runnable. */
#include <stddef.h>
#include <string.h>

#include <vecu/abi.h>

#ifdef BROKEN_MISSING_DEPENDENCY
int vecu_test_dependency_function(void); /* in a library the loader cannot find */
#endif

typedef struct Vecu_Instance {
  const Vecu_HostApi* api;
  Vecu_Host* host;
} BrokenInstance;

static BrokenInstance the_instance; /* single-instance C code, as generated code often is */

static Vecu_Status broken_create(const Vecu_HostApi* api, Vecu_Host* host, Vecu_Instance** out) {
  Vecu_PortDecl port;
  Vecu_TaskDecl task;
  uint32_t index = 0;
  the_instance.api = api;
  the_instance.host = host;
  *out = &the_instance;
#ifdef BROKEN_CREATE_FAILS
  return VECU_E_FAILED;
#endif
  memset(&port, 0, sizeof port);
  port.struct_size = sizeof port;
  port.type = VECU_TYPE_REAL;
  port.direction = VECU_DIR_INPUT;
  port.name = "u";
  if (api->declare_port(host, &port, &index) != VECU_OK) return VECU_E_PARAM;
#ifdef BROKEN_BAD_DECLARATION
  /* the same name again: the host refuses it, and this plug-in ignores the refusal */
  (void)api->declare_port(host, &port, &index);
#endif
  memset(&task, 0, sizeof task);
  task.struct_size = sizeof task;
  task.name = "Task_10ms";
  task.period = 10000000;
  return api->declare_task(host, &task, &index);
}

static void broken_destroy(Vecu_Instance* instance) { (void)instance; }
static Vecu_Status broken_init(Vecu_Instance* instance, const Vecu_InitArgs* args) {
  (void)instance;
  (void)args;
  return VECU_OK;
}
static Vecu_Status broken_task(Vecu_Instance* instance, uint32_t task) {
  (void)instance;
  (void)task;
  return VECU_OK;
}
static Vecu_Status broken_frame(Vecu_Instance* instance, uint32_t controller, const Vecu_CanFrame* frame,
                                Vecu_TimeNs t) {
  (void)instance;
  (void)controller;
  (void)frame;
  (void)t;
  return VECU_OK;
}
static Vecu_Status broken_next(Vecu_Instance* instance, uint32_t controller, const Vecu_CanSelector* selector,
                               Vecu_CanFrame* frame, Vecu_TimeNs* queued, uint32_t* available) {
  (void)instance;
  (void)controller;
  (void)selector;
  (void)frame;
  (void)queued;
  *available = 0;
  return VECU_OK;
}
static Vecu_Status broken_shutdown(Vecu_Instance* instance) {
  (void)instance;
  return VECU_OK;
}
static const char* broken_last_error(Vecu_Instance* instance) {
  (void)instance;
  return "license check failed";
}

static const Vecu_PluginApi descriptor = {
#ifdef BROKEN_SMALL_STRUCT
    24,
#else
    sizeof(Vecu_PluginApi),
#endif
#ifdef BROKEN_WRONG_VERSION
    99,
#else
    VECU_ABI_VERSION,
#endif
#ifdef BROKEN_NO_NAME
    "",
#else
    "broken",
#endif
    "0.0.1",      broken_create, broken_destroy, broken_init,
#ifdef BROKEN_MISSING_FUNCTION
    NULL,
#else
    broken_task,
#endif
    broken_task, /* end_task */
    broken_task, /* run_task */
    broken_frame, broken_frame,  broken_next,    broken_shutdown, broken_last_error, NULL};

#ifdef BROKEN_NO_ENTRY
VECU_EXTERN_C VECU_EXPORT const Vecu_PluginApi* Vecu_GetPluginDescriptor(uint32_t host_abi_version);
const Vecu_PluginApi* Vecu_GetPluginDescriptor(uint32_t host_abi_version) {
  (void)host_abi_version;
  return &descriptor;
}
#else
const Vecu_PluginApi* Vecu_GetPluginApi(uint32_t host_abi_version) {
  (void)host_abi_version;
#ifdef BROKEN_MISSING_DEPENDENCY
  if (vecu_test_dependency_function() != 42) return NULL;
#endif
#ifdef BROKEN_NULL_DESCRIPTOR
  (void)&descriptor;
  return NULL;
#else
  return &descriptor;
#endif
}
#endif
