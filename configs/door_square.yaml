# Paper, section III, second simulation: the door_circle run with a square region of side 2.8 m
# (two slab constraints f1 = y1² − c², f2 = y2² − c², c = 1.4 m, chosen reading of the paper).
name: door_square
kind: paper                      # one of the paper's four simulations
description: square (side 2.8 m) shrinks to half size to pass a door at x1 = 8..9 m
region:
  shape: square
  half_side: 1.4                 # m
