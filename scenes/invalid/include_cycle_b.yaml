# Include cycle: include_cycle_b.yaml includes include_cycle_a.yaml, which includes this file.
include: include_cycle_a.yaml
frames: 3
