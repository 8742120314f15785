# Include cycle: include_cycle_a.yaml includes include_cycle_b.yaml, which includes this file.
include: include_cycle_b.yaml
frames: 2
