/* SPDX-License-Identifier: MIT */
/* The controller's end of the CAN protocol (can_link.h). No OS header, no allocation. */
#include "can_link.h"

#include <string.h>

static int is_finite(double x) { return x - x == 0.0; }

static void note(pks_can_link_t* l, int level, const char* msg) {
  if (l->port.log) l->port.log(l->port.ctx, level, msg);
}

void pks_can_link_config_default(pks_can_link_config_t* c, int n_joints) {
  memset(c, 0, sizeof *c);
  if (n_joints < 0) n_joints = 0;
  if (n_joints > PKS_CAN_LINK_MAX_JOINTS) n_joints = PKS_CAN_LINK_MAX_JOINTS;
  c->n_joints = n_joints;
  for (int j = 0; j < n_joints; ++j) /* bound: PKS_CAN_LINK_MAX_JOINTS */
    c->node[j] = (uint8_t)(PKS_CAN_DEFAULT_FIRST_DRIVE_NODE + (unsigned)j);
  c->controller_node = PKS_CAN_DEFAULT_CONTROLLER_NODE;
  pks_can_scale_default(&c->scale);
  c->feedback_timeout_ns = 50000000;
  c->max_rx_per_poll = 256;
}

int pks_can_link_init(pks_can_link_t* l, const pks_can_link_config_t* cfg, const pks_can_port_t* port,
                      uint16_t first_seq) {
  if (!l || !cfg || !port) return PKS_CAN_LINK_E_ARG;
  if (cfg->n_joints < 1 || cfg->n_joints > PKS_CAN_LINK_MAX_JOINTS ||
      !pks_can_scale_valid(&cfg->scale) || !(cfg->feedback_timeout_ns > 0) ||
      cfg->max_rx_per_poll < 1 || cfg->controller_node < PKS_CAN_NODE_MIN ||
      cfg->controller_node > PKS_CAN_NODE_MAX || !port->now_ns || !port->can_tx || !port->can_rx)
    return PKS_CAN_LINK_E_CONFIG;
  for (int j = 0; j < cfg->n_joints; ++j) { /* bound: 16 x 16 */
    const uint8_t n = cfg->node[j];
    if (n < PKS_CAN_NODE_MIN || n > PKS_CAN_NODE_MAX || n == cfg->controller_node)
      return PKS_CAN_LINK_E_CONFIG;
    for (int k = 0; k < j; ++k)
      if (cfg->node[k] == n) return PKS_CAN_LINK_E_CONFIG;
  }
  memset(l, 0, sizeof *l);
  l->cfg = *cfg;
  l->port = *port;
  l->cycle_seq = first_seq;
  l->control_seq = first_seq;
  l->bus_state = PKS_CAN_BUS_ACTIVE;
  for (int j = 0; j < cfg->n_joints; ++j) { /* bound: 16 */
    l->joint[j].nmt = 0xFFu;
    pks_can_seq_reset(&l->joint[j].counter);
  }
  return PKS_CAN_LINK_OK;
}

static int joint_of(const pks_can_link_t* l, uint8_t node) {
  for (int j = 0; j < l->cfg.n_joints; ++j) /* bound: 16 */
    if (l->cfg.node[j] == node) return j;
  return -1;
}

static void on_error_event(pks_can_link_t* l, uint32_t bits) {
  l->count.error_events++;
  if (bits & PKS_CAN_ERR_WARNING) {
    l->count.error_warning++;
    if (l->bus_state < PKS_CAN_BUS_WARNING) l->bus_state = PKS_CAN_BUS_WARNING;
  }
  if (bits & PKS_CAN_ERR_PASSIVE) {
    l->count.error_passive++;
    if (l->bus_state < PKS_CAN_BUS_PASSIVE) l->bus_state = PKS_CAN_BUS_PASSIVE;
    if (!(l->fault & PKS_CAN_FAULT_ERROR_PASSIVE)) note(l, PKS_LOG_ERROR, "CAN error-passive: fault");
    l->fault |= PKS_CAN_FAULT_ERROR_PASSIVE;
  }
  if (bits & PKS_CAN_ERR_BUS_OFF) {
    l->count.bus_off++;
    l->bus_state = PKS_CAN_BUS_OFF;
    if (!(l->fault & PKS_CAN_FAULT_BUS_OFF)) note(l, PKS_LOG_ERROR, "CAN bus-off: fault");
    l->fault |= PKS_CAN_FAULT_BUS_OFF;
  }
  /* Recovery reports lower the bus state; the fault stays latched for the caller to clear. */
  if (bits & PKS_CAN_ERR_RESTARTED) {
    l->count.restarted++;
    l->bus_state = PKS_CAN_BUS_ACTIVE;
  }
  if ((bits & PKS_CAN_ERR_ACTIVE) && !(bits & (PKS_CAN_ERR_BUS_OFF | PKS_CAN_ERR_PASSIVE)))
    l->bus_state = PKS_CAN_BUS_ACTIVE;
  if (bits & (PKS_CAN_ERR_PROTOCOL | PKS_CAN_ERR_NO_ACK | PKS_CAN_ERR_BUS_ERROR |
              PKS_CAN_ERR_LOST_ARB | PKS_CAN_ERR_TRANSCEIVER | PKS_CAN_ERR_TX_TIMEOUT))
    l->count.protocol_errors++;
  if (bits & PKS_CAN_ERR_OVERFLOW) l->count.overflow++;
}

