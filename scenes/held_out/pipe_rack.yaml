# A pipe rack alone on flat ground: eight portal frames 2.5 m apart carrying pipes of 5-30 cm on two
# tiers (3.0 and 4.8 m), a cable tray, knee braces, two risers and a ladder, 18.7 × 4.3 × 5.6 m:
# longer than the robot's 12 m elevation window. Held out: built after the defaults were chosen, and
# never used to choose any. The robot starts south of its west end, facing east.
# Mesh: scenes/models/procedural/pipe_rack.obj (procedural, written by make_meshes.py beside it).
name: pipe_rack
object:
  mesh: ../models/procedural/pipe_rack.obj
ground:
  height: 0
roi_margin: 1
start: [-6.0, -5.5, 0.0]
