# A hatchback car (osrf/gazebo_models "Hatchback", OBJ in inches, x0.0254 and yawed +90 deg as its
# model.sdf, length along x), 4.00 × 2.14 × 1.57 m, alone on flat ground. Its lowest point is at
# z = -0.011 m in the model's own pose (not moved). The robot starts south of the middle of its long
# side, facing north (3.5 m outside its box). Mesh: scenes/models/hatchback/hatchback.obj.bz2
# (CC-BY-3.0, see PROVENANCE.txt).
name: hatchback
attribution: Hatchback by Nate Koenig (osrf/gazebo_models, CC-BY-3.0; see scenes/models/hatchback/PROVENANCE.txt)
object:
  mesh: ../models/hatchback/hatchback.obj.bz2
  scale: 0.0254
  rpy: [0, 0, 1.57079632679]
ground:
  height: 0
roi_margin: 1
start: [0.3, -4.6, 1.5613]
