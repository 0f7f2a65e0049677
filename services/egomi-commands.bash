# ./egomi commands of services/ (sourced by ./egomi and the installed front-end).
cmd_motor_sim() { cmd_build; exec "$EGOMI_BIN/egomi_motor_sim" "$@"; }
egomi_command motor-sim "simulated Damiao motors on a CAN bus (--bus udp:|socketcan:IF, --preset yam|yam_gripper|openarm, --motors 1:DM4340,...; stdin: fault ID overcurrent|lost_comm, drop ID N, garbage N, clear, status)" cmd_motor_sim
cmd_motor_reset() { cmd_build; exec "$EGOMI_BIN/egomi_motor_reset" "$@"; }
egomi_command motor-reset "take a motor chain out of its error state: --group neck|torso|arm_left|arm_right|neck_gripper|all (fail-fast: drivers never re-enable on their own)" cmd_motor_reset
