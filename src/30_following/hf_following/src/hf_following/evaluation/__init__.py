"""In-process evaluation of the paper's Table: sensor-level lockstep trials of the real cores."""
