/* SPDX-License-Identifier: MIT */
/* can_link.h: the controller's end of the CAN protocol (can_protocol.h), on a port table
 * (pks_port.h). It sends one VELOCITY frame per joint per cycle under one cycle counter, keeps
 * the newest joint state of every drive with its age, counts every frame it rejects and every
 * bus event, and latches a fault when the bus goes error-passive or bus-off (or the port fails
 * to transmit): while faulted it commands every joint to rest (zero velocity and one
 * QUICK_STOP), whatever the caller asks, until the caller clears the fault.
 *
 * Memory: pks_can_link_t is a plain struct the caller owns (no allocation, no globals).
 * Thread-safety: one thread per link. Every function is O(n_joints), except poll: O(max_rx).
 * C99 and C++; no OS header. */
#ifndef PKS_CAN_LINK_H
#define PKS_CAN_LINK_H

#include <stdint.h>

#include "can_protocol.h"
#include "pks_port.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PKS_CAN_LINK_MAX_JOINTS 16

/* Fault bits (pks_can_link_t.fault), latched until pks_can_link_clear_fault. */
#define PKS_CAN_FAULT_BUS_OFF 0x01u       /* the port reported bus-off */
#define PKS_CAN_FAULT_ERROR_PASSIVE 0x02u /* the port reported error-passive */
#define PKS_CAN_FAULT_TX 0x04u            /* can_tx failed (error, interface down) */
#define PKS_CAN_FAULT_RX 0x08u            /* can_rx failed */
#define PKS_CAN_FAULT_INJECTED 0x10u      /* the caller raised a fault (pks_can_link_raise) */

/* Bus state as last reported by the port. */
#define PKS_CAN_BUS_ACTIVE 0
#define PKS_CAN_BUS_WARNING 1
#define PKS_CAN_BUS_PASSIVE 2
#define PKS_CAN_BUS_OFF 3

typedef struct pks_can_link_config_t {
  int n_joints;                             /* 1..PKS_CAN_LINK_MAX_JOINTS */
  uint8_t node[PKS_CAN_LINK_MAX_JOINTS];    /* joint j's drive node, 1..127, all different */
  uint8_t controller_node;                  /* this controller's node (its heartbeat), 1..127 */
  pks_can_scale_t scale;
  int64_t feedback_timeout_ns;              /* a joint state older than this is stale, > 0 */
  int max_rx_per_poll;                      /* bound on frames taken per poll, > 0 */
} pks_can_link_config_t;

/* Fills a configuration: n joints on nodes 0x11.., controller 0x01, default scales, 50 ms
 * feedback timeout, 256 frames per poll. */
void pks_can_link_config_default(pks_can_link_config_t* c, int n_joints);

typedef struct pks_can_link_counters_t {
  uint64_t rx_frames;        /* everything can_rx returned, error events included */
  uint64_t rx_state;         /* STATE frames accepted */
  uint64_t rx_heartbeat;     /* HEARTBEAT frames accepted (drives and others) */
  uint64_t rx_own_commands;  /* CONTROL/VELOCITY frames seen (another controller?), ignored */
  uint64_t rx_unknown_id;    /* identifiers outside the protocol or nodes not configured */
  uint64_t rx_bad_format;    /* extended, remote frames */
  uint64_t rx_bad_length;
  uint64_t rx_bad_check;
  uint64_t rx_bad_field;
  uint64_t rx_repeated;      /* STATE counter repeated or old: stale or replayed, dropped */
  uint64_t rx_lost;          /* STATE counters skipped (frames lost between drive and us) */
  uint64_t rx_port_errors;   /* can_rx returned an error */
  uint64_t error_events;     /* error events (PKS_CAN_FLAG_ERROR) */
  uint64_t bus_off;
  uint64_t error_passive;
  uint64_t error_warning;
  uint64_t restarted;
  uint64_t protocol_errors;  /* PROTOCOL, NO_ACK, BUS_ERROR, LOST_ARB, TRANSCEIVER events */
  uint64_t overflow;         /* controller overflow events */
  uint64_t tx_frames;        /* frames the port accepted */
  uint64_t tx_full;          /* frames not sent: transmit queue full */
  uint64_t tx_errors;        /* frames not sent: port error */
  uint64_t cycles;           /* pks_can_link_send_velocity calls */
  uint64_t rest_cycles;      /* of those, sent as rest because of a fault */
} pks_can_link_counters_t;

