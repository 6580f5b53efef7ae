"""The paper's Table (tbl:results), for side-by-side reporting. Copied from
../shared/paper/human_following_reid.tex (tbl_tex/results)."""
from hf_following.variants import VARIANT_SWITCHES  # noqa: F401  (re-exported: the variants evaluated)

VARIANTS = ('wo_reid', 'wo_motion', 'wo_torso', 'wo_face', 'wo_visualservo', 'wo_pathplanning', 'ours')
LABELS = {'wo_reid': 'Ours_w/o_reid', 'wo_motion': 'Ours_w/o_motion', 'wo_torso': 'Ours_w/o_torso',
          'wo_face': 'Ours_w/o_face', 'wo_visualservo': 'Ours_w/o_visualservo',
          'wo_pathplanning': 'Ours_w/o_pathplanning', 'ours': 'Ours'}
# markers and courses: the paper's two conditions; crowd: ours, harder (docs/evaluation.md), no paper figures
CONDITIONS = ('markers', 'courses', 'crowd')
PAPER_TRIALS = {'markers': 75, 'courses': 15}
DEFAULT_TRIALS = dict(PAPER_TRIALS, crowd=45)
TITLES = {'markers': 'Target walking to random markers', 'courses': 'Target following courses',
          'crowd': 'Crowd: brisk target on the courses, look-alike, crosser and companion'}

# The worlds the stack was tuned in; every other world (hf_sim's held-out worlds, a path to one's own) is reported
# apart as held-out. The default rotation of a run is the tuned worlds, as in every table before.
TUNED_WORLDS = ('office_a', 'office_b', 'office_c')
HELDOUT_WORLDS = ('corridor_rooms', 'chair_hall', 'lab_doors')
HELDOUT = 'heldout'           # results.json / table key suffix: 'markers@heldout'


def world_group(world):
    return 'tuned' if world in TUNED_WORLDS else HELDOUT

# avg_speed, avg_follow_dist, avg_obstacle_dist, lost, wrong_person
PAPER = {
    'markers': {
        'wo_reid': (0.87, 1.3, 0.86, 12, 7),
        'wo_motion': (0.63, 1.4, 0.81, 5, 2),
        'wo_torso': (0.79, 1.9, 0.79, 9, 2),
        'wo_face': (0.93, 1.3, 0.77, 5, 5),
        'wo_visualservo': (0.71, 1.5, 1.15, 4, 1),
        'wo_pathplanning': (0.97, 1.7, 0.48, 6, 1),
        'ours': (0.92, 1.2, 0.83, 3, 1),
    },
    'courses': {
        'wo_reid': (1.16, 1.6, 0.82, 7, 5),
        'wo_motion': (0.83, 2.3, 0.78, 4, 1),
        'wo_torso': (0.92, 2.1, 0.69, 5, 3),
        'wo_face': (1.19, 1.4, 0.77, 3, 2),
        'wo_visualservo': (1.03, 1.7, 0.91, 3, 0),
        'wo_pathplanning': (0.81, 1.9, 0.39, 4, 1),
        'ours': (1.24, 1.5, 0.74, 2, 0),
    },
}
