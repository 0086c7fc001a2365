# An apartment block (osrf/gazebo_models "Apartment"), 20.3 × 22.3 × 14.8 m, alone on flat ground. Its
# lowest point is at z = -0.011 m in the model's own pose (not moved). The robot starts off its
# north-west corner, facing south-east (3.5 m outside its box). Mesh:
# scenes/models/apartment/apartment.dae.bz2 (CC-BY-3.0, see PROVENANCE.txt).
name: apartment
attribution: Apartment by Nate Koenig (osrf/gazebo_models, CC-BY-3.0; see scenes/models/apartment/PROVENANCE.txt)
object:
  mesh: ../models/apartment/apartment.dae.bz2
ground:
  height: 0
roi_margin: 1
start: [-12.6, 13.6, -0.8235]