typedef struct pks_can_joint_feedback_t {
  double position_rad;
  double velocity_rad_s;
  int64_t stamp_ns;     /* receive time (port clock) of the newest accepted STATE */
  uint8_t drive_state;  /* pks_can_drive_state_t */
  uint8_t have;         /* 0 until the first STATE */
  uint8_t nmt;          /* newest heartbeat's NMT state (0xFF: none yet) */
  uint8_t reserved;
  int64_t heartbeat_ns; /* receive time of the newest heartbeat, 0 if none */
  pks_can_seq_rx_t counter;
} pks_can_joint_feedback_t;

typedef struct pks_can_link_t {
  pks_can_link_config_t cfg;
  pks_can_port_t port;
  uint16_t cycle_seq;   /* next VELOCITY sequence number */
  uint16_t control_seq; /* next CONTROL sequence number */
  uint32_t fault;       /* PKS_CAN_FAULT_* */
  int bus_state;        /* PKS_CAN_BUS_* */
  int quick_stop_sent;  /* a QUICK_STOP went out for the current fault */
  pks_can_joint_feedback_t joint[PKS_CAN_LINK_MAX_JOINTS];
  pks_can_link_counters_t count;
} pks_can_link_t;

/* Return codes (negative: the call failed; see can_protocol.h for 0). */
#define PKS_CAN_LINK_OK 0
#define PKS_CAN_LINK_FAULTED 1        /* done, but the link is faulted (rest was sent) */
#define PKS_CAN_LINK_E_CONFIG (-20)   /* invalid configuration or port table */
#define PKS_CAN_LINK_E_ARG (-21)      /* NULL or non-finite input */

/* Copies cfg and port into *link and resets every counter. The port needs now_ns, can_tx and
 * can_rx. Sequence counters start at `first_seq` (a restart picks a new one so that a drive
 * never mistakes new frames for replays of old ones). */
int pks_can_link_init(pks_can_link_t* link, const pks_can_link_config_t* cfg,
                      const pks_can_port_t* port, uint16_t first_seq);

/* Takes up to cfg.max_rx_per_poll pending frames from the port and applies them: STATE and
 * HEARTBEAT frames of configured drives update the feedback, error events the bus state and
 * fault, everything else is counted and dropped. Returns the number of frames taken (>= 0) or
 * PKS_CAN_LINK_E_ARG. */
int pks_can_link_poll(pks_can_link_t* link);

/* Copies the newest feedback: q_rad[j], v_rad_s[j] (either may be NULL) and the largest age
 * over the joints at `now_ns` into *max_age_ns (may be NULL; INT64_MAX while a joint has none).
 * Returns the number of joints whose state is fresh (age <= feedback_timeout_ns) and whose
 * drive is ENABLED. */
int pks_can_link_feedback(const pks_can_link_t* link, int64_t now_ns, double* q_rad,
                          double* v_rad_s, int64_t* max_age_ns);

/* One cycle's commands: one VELOCITY frame per joint, all with the same sequence number, which
 * then advances by one. Non-finite velocities are refused (nothing sent, E_ARG). A full
 * transmit queue drops that frame (counted, never waited for): velocity commands are state,
 * the next cycle's supersede it. While faulted, sends zero velocity (and once per fault a
 * QUICK_STOP to every drive) and returns PKS_CAN_LINK_FAULTED. */
int pks_can_link_send_velocity(pks_can_link_t* link, const double* qdot_rad_s);

/* A CONTROL frame (command to `node`, PKS_CAN_NODE_ALL for every drive). An ENABLE is refused
 * (PKS_CAN_LINK_FAULTED, nothing sent) while faulted. Returns a port code (PKS_PORT_*) or
 * PKS_CAN_LINK_FAULTED. */
int pks_can_link_send_control(pks_can_link_t* link, uint8_t command, uint8_t node);

/* This controller's heartbeat with the given NMT state. Returns a port code. */
int pks_can_link_send_heartbeat(pks_can_link_t* link, uint8_t nmt);

/* Raises PKS_CAN_FAULT_INJECTED (a watchdog, an operator stop). */
void pks_can_link_raise(pks_can_link_t* link);

/* Clears the latched fault when the bus is error-active again (returns 0), else keeps it and
 * returns PKS_CAN_LINK_FAULTED. */
int pks_can_link_clear_fault(pks_can_link_t* link);

/* A constant name for a bus state. */
const char* pks_can_bus_state_str(int bus_state);

#ifdef __cplusplus
}
#endif

#endif /* PKS_CAN_LINK_H */
