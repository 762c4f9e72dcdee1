/* vecu/abi.h - the C ABI between the vecusim kernel (the host) and a vECU plug-in.
 *
 * A plug-in is a shared object that exports exactly one symbol, Vecu_GetPluginApi. The host
 * dlopen()s it, calls Vecu_GetPluginApi(VECU_ABI_VERSION) and checks the descriptor it gets
 * (struct_size, abi_version, name, version, every function) before it calls anything else.
 * Nothing C++ crosses this boundary: no exceptions, no classes, no allocation that the
 * other side frees. Only fixed-width integers, doubles, plain structs that start with
 * struct_size, opaque handles and status codes. Enums are written as #defines of fixed
 * width, so that their size never depends on the compiler.
 *
 * Lifecycle of one instance, in this order (the host never calls in parallel):
 *   1. create(host_api, host, &instance)   the plug-in declares its parameters, ports, tasks,
 *                                          runnables and alarms through host_api->declare_*.
 *                                          Nothing runs yet, time is 0.
 *   2. init(instance, &init_args)          parameter values, how every port is bound (kernel
 *                                          signal slot, Com signal, I/O channel), the CAN
 *                                          controllers and the Com configuration. May set alarms.
 *   3. start_task / end_task               a task's code runs in start_task; end_task is the
 *                                          instant its execution ends (later when execution
 *                                          times are configured): its outputs appear then.
 *      run_task                            both at once, for a task without execution time.
 *      rx_indication / tx_confirmation /   CAN traffic, in the bus's phases.
 *      get_next_message
 *   4. shutdown(instance)                  once, after the run (also a failed one).
 *   5. destroy(instance)                   always when *instance is not null, also after a
 *                                          failed create (which may leave an instance behind
 *                                          only so that last_error can say why).
 * A function that fails returns a status other than VECU_OK and leaves a message for
 * last_error(instance); the host stops the run with that message. A plug-in must not let an
 * exception or a longjmp leave any function of this ABI.
 *
 * Versioning: VECU_ABI_VERSION changes when a struct or a function changes meaning. Structs
 * only grow at their end; struct_size tells the reader how much the writer filled in.
 */
#ifndef VECU_ABI_H
#define VECU_ABI_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
#define VECU_EXTERN_C extern "C"
#else
#define VECU_EXTERN_C
#endif

#if defined(_WIN32)
#define VECU_EXPORT __declspec(dllexport)
#else
#define VECU_EXPORT __attribute__((visibility("default")))
#endif

/* The version this header describes. */
#define VECU_ABI_VERSION 1u

/* The name of the only symbol a plug-in exports. */
#define VECU_ENTRY_SYMBOL "Vecu_GetPluginApi"

/* Simulated time: signed 64-bit nanoseconds since the start of the run. The only time type
 * of the ABI. */
typedef int64_t Vecu_TimeNs;

/* Status codes. */
typedef int32_t Vecu_Status;
#define VECU_OK 0
#define VECU_E_PARAM 1       /* an argument is out of range: unknown index, null pointer, bad value */
#define VECU_E_STATE 2       /* not allowed now: declare_* after create, activate_task outside a task */
#define VECU_E_UNSUPPORTED 3 /* the function is not supported by this side */
#define VECU_E_LIMIT 4       /* a capacity is exhausted: a full transmit queue */
#define VECU_E_FAILED 5      /* the application failed (an exception in a runnable); see last_error */

/* Opaque handles. Vecu_Host is the host's side of one instance, Vecu_Instance the plug-in's. */
typedef struct Vecu_Host Vecu_Host;
typedef struct Vecu_Instance Vecu_Instance;

/* Value types of ports and parameters. A value travels as 64 bits: a double's IEEE 754 bits,
 * an int64 in two's complement, a boolean as 0 or 1. */
#define VECU_TYPE_REAL 0u
#define VECU_TYPE_INTEGER 1u
#define VECU_TYPE_BOOLEAN 2u

#define VECU_DIR_INPUT 0u  /* a receiver port: the application reads it */
#define VECU_DIR_OUTPUT 1u /* a sender port: the application writes it */

/* Log levels. */
#define VECU_LOG_DEBUG 0u
#define VECU_LOG_INFO 1u
#define VECU_LOG_WARNING 2u
#define VECU_LOG_ERROR 3u

/* ---- declarations (made during create) ---------------------------------------------- */

