"""Visual servo (ViSP) on the target's box: `from hf_visual_servo import servo_core` gives the C++ core
(`servo_core.VisualServo(params).compute(...) -> (v, omega) or None`, see docs/hf_visual_servo.md)."""
