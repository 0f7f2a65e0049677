# ./egomi commands of capture_svc (sourced by ./egomi and the installed front-end).
cmd_synth() { cmd_build; exec "$EGOMI_BIN/egomi_synth" "$@"; }
cmd_record() { cmd_build; exec "$EGOMI_BIN/egomi_record" "$@"; }
cmd_convert() { cmd_build; exec "$EGOMI_BIN/egomi_convert" "$@"; }
cmd_dataset() { cmd_build; exec "$EGOMI_BIN/egomi_dataset" "$@"; }
egomi_command synth "scripted operator: raw episodes of the paper's tasks with simulated cameras (--task tabletop_transfer|memory --seed N --episodes K --output DIR [--fault dropped_frames|tracking_glitch|cutoff])" cmd_synth
egomi_command record "episode recorder: start [--prompt TEXT] | stop | status (to egomi_recorder_svc), check DIR... (raw episode format)" cmd_record
egomi_command convert "raw episodes -> validated LeRobot v2.1 dataset: RAW_DIR DATASET [--jobs N] [--shard i/N] [--codec av1|h264] [--config FILE] (docs/convert.md)" cmd_convert
egomi_command dataset "converted datasets: merge OUT SHARD... | check DATASET (one frame per row at pts = i/fps)" cmd_dataset
