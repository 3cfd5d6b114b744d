#pragma once
// The main loop every bridge node runs over Fast DDS (physics_node, servo_bridge_node):
// lockstep wakes every 10 ms (a stalled tick's frame is re-sent, the heartbeat beats, a dead
// episode is abandoned); real time also wakes at each frame's time and each deadline, to the
// microsecond. It logs, as `name: ...` lines, when every IHU is up, each lost or replaced
// episode, each real-time episode's start and end, and a summary when SIGINT / TERM ends it.

#include <functional>
#include <string>

#include "bridge/bridge_driver.hpp"
#include "dds/dds_fabric.hpp"
#include "robot.pb.h"
#include "society/shutdown_signal.hpp"

namespace ihu {

// The robot file's safety limits on the driver, its events printed as `name: safety: ...`.
void configure_safety(BridgeDriver& driver, const schema::Safety& safety, const std::string& name);

// Puts the calling thread (the node's loop) under SCHED_FIFO at `priority` (1-99), so the
// frames leave on time while the IHU processes compete for the cores; throws
// std::runtime_error with the reason (it needs root or CAP_SYS_NICE).
void set_fifo_priority(int priority);

// `summary` (may be empty) adds the bridge's own counters to the last line. `join_limit` > 0:
// gives up (returns false, after one line) when not every IHU was heard within it, so that the
// supervisor starts the bridge again with a fresh participant: with DDS-Security, Fast DDS
// 2.9.1 sometimes leaves one handshake of a society started at once unfinished for good
// (docs/security.md). Returns true when stopped by the signal.
bool run_bridge_node(dds::DdsFabric& fabric, BridgeDriver& driver, ShutdownSignal& shutdown,
                     const std::string& name, std::size_t ihus,
                     const std::function<std::string()>& summary = {},
                     std::chrono::milliseconds join_limit = std::chrono::milliseconds(0));

}  // namespace ihu