typedef struct Vecu_PortDecl {
  uint32_t struct_size;
  uint32_t type;      /* VECU_TYPE_* */
  uint32_t direction; /* VECU_DIR_* */
  uint32_t reserved;
  const char* name;      /* unique among the instance's ports; letters, digits, '_' */
  const char* unit;      /* may be null */
  uint64_t initial_bits; /* the value before anything is written or received */
} Vecu_PortDecl;

typedef struct Vecu_TaskDecl {
  uint32_t struct_size;
  int32_t priority;   /* higher runs first; equal priorities run in activation order */
  const char* name;   /* unique among the instance's tasks */
  Vecu_TimeNs period; /* > 0: activated every period from offset on; 0: only by alarms and activate_task */
  Vecu_TimeNs offset; /* first activation of a periodic task, >= 0 */
} Vecu_TaskDecl;

typedef struct Vecu_RunnableDecl {
  uint32_t struct_size;
  uint32_t task;    /* index returned by declare_task; runnables of a task run in declaration order */
  const char* name; /* unique among the instance's runnables */
} Vecu_RunnableDecl;

typedef struct Vecu_AlarmDecl {
  uint32_t struct_size;
  uint32_t task;    /* the task the alarm activates when it expires */
  const char* name; /* unique among the instance's alarms */
} Vecu_AlarmDecl;

typedef struct Vecu_ParamDecl {
  uint32_t struct_size;
  uint32_t type;    /* VECU_TYPE_* */
  const char* name; /* the key in the scenario's params table */
  const char* description;
  uint64_t default_bits; /* the value when the scenario does not set it */
} Vecu_ParamDecl;

/* ---- CAN ------------------------------------------------------------------------------ */

#define VECU_CAN_EXTENDED 0x1u /* 29-bit identifier */
#define VECU_CAN_FD 0x2u       /* CAN FD frame */
#define VECU_CAN_BRS 0x4u      /* bit rate switch (CAN FD) */
#define VECU_CAN_RTR 0x8u      /* remote frame (classical) */
#define VECU_CAN_ESI 0x10u     /* error state indicator (CAN FD) */

/* The exact value of a signal that a frame carries quantized (VECU_ENCODING_SCALED_EXACT). */
typedef struct Vecu_ExactValue {
  uint32_t start_bit; /* the signal's start bit in the PDU: how a receiver finds its own signal */
  uint32_t reserved;
  uint64_t bits; /* the value bits, as described at VECU_TYPE_* */
} Vecu_ExactValue;

typedef struct Vecu_CanFrame {
  uint32_t struct_size;
  uint32_t id;    /* 11 or 29 bits */
  uint32_t flags; /* VECU_CAN_* */
  uint8_t dlc;    /* 0..15; classical 9..15 carry 8 bytes, CAN FD maps to 12..64 */
  uint8_t reserved[3];
  uint8_t data[64];
  /* From here on only when struct_size is sizeof(Vecu_CanFrame); a frame of
   * VECU_CAN_FRAME_BASE_SIZE bytes has no exact values. The exact values of the frame's
   * VECU_ENCODING_SCALED_EXACT signals (exact_count of them, none when 0), valid during the
   * call that passes the frame. They travel beside the frame, not on the wire. */
  uint32_t exact_count;
  uint32_t reserved2;
  const Vecu_ExactValue* exact;
} Vecu_CanFrame;

/* The struct_size of a Vecu_CanFrame without the exact values (an earlier SDK's frame). */
#define VECU_CAN_FRAME_BASE_SIZE 80u

/* Which frame a driver-layer MAC asks for (get_next_message). */
#define VECU_SELECT_ANY 0u     /* whatever the driver's queue gives first */
#define VECU_SELECT_ID 1u      /* only the identifier in Vecu_CanSelector.id */
#define VECU_SELECT_HIGHEST 2u /* the highest-priority frame (lowest identifier) */
#define VECU_SELECT_LOWEST 3u  /* the lowest-priority frame */

typedef struct Vecu_CanSelector {
  uint32_t struct_size;
  uint32_t kind;  /* VECU_SELECT_* */
  uint32_t id;    /* VECU_SELECT_ID */
  uint32_t flags; /* VECU_SELECT_ID: VECU_CAN_EXTENDED or 0 */
} Vecu_CanSelector;

/* ---- init arguments ------------------------------------------------------------------- */

/* How a port is bound. */
#define VECU_BIND_SIGNAL 0u /* a kernel signal "<vecu>.<port>": `slot` is its value */
#define VECU_BIND_COM 1u    /* a Com signal (Vecu_ComSignal.port names it): no slot */
#define VECU_BIND_ADC 2u    /* an ADC channel on the kernel signal in `slot`: sampled at task start */
#define VECU_BIND_DIO 3u    /* a digital channel on the kernel signal in `slot` */
#define VECU_BIND_PWM 4u    /* a PWM channel on the kernel signal in `slot`: updated at task end */