static void count_reject(pks_can_link_t* l, int rc) {
  switch (rc) {
    case PKS_CAN_E_FORMAT: l->count.rx_bad_format++; break;
    case PKS_CAN_E_LENGTH: l->count.rx_bad_length++; break;
    case PKS_CAN_E_CHECK: l->count.rx_bad_check++; break;
    case PKS_CAN_E_FIELD: l->count.rx_bad_field++; break;
    default: l->count.rx_unknown_id++; break;
  }
}

static void on_state(pks_can_link_t* l, const pks_can_frame_t* f, int j) {
  pks_can_state_t m;
  const int rc = pks_can_decode_state(f, &m);
  if (rc != PKS_CAN_OK) {
    count_reject(l, rc);
    return;
  }
  pks_can_joint_feedback_t* fb = &l->joint[j];
  uint32_t lost = 0;
  if (pks_can_counter4_check(&fb->counter, m.counter, &lost) < 0) {
    l->count.rx_repeated++;
    return;
  }
  l->count.rx_lost += lost;
  l->count.rx_state++;
  fb->position_rad = (double)m.position * l->cfg.scale.position_rad;
  fb->velocity_rad_s = (double)m.velocity * l->cfg.scale.state_velocity_rad_s;
  fb->drive_state = m.state;
  fb->stamp_ns = f->timestamp_ns != 0 ? f->timestamp_ns : l->port.now_ns(l->port.ctx);
  fb->have = 1;
}

static void on_heartbeat(pks_can_link_t* l, const pks_can_frame_t* f, int j) {
  pks_can_heartbeat_t m;
  const int rc = pks_can_decode_heartbeat(f, &m);
  if (rc != PKS_CAN_OK) {
    count_reject(l, rc);
    return;
  }
  l->count.rx_heartbeat++;
  if (j >= 0) {
    l->joint[j].nmt = m.nmt;
    l->joint[j].heartbeat_ns = f->timestamp_ns != 0 ? f->timestamp_ns : l->port.now_ns(l->port.ctx);
  }
}

static void on_frame(pks_can_link_t* l, const pks_can_frame_t* f) {
  l->count.rx_frames++;
  if (f->flags & PKS_CAN_FLAG_ERROR) {
    on_error_event(l, f->id);
    return;
  }
  /* Classify by identifier alone so that a protocol identifier in the wrong format is counted
   * as a format error, not as a stranger. */
  uint8_t node = 0;
  const pks_can_kind_t kind = f->id <= 0x7FFu ? pks_can_classify(f->id, 0, &node)
                                              : PKS_CAN_KIND_UNKNOWN;
  const int j = joint_of(l, node);
  switch (kind) {
    case PKS_CAN_KIND_STATE:
      if (j < 0) l->count.rx_unknown_id++;
      else on_state(l, f, j);
      break;
    case PKS_CAN_KIND_HEARTBEAT:
      on_heartbeat(l, f, j);
      break;
    case PKS_CAN_KIND_CONTROL:
    case PKS_CAN_KIND_VELOCITY:
      l->count.rx_own_commands++;
      break;
    default:
      l->count.rx_unknown_id++;
      break;
  }
}

int pks_can_link_poll(pks_can_link_t* l) {
  if (!l) return PKS_CAN_LINK_E_ARG;
  pks_can_frame_t f;
  int taken = 0;
  while (taken < l->cfg.max_rx_per_poll) { /* bound: max_rx_per_poll */
    const int rc = l->port.can_rx(l->port.ctx, &f);
    if (rc == PKS_PORT_EMPTY) break;
    if (rc != PKS_PORT_OK) {
      l->count.rx_port_errors++;
      if (!(l->fault & PKS_CAN_FAULT_RX)) note(l, PKS_LOG_ERROR, "CAN receive failed: fault");
      l->fault |= PKS_CAN_FAULT_RX;
      break;
    }
    ++taken;
    on_frame(l, &f);
  }
  return taken;
}

