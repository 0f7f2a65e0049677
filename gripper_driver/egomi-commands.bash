# ./egomi commands of gripper_driver (sourced by ./egomi and the installed front-end).
cmd_gripper_sim() { cmd_build; exec "$EGOMI_BIN/egomi_gripper_sim" "$@"; }
cmd_gripper_reset() { cmd_build; exec "$EGOMI_BIN/egomi_gripper_reset" "$@"; }
egomi_command gripper-sim "Robotiq 2F-85 simulator on a pseudo-terminal (--link PATH, stdin: fault N, object N, unplug, replug)" cmd_gripper_sim
egomi_command gripper-reset "re-activate a gripper after a major fault: --side left|right" cmd_gripper_reset
