# An ambulance van (osrf/gazebo_models "Ambulance", OBJ in inches, x0.0254 as its model.sdf),
# 2.97 × 7.54 × 2.89 m, alone on flat ground. Its lowest point is at z = -0.020 m in the model's own
# pose (not moved). The robot starts east of the middle of its long side, facing west (3.5 m outside its
# box). Mesh: scenes/models/ambulance/ambulance.obj.bz2 (CC-BY-3.0, see PROVENANCE.txt).
name: ambulance
attribution: Ambulance by Nate Koenig (osrf/gazebo_models, CC-BY-3.0; see scenes/models/ambulance/PROVENANCE.txt)
object:
  mesh: ../models/ambulance/ambulance.obj.bz2
  scale: 0.0254
ground:
  height: 0
roi_margin: 1
start: [5.0, -0.1, 3.1379]
