# A through-truss road bridge spanning y (osrf/gazebo_models "Truss bridge"), 8.5 × 15.6 × 4.9 m, alone
# on flat ground. Lifted 0.931 m (not in its model.sdf) so that its floor beams, 0.93 m below the model
# origin, rest on the ground instead of being buried. The robot starts east of the middle of its span,
# facing west (3.5 m outside its box). Mesh: scenes/models/truss_bridge/truss_bridge.dae.bz2 (CC-BY-3.0,
# see PROVENANCE.txt).
name: truss_bridge
attribution: Truss bridge by Nate Koenig (osrf/gazebo_models, CC-BY-3.0; see scenes/models/truss_bridge/PROVENANCE.txt)
object:
  mesh: ../models/truss_bridge/truss_bridge.dae.bz2
  position: [0, 0, 0.931039]
ground:
  height: 0
roi_margin: 1
start: [7.7, 0.0, 3.1416]
