# An elastic resistance band for the `elastic-band` model plugin: the subject stands on its middle and holds its end
# in the hand. Lengths are in metres; the anchor is given from the shoulder in the plane of the movement. The host
# passes this mapping merged with a protocol device's `config` (protocol keys win). Unknown keys are refused.
#
# This is not a measured band: every value below is chosen, and says why. Its purpose is the contrast with the
# exoskeleton's zero-free-length springs, whose torque has the sine shape of a weight's; a band with a real rest
# length does not.

# [out, up] from the shoulder, m. chosen: on the floor straight below the shoulder, where a subject standing on the
# band holds it: the simulated capture puts the shoulder 1.40 m above the floor (`shoulder_m`'s default), and the
# exercises start with the arm hanging, the hand straight below the shoulder.
anchor_m: [0.0, -1.40]

# chosen: 0.70 m, just short of the floor-to-hand distance with the arm hanging (0.77 m for Table 2's male, 0.80 m
# for the female), so the band is barely taut at the start of every rep, as a subject would hold it.
rest_length_m: 0.70

# The force law: linear here, its stiffness computed by `match_dumbbell_kg`. A measured band would instead give
# `force_table` (its forces are then scaled by the match), e.g.
#   force_table:
#     - { stretch_m: 0.10, force_n: 9 }
#     - { stretch_m: 0.30, force_n: 22 }
#     - { stretch_m: 0.60, force_n: 38 }
# read piecewise linearly from no force at the rest length, the last segment extended beyond the last row; or a
# fixed `stiffness_n_per_m` without `match_dumbbell_kg`.

# Set up like the dumbbell it replaces: for each subject, exercise and load the stiffness is chosen so that the
# band's largest static torque about the driven joint over the exercise's range equals that of a dumbbell of the
# condition's load held at the hand (`load`; or a fixed mass in kg).
match_dumbbell_kg: load
