# Pipeline policies for a live node (doc/pipeline.md, doc/ros.md): the built-in defaults, except that a scan
# whose stamp does not advance is skipped rather than reported as an error (a driver that repeats a stamp).
stamps:
  repeated: skip