typedef struct Vecu_PortBinding {
  uint32_t struct_size;
  uint32_t kind; /* VECU_BIND_* */
  /* The kernel's slot for the signal (not for VECU_BIND_COM). The plug-in reads inputs and
   * writes outputs there directly: a port access is a load or a store, no call. The slot
   * holds the value bits as described at VECU_TYPE_*. Valid until shutdown. */
  uint64_t* slot;
  /* Outputs: nonzero when the host has execution times configured, so that a task's outputs
   * must appear at end_task, not while it runs: the plug-in writes them to the slot in
   * end_task of the task that wrote them. Zero: the plug-in may write the slot at once. */
  uint32_t staged;
  /* ADC and PWM: converter resolution in bits (1..32), 0 = none; [io_min, io_max] is the
   * physical range mapped onto the codes 0 .. 2^bits - 1 (values outside are clamped). */
  uint32_t io_bits;
  double io_min;
  double io_max;
} Vecu_PortBinding;

#define VECU_CAN_LAYER_PROTOCOL 0u /* frames go to the bus's transmit queue: can_write */
#define VECU_CAN_LAYER_DRIVER 1u   /* the plug-in queues frames itself; the MAC asks get_next_message */

#define VECU_QUEUE_PRIORITY 0u /* lowest identifier first, same identifier in FIFO order */
#define VECU_QUEUE_FIFO 1u     /* one FIFO for all identifiers */

typedef struct Vecu_CanController {
  uint32_t struct_size;
  uint32_t layer;          /* VECU_CAN_LAYER_* */
  uint32_t fd;             /* nonzero: the bus carries CAN FD frames */
  uint32_t queue_capacity; /* driver layer: frames the plug-in's own queue holds */
  uint32_t queue_order;    /* driver layer: VECU_QUEUE_* */
  uint32_t reserved;
  const char* bus; /* the bus's name, for messages */
} Vecu_CanController;

#define VECU_COM_TX 0u
#define VECU_COM_RX 1u

#define VECU_TX_PERIODIC 0u  /* every period from offset on */
#define VECU_TX_ON_CHANGE 1u /* at the end of a task that changed one of its signals */
#define VECU_TX_MIXED 2u     /* both */

typedef struct Vecu_ComPdu {
  uint32_t struct_size;
  uint32_t controller; /* index into Vecu_InitArgs.controllers */
  uint32_t can_id;
  uint32_t can_flags; /* VECU_CAN_EXTENDED, VECU_CAN_FD, VECU_CAN_BRS */
  uint32_t length;    /* payload bytes */
  uint32_t direction; /* VECU_COM_* */
  uint32_t tx_mode;   /* VECU_TX_*, tx only */
  uint32_t reserved;
  const char* name;
  Vecu_TimeNs period;  /* periodic and mixed */
  Vecu_TimeNs offset;  /* first periodic transmission */
  Vecu_TimeNs timeout; /* rx deadline monitoring: > 0 replaces the signals that have a
                          substitute when no frame came for this long (from the start or the
                          last reception) */
} Vecu_ComPdu;

#define VECU_ENCODING_SCALED 0u /* raw = round((value - offset) / factor) in bit_length bits */
#define VECU_ENCODING_DOUBLE 1u /* the real value's 64 IEEE 754 bits, no factor: full resolution */
/* On the wire exactly as VECU_ENCODING_SCALED (same bits, same frame, same timing); the
 * sender's exact value travels beside the frame (Vecu_CanFrame.exact) and a receiver whose
 * signal has this encoding too takes it instead of the decoded value: the bus's timing
 * without its quantization. A receiver without it, or a frame without the value, decodes. */
#define VECU_ENCODING_SCALED_EXACT 2u

#define VECU_ORDER_INTEL 0u    /* little endian: start_bit is the least significant bit */
#define VECU_ORDER_MOTOROLA 1u /* big endian: start_bit is the most significant bit */

