# Include of a missing file: no_such_base.yaml does not exist.
include: no_such_base.yaml
frames: 2
