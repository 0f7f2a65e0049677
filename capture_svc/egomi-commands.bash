# ./egomi commands of capture_svc (sourced by ./egomi and the installed front-end).
cmd_synth() { cmd_build; exec "$EGOMI_BIN/egomi_synth" "$@"; }
cmd_record() { cmd_build; exec "$EGOMI_BIN/egomi_record" "$@"; }
egomi_command synth "scripted operator: raw episodes of the paper's tasks with simulated cameras (--task tabletop_transfer|memory --seed N --episodes K --output DIR [--fault dropped_frames|tracking_glitch|cutoff])" cmd_synth
egomi_command record "episode recorder: start [--prompt TEXT] | stop | status (to egomi_recorder_svc), check DIR... (raw episode format)" cmd_record