typedef struct Vecu_ComSignal {
  uint32_t struct_size;
  uint32_t pdu;        /* index into Vecu_InitArgs.pdus */
  uint32_t port;       /* the port bound to this signal (VECU_BIND_COM) */
  uint32_t encoding;   /* VECU_ENCODING_* */
  uint32_t start_bit;  /* bit b of byte k is 8k + b, b = 0 the least significant (DBC numbering) */
  uint32_t bit_length; /* 1..64; 64 for VECU_ENCODING_DOUBLE */
  uint32_t byte_order; /* VECU_ORDER_* */
  uint32_t is_signed;  /* raw value in two's complement */
  double factor;       /* physical = raw * factor + offset */
  double offset;
  uint32_t has_substitute; /* rx: on a deadline timeout the port gets substitute_bits */
  uint32_t reserved;
  uint64_t substitute_bits;
} Vecu_ComSignal;

typedef struct Vecu_InitArgs {
  uint32_t struct_size;
  uint32_t port_count; /* = the number of declared ports */
  const Vecu_PortBinding* ports;
  uint32_t param_count; /* = the number of declared parameters */
  uint32_t controller_count;
  const uint64_t* params; /* value bits per declared parameter, in declaration order */
  const Vecu_CanController* controllers;
  uint32_t pdu_count;
  uint32_t signal_count;
  const Vecu_ComPdu* pdus;
  const Vecu_ComSignal* signals;
} Vecu_InitArgs;

/* ---- CAN controller error states (ISO 11898-1 fault confinement) ------------------------ */

#define VECU_CAN_ERROR_ACTIVE 0u
#define VECU_CAN_ERROR_PASSIVE 1u
#define VECU_CAN_BUS_OFF 2u

typedef struct Vecu_CanErrorState {
  uint32_t struct_size;
  uint32_t state;           /* VECU_CAN_ERROR_ACTIVE, VECU_CAN_ERROR_PASSIVE or VECU_CAN_BUS_OFF */
  uint32_t transmit_errors; /* TEC */
  uint32_t receive_errors;  /* REC */
} Vecu_CanErrorState;

/* ---- what the host offers --------------------------------------------------------------- */

typedef struct Vecu_HostApi {
  uint32_t struct_size;
  uint32_t abi_version;

  /* Declarations, during create only. Each returns the new item's index (0, 1, ...). */
  Vecu_Status (*declare_param)(Vecu_Host* host, const Vecu_ParamDecl* decl, uint32_t* index);
  Vecu_Status (*declare_port)(Vecu_Host* host, const Vecu_PortDecl* decl, uint32_t* index);
  Vecu_Status (*declare_task)(Vecu_Host* host, const Vecu_TaskDecl* decl, uint32_t* index);
  Vecu_Status (*declare_runnable)(Vecu_Host* host, const Vecu_RunnableDecl* decl, uint32_t* index);
  Vecu_Status (*declare_alarm)(Vecu_Host* host, const Vecu_AlarmDecl* decl, uint32_t* index);

  /* The host's message for the last call that did not return VECU_OK. */
  const char* (*last_error)(Vecu_Host* host);

  /* Time and logging. Log lines are observable: they go into the trace hash. */
  Vecu_TimeNs (*get_time)(Vecu_Host* host);
  void (*log)(Vecu_Host* host, uint32_t level, const char* message);

  /* Port I/O and analog I/O by port index: the checked path. Ports bound to kernel signals
   * (signal, ADC, DIO, PWM) read and write the plant side of the channel here; the fast
   * path is Vecu_PortBinding.slot. */
  Vecu_Status (*read_signal)(Vecu_Host* host, uint32_t port, uint64_t* bits);
  Vecu_Status (*write_signal)(Vecu_Host* host, uint32_t port, uint64_t bits);

  /* OS: activate a task (from a task only); alarms activate their task after `offset`
   * (> 0, or >= 0 during init), then every `cycle` (0 = once). */
  Vecu_Status (*activate_task)(Vecu_Host* host, uint32_t task);
  Vecu_Status (*set_rel_alarm)(Vecu_Host* host, uint32_t alarm, Vecu_TimeNs offset, Vecu_TimeNs cycle);
  Vecu_Status (*cancel_alarm)(Vecu_Host* host, uint32_t alarm);

  /* CAN driver hooks. Protocol layer: can_write puts a frame into the bus's transmit queue
   * (VECU_E_LIMIT when the queue dropped it). Driver layer: can_request_transmission tells
   * the MAC that the plug-in's queue has frames; the MAC then calls get_next_message. */
  Vecu_Status (*can_write)(Vecu_Host* host, uint32_t controller, const Vecu_CanFrame* frame);
  Vecu_Status (*can_request_transmission)(Vecu_Host* host, uint32_t controller);

  /* Random numbers from the kernel's seeded streams ("<vecu>/<name>"): the only source of
   * randomness a plug-in may use, so that runs repeat. */
  Vecu_Status (*random_stream)(Vecu_Host* host, const char* name, uint32_t* stream);
  uint64_t (*random_u64)(Vecu_Host* host, uint32_t stream);
  double (*random_uniform)(Vecu_Host* host, uint32_t stream); /* [0, 1) */
  double (*random_normal)(Vecu_Host* host, uint32_t stream, double mean, double stddev);

  /* From here on only when struct_size says so (a host of an earlier SDK ends above).
   * The CAN controller's error state and counters now; after bus-off with recovery
   * "on-request", can_request_recovery lets the controller start counting its 128 sequences
   * of 11 recessive bits (no effect in any other state). */
  Vecu_Status (*can_get_error_state)(Vecu_Host* host, uint32_t controller, Vecu_CanErrorState* state);
  Vecu_Status (*can_request_recovery)(Vecu_Host* host, uint32_t controller);
} Vecu_HostApi;

