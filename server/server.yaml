# Example dlc_server configuration (dlc_server --config server/server.yaml). Every key is optional;
# command-line flags override the file. Unknown keys are an error.
bind: 127.0.0.1            # address to listen on; 0.0.0.0 for every interface
port: 7600                 # UDP port
# data_dir: library_data   # robot, motion catalogue and C-space tables (default: the build's)
# library_dir: ...         # pre-motion library (default: the shipped <data_dir>/premotion)
# use_library: true        # false = no library: every plan is cold (--no-library)
# key_file: ...            # one robot's key; default $XDG_CONFIG_HOME/dlc/psk.key or ~/.config/dlc/psk.key
# key_dir: ...             # a key per robot (DIR/ROBOT.key, made by dlc_keys); excludes key_file
solver_threads: 1          # concurrent solves (--threads)
planner_threads: 0         # fitness threads per solve; 0 = cores / solver_threads
queue: 8                   # requests waiting for a solver; beyond that: STATUS_BUSY
default_deadline_ms: 2000  # for requests with deadline_ms = 0
max_deadline_ms: 10000     # larger requested deadlines are capped
max_datagram: 1400         # largest datagram sent and accepted (bytes)
cache_entries: 256         # responses kept for retries and chunk re-requests
cache_megabytes: 64
cache_ttl_s: 60
reassembly_timeout_ms: 2000
max_partial_messages: 64
max_partial_megabytes: 16
io_priority: 0             # SCHED_FIFO priority of the I/O thread (1-99; needs CAP_SYS_NICE); 0 = off
max_partial_messages_per_key: 8    # partial messages one robot key may have in reassembly
max_partial_kilobytes_per_key: 1024
max_solves_per_key: 2      # requests of one robot queued or solving at once; more: STATUS_BUSY
max_request_kilobytes: 64  # a plan request message (obstacles are at most 64 of them)
freshness_window_s: 10     # accepted clock difference between robot and server
max_sessions_per_key: 1024 # client processes of one robot within the freshness window