int pks_can_link_feedback(const pks_can_link_t* l, int64_t now_ns, double* q, double* v,
                          int64_t* max_age_ns) {
  if (!l) return PKS_CAN_LINK_E_ARG;
  int fresh = 0;
  int64_t worst = 0;
  for (int j = 0; j < l->cfg.n_joints; ++j) { /* bound: 16 */
    const pks_can_joint_feedback_t* fb = &l->joint[j];
    if (q) q[j] = fb->position_rad;
    if (v) v[j] = fb->velocity_rad_s;
    const int64_t age = fb->have ? now_ns - fb->stamp_ns : INT64_MAX;
    if (age > worst) worst = age;
    if (fb->have && age <= l->cfg.feedback_timeout_ns && fb->drive_state == PKS_CAN_DRIVE_ENABLED)
      ++fresh;
  }
  if (max_age_ns) *max_age_ns = worst;
  return fresh;
}

/* Sends one frame; classifies the port's answer into the counters and the fault. */
static int transmit(pks_can_link_t* l, const pks_can_frame_t* f) {
  const int rc = l->port.can_tx(l->port.ctx, f);
  if (rc == PKS_PORT_OK) {
    l->count.tx_frames++;
  } else if (rc == PKS_PORT_TX_FULL) {
    l->count.tx_full++;
  } else {
    l->count.tx_errors++;
    if (!(l->fault & PKS_CAN_FAULT_TX)) note(l, PKS_LOG_ERROR, "CAN transmit failed: fault");
    l->fault |= PKS_CAN_FAULT_TX;
  }
  return rc;
}

int pks_can_link_send_control(pks_can_link_t* l, uint8_t command, uint8_t node) {
  if (!l) return PKS_CAN_LINK_E_ARG;
  if (command == PKS_CAN_CMD_ENABLE && l->fault) return PKS_CAN_LINK_FAULTED;
  pks_can_control_t m;
  m.command = command;
  m.node = node;
  m.seq = l->control_seq;
  pks_can_frame_t f;
  const int enc = pks_can_encode_control(&m, &f);
  if (enc != PKS_CAN_OK) return PKS_CAN_LINK_E_ARG;
  const int rc = transmit(l, &f);
  if (rc == PKS_PORT_OK) l->control_seq++;
  return rc;
}

int pks_can_link_send_velocity(pks_can_link_t* l, const double* qdot) {
  if (!l || !qdot) return PKS_CAN_LINK_E_ARG;
  for (int j = 0; j < l->cfg.n_joints; ++j) /* bound: 16 */
    if (!is_finite(qdot[j])) return PKS_CAN_LINK_E_ARG;
  const int faulted = l->fault != 0;
  if (faulted && !l->quick_stop_sent) {
    if (pks_can_link_send_control(l, PKS_CAN_CMD_QUICK_STOP, PKS_CAN_NODE_ALL) == PKS_PORT_OK)
      l->quick_stop_sent = 1;
  }
  for (int j = 0; j < l->cfg.n_joints; ++j) { /* bound: 16 */
    pks_can_velocity_t m;
    m.node = l->cfg.node[j];
    m.seq = l->cycle_seq;
    m.velocity = 0;
    if (!faulted) (void)pks_can_to_counts32(qdot[j], l->cfg.scale.command_velocity_rad_s, &m.velocity);
    pks_can_frame_t f;
    (void)pks_can_encode_velocity(&m, &f); /* cannot fail: nodes were checked at init */
    (void)transmit(l, &f);
  }
  l->cycle_seq++;
  l->count.cycles++;
  if (faulted) {
    l->count.rest_cycles++;
    return PKS_CAN_LINK_FAULTED;
  }
  return PKS_CAN_LINK_OK;
}

int pks_can_link_send_heartbeat(pks_can_link_t* l, uint8_t nmt) {
  if (!l) return PKS_CAN_LINK_E_ARG;
  pks_can_heartbeat_t m;
  m.node = l->cfg.controller_node;
  m.nmt = nmt;
  pks_can_frame_t f;
  (void)pks_can_encode_heartbeat(&m, &f);
  return transmit(l, &f);
}

void pks_can_link_raise(pks_can_link_t* l) {
  if (l) l->fault |= PKS_CAN_FAULT_INJECTED;
}

int pks_can_link_clear_fault(pks_can_link_t* l) {
  if (!l) return PKS_CAN_LINK_E_ARG;
  if (l->bus_state > PKS_CAN_BUS_WARNING) return PKS_CAN_LINK_FAULTED;
  l->fault = 0;
  l->quick_stop_sent = 0;
  return PKS_CAN_LINK_OK;
}

const char* pks_can_bus_state_str(int s) {
  switch (s) {
    case PKS_CAN_BUS_ACTIVE: return "error-active";
    case PKS_CAN_BUS_WARNING: return "error-warning";
    case PKS_CAN_BUS_PASSIVE: return "error-passive";
    case PKS_CAN_BUS_OFF: return "bus-off";
    default: return "unknown";
  }
}
