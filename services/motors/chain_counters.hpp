// The error counters of one motor chain, by reason, registered once under the chain's group
// ("neck/lost_reply") so that the control loop counts with one atomic increment. The reasons
// are listed in docs/motor_drivers.md.
#pragma once

#include <string>

#include "services/core/error_counters.hpp"

namespace egomi::motors {

struct ChainCounters {
  ChainCounters(ErrorCounters& e, const std::string& group)
      : lost_reply(e.counter(group + "/lost_reply")),
        unexpected_frame(e.counter(group + "/unexpected_frame")),
        malformed_reply(e.counter(group + "/malformed_reply")),
        feedback_id_mismatch(e.counter(group + "/feedback_id_mismatch")),
        error_frame(e.counter(group + "/error_frame")),
        bus_off(e.counter(group + "/bus_off")),
        error_passive(e.counter(group + "/error_passive")),
        lost_arbitration(e.counter(group + "/lost_arbitration")),
        send_failed(e.counter(group + "/send_failed")),
        receive_failed(e.counter(group + "/receive_failed")),
        register_timeout(e.counter(group + "/register_timeout")),
        target_wrong_count(e.counter(group + "/target_wrong_count")),
        target_not_finite(e.counter(group + "/target_not_finite")),
        target_gains_out_of_range(e.counter(group + "/target_gains_out_of_range")),
        target_clamped(e.counter(group + "/target_clamped")),
        command_timeout(e.counter(group + "/command_timeout")),
        motor_fault(e.counter(group + "/motor_fault")),
        motor_lost(e.counter(group + "/motor_lost")),
        limit_exceeded(e.counter(group + "/limit_exceeded")),
        command_while_homing(e.counter(group + "/command_while_homing")),
        homing_refused(e.counter(group + "/homing_refused")) {}

  ErrorCounters::Counter& lost_reply;        // a motor did not answer within reply_timeout_s
  ErrorCounters::Counter& unexpected_frame;  // a frame on an id no motor of the chain uses
  ErrorCounters::Counter& malformed_reply;   // a frame on a master id that is not 8 data bytes
  ErrorCounters::Counter& feedback_id_mismatch;  // D0's id nibble is not the motor's
  ErrorCounters::Counter& error_frame;       // every CAN error frame
  ErrorCounters::Counter& bus_off;
  ErrorCounters::Counter& error_passive;
  ErrorCounters::Counter& lost_arbitration;
  ErrorCounters::Counter& send_failed;
  ErrorCounters::Counter& receive_failed;
  ErrorCounters::Counter& register_timeout;  // a register access without reply (start-up)
  ErrorCounters::Counter& target_wrong_count;
  ErrorCounters::Counter& target_not_finite;
  ErrorCounters::Counter& target_gains_out_of_range;
  ErrorCounters::Counter& target_clamped;    // a target outside the joint limits, clipped
  ErrorCounters::Counter& command_timeout;   // entered damping because commands stopped
  ErrorCounters::Counter& motor_fault;       // a motor reported a fault code
  ErrorCounters::Counter& motor_lost;        // a motor was silent for motor_lost_s
  ErrorCounters::Counter& limit_exceeded;    // a measured position left limits + margin
  ErrorCounters::Counter& command_while_homing;  // a valid command ignored: the chain was homing
  ErrorCounters::Counter& homing_refused;    // a joint outside its limits when homing would start
};

}  // namespace egomi::motors
