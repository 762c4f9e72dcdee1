/* C-style application software that keeps its state in global and static variables, as
 * generated AUTOSAR code does, written against the C ABI alone. It counts its task
 * activations in a global variable and writes the count to its output port `count`.
 * Instances of it stay apart only because the loader gives each its own copy. */
#include <string.h>

#include <vecu/abi.h>

static int64_t activations;  /* the global state */
static uint64_t* count_slot; /* the kernel's slot of the output port */
static char message[128];

struct Vecu_Instance {
  int unused;
};
static struct Vecu_Instance the_instance;

static Vecu_Status gc_create(const Vecu_HostApi* api, Vecu_Host* host, Vecu_Instance** out) {
  Vecu_PortDecl port;
  Vecu_TaskDecl task;
  Vecu_RunnableDecl runnable;
  uint32_t index = 0;
  *out = &the_instance;
  memset(&port, 0, sizeof port);
  port.struct_size = sizeof port;
  port.type = VECU_TYPE_INTEGER;
  port.direction = VECU_DIR_OUTPUT;
  port.name = "count";
  if (api->declare_port(host, &port, &index) != VECU_OK) return VECU_E_PARAM;
  memset(&task, 0, sizeof task);
  task.struct_size = sizeof task;
  task.name = "Task_1ms";
  task.period = 1000000;
  task.priority = 1;
  if (api->declare_task(host, &task, &index) != VECU_OK) return VECU_E_PARAM;
  memset(&runnable, 0, sizeof runnable);
  runnable.struct_size = sizeof runnable;
  runnable.task = index;
  runnable.name = "count_activation";
  return api->declare_runnable(host, &runnable, &index);
}

static void gc_destroy(Vecu_Instance* instance) { (void)instance; }

static Vecu_Status gc_init(Vecu_Instance* instance, const Vecu_InitArgs* args) {
  (void)instance;
  if (args->port_count != 1 || args->ports[0].slot == NULL) {
    strcpy(message, "count must be bound to a kernel signal");
    return VECU_E_PARAM;
  }
  count_slot = args->ports[0].slot;
  return VECU_OK;
}

static Vecu_Status gc_start_task(Vecu_Instance* instance, uint32_t task) {
  (void)instance;
  (void)task;
  ++activations;
  *count_slot = (uint64_t)activations;
  return VECU_OK;
}

static Vecu_Status gc_end_task(Vecu_Instance* instance, uint32_t task) {
  (void)instance;
  (void)task;
  return VECU_OK;
}

static Vecu_Status gc_frame(Vecu_Instance* instance, uint32_t controller, const Vecu_CanFrame* frame, Vecu_TimeNs t) {
  (void)instance;
  (void)controller;
  (void)frame;
  (void)t;
  return VECU_E_UNSUPPORTED;
}

static Vecu_Status gc_next(Vecu_Instance* instance, uint32_t controller, const Vecu_CanSelector* selector,
                           Vecu_CanFrame* frame, Vecu_TimeNs* queued, uint32_t* available) {
  (void)instance;
  (void)controller;
  (void)selector;
  (void)frame;
  (void)queued;
  *available = 0;
  return VECU_E_UNSUPPORTED;
}

static Vecu_Status gc_run_task(Vecu_Instance* instance, uint32_t task) {
  gc_start_task(instance, task);
  return gc_end_task(instance, task);
}

static Vecu_Status gc_shutdown(Vecu_Instance* instance) {
  (void)instance;
  return VECU_OK;
}

static const char* gc_last_error(Vecu_Instance* instance) {
  (void)instance;
  return message;
}

/* Its descriptor ends where a plug-in of an earlier SDK's ends, before the optional functions
 * (abi.h): the host must take it as it is. */
static const Vecu_PluginApi descriptor = {VECU_PLUGIN_API_SIZE_BASE,
                                          VECU_ABI_VERSION,
                                          "global_counter",
                                          "1.0.0",
                                          gc_create,
                                          gc_destroy,
                                          gc_init,
                                          gc_start_task,
                                          gc_end_task,
                                          gc_run_task,
                                          gc_frame,
                                          gc_frame,
                                          gc_next,
                                          gc_shutdown,
                                          gc_last_error,
                                          NULL};

const Vecu_PluginApi* Vecu_GetPluginApi(uint32_t host_abi_version) {
  (void)host_abi_version;
  return &descriptor;
}
