# A process skid alone on flat ground: two vertical tanks, a horizontal vessel, pipe runs, a platform
# with handrails and a ladder on a steel base frame, about 7 × 3.5 × 4.2 m. Held out: built after the
# defaults were chosen, and never used to choose any. The robot starts south-west of it, facing north.
# Mesh: scenes/models/procedural/process_skid.obj (procedural, written by make_meshes.py beside it).
name: process_skid
object:
  mesh: ../models/procedural/process_skid.obj
ground:
  height: 0
roi_margin: 1
start: [-4.0, -6.0, 1.5707963267948966]
