"""Following decision layer: camera switching, visual-servo / local-goal arbitration, search when lost."""