/* The struct_size of the host API of an earlier SDK, without the CAN error state calls. */
#define VECU_HOST_API_SIZE_BASE offsetof(Vecu_HostApi, can_get_error_state)

/* ---- what the plug-in offers ------------------------------------------------------------ */

typedef struct Vecu_PluginApi {
  uint32_t struct_size;
  uint32_t abi_version; /* VECU_ABI_VERSION the plug-in was built with */
  const char* name;     /* the plug-in's name, e.g. "brake_actuation" */
  const char* version;  /* the plug-in's own version, e.g. "1.2.0" */

  Vecu_Status (*create)(const Vecu_HostApi* host_api, Vecu_Host* host, Vecu_Instance** instance);
  void (*destroy)(Vecu_Instance* instance);
  Vecu_Status (*init)(Vecu_Instance* instance, const Vecu_InitArgs* args);
  /* A task starts: its runnables run, in declaration order. */
  Vecu_Status (*start_task)(Vecu_Instance* instance, uint32_t task);
  /* The task's execution ends: its outputs appear, Com sends what changed. */
  Vecu_Status (*end_task)(Vecu_Instance* instance, uint32_t task);
  /* start_task and end_task at once (a task without execution time): the common case, in
   * one call. */
  Vecu_Status (*run_task)(Vecu_Instance* instance, uint32_t task);
  /* A frame for this controller was received (it passed the acceptance filters). */
  Vecu_Status (*rx_indication)(Vecu_Instance* instance, uint32_t controller, const Vecu_CanFrame* frame,
                               Vecu_TimeNs time);
  /* A frame this controller sent has been transmitted. */
  Vecu_Status (*tx_confirmation)(Vecu_Instance* instance, uint32_t controller, const Vecu_CanFrame* frame,
                                 Vecu_TimeNs time);
  /* Driver layer: the MAC's transmit buffer is empty. Sets *available to 1 and fills frame
   * and *queued (when the frame entered the plug-in's queue) with a frame that fits the
   * selector, or sets *available to 0. */
  Vecu_Status (*get_next_message)(Vecu_Instance* instance, uint32_t controller, const Vecu_CanSelector* selector,
                                  Vecu_CanFrame* frame, Vecu_TimeNs* queued, uint32_t* available);
  Vecu_Status (*shutdown)(Vecu_Instance* instance);
  /* The message of the last failure; never null. Valid until the next call on the instance. */
  const char* (*last_error)(Vecu_Instance* instance);

  /* From here on only when struct_size says so (a plug-in of an earlier SDK ends above); may
   * be null. The controller's error state changed (error-passive, bus-off, error-active
   * again), as CanIf_ControllerBusOff / CanSM hear it on an AUTOSAR ECU; `time` is the end
   * of the frame or error frame that changed it. */
  Vecu_Status (*can_error_state_changed)(Vecu_Instance* instance, uint32_t controller, const Vecu_CanErrorState* state,
                                         Vecu_TimeNs time);
} Vecu_PluginApi;

/* The struct_size of the descriptor of an earlier SDK, without can_error_state_changed. */
#define VECU_PLUGIN_API_SIZE_BASE offsetof(Vecu_PluginApi, can_error_state_changed)

/* The entry symbol. Returns the descriptor (static, never freed), or null when the plug-in
 * cannot serve a host of `host_abi_version`. */
typedef const Vecu_PluginApi* (*Vecu_GetPluginApiFn)(uint32_t host_abi_version);

VECU_EXTERN_C VECU_EXPORT const Vecu_PluginApi* Vecu_GetPluginApi(uint32_t host_abi_version);

#endif /* VECU_ABI_H */
