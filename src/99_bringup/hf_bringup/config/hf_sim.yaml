# hf_sim node defaults (docs/hf_sim.md). world/seed/mode/condition are usually set by sim.launch args.
world: office_a
seed: 0
mode: sensor
condition: markers
course: ''
n_markers: 5
time_limit: 240.0
registration_duration: 20.0
target_adapt: true
n_interferers: 1
torso_similarity: 0.80
slip: 0.0
robot_yaml: ''
lockstep: true
lockstep_timeout: 2.0
wait_for_perception: true
real_time_factor: 1.0
cmd_timeout: 0.5                 # s (sim) without cmd_vel: the base brakes (watchdog of real bases)
cmd_source: ''                   # caller id of the only cmd_vel publisher the base obeys ('' = any)
exit_when_done: false
